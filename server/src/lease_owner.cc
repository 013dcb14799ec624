#include "somaplan/server/lease_owner.h"

#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdlib>

namespace somaplan::server {
namespace {

std::string host_name() {
  char host[256] = {};
  if (gethostname(host, sizeof host - 1) != 0) return "host";
  return host;
}

}  // namespace

std::string this_process_owner() {
  static const std::string owner = [] {
    using namespace std::chrono;
    const auto start_ms =
        duration_cast<milliseconds>(system_clock::now().time_since_epoch()).count();
    return host_name() + ":" + std::to_string(getpid()) + ":" + std::to_string(start_ms);
  }();
  return owner;
}

bool lease_owner_gone(const std::string& owner) {
  // host:pid:start[/worker]; the host may itself hold no ':' (a host name never does).
  const std::string process = owner.substr(0, owner.find('/'));
  const size_t a = process.find(':');
  const size_t b = a == std::string::npos ? a : process.find(':', a + 1);
  if (b == std::string::npos) return false;
  if (process.substr(0, a) != host_name()) return false;
  char* end = nullptr;
  const long pid = std::strtol(process.c_str() + a + 1, &end, 10);
  if (end != process.c_str() + b || pid <= 0) return false;
  if (pid == getpid()) return process != this_process_owner();
  return ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH;
}

}  // namespace somaplan::server
