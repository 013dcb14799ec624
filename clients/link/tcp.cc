#include "link/tcp.h"

#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "somaplan/core/errors.h"

namespace somaplan::link {

HostPort parse_host_port(const std::string& text, const std::string& option) {
  HostPort hp;
  size_t colon = text.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == text.size())
    throw InputError("bad_address", option, "'" + text + "' is not host:port");
  hp.host = text.substr(0, colon);
  if (hp.host.size() > 2 && hp.host.front() == '[' && hp.host.back() == ']')
    hp.host = hp.host.substr(1, hp.host.size() - 2);
  const std::string port = text.substr(colon + 1);
  if (port.find_first_not_of("0123456789") != std::string::npos || port.size() > 5 ||
      std::stoi(port) < 1 || std::stoi(port) > 65535)
    throw InputError("bad_address", option, "'" + port + "' is not a port number (1-65535)");
  hp.port = std::stoi(port);
  return hp;
}

Link connect_tcp(const HostPort& where, std::chrono::milliseconds timeout) {
  const std::string name = where.host + ":" + std::to_string(where.port);
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  addrinfo* found = nullptr;
  int rc = ::getaddrinfo(where.host.c_str(), std::to_string(where.port).c_str(), &hints, &found);
  if (rc != 0)
    throw LinkError(LinkErrorKind::open, "cannot resolve " + where.host + ": " + gai_strerror(rc));
  std::string last_error = "no address";
  for (addrinfo* a = found; a; a = a->ai_next) {
    int fd = ::socket(a->ai_family, a->ai_socktype | SOCK_CLOEXEC | SOCK_NONBLOCK, a->ai_protocol);
    if (fd < 0) {
      last_error = std::strerror(errno);
      continue;
    }
    if (::connect(fd, a->ai_addr, a->ai_addrlen) != 0 && errno != EINPROGRESS) {
      last_error = std::strerror(errno);
      ::close(fd);
      continue;
    }
    pollfd p{fd, POLLOUT, 0};
    int r = ::poll(&p, 1, static_cast<int>(timeout.count()));
    int err = 0;
    socklen_t len = sizeof err;
    if (r <= 0) {
      last_error = r == 0 ? "timed out" : std::strerror(errno);
    } else if (::getsockopt(fd, SOL_SOCKET, SO_ERROR, &err, &len) != 0 || err != 0) {
      last_error = std::strerror(err ? err : errno);
    } else {
      ::freeaddrinfo(found);
      int one = 1;  // a terminal dialogue is many tiny writes: do not batch them
      ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
      return Link(fd, name);
    }
    ::close(fd);
  }
  ::freeaddrinfo(found);
  throw LinkError(LinkErrorKind::open, "cannot connect to " + name + ": " + last_error);
}

}  // namespace somaplan::link
