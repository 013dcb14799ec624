#include "link/serial.h"

#include <fcntl.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "somaplan/core/errors.h"

namespace somaplan::link {

namespace {

struct Speed {
  int baud;
  speed_t code;
};

constexpr Speed kSpeeds[] = {
    {50, B50},           {75, B75},           {110, B110},         {134, B134},
    {150, B150},         {200, B200},         {300, B300},         {600, B600},
    {1200, B1200},       {1800, B1800},       {2400, B2400},       {4800, B4800},
    {9600, B9600},       {19200, B19200},     {38400, B38400},     {57600, B57600},
    {115200, B115200},   {230400, B230400},   {460800, B460800},   {500000, B500000},
    {576000, B576000},   {921600, B921600},   {1000000, B1000000}, {1152000, B1152000},
    {1500000, B1500000}, {2000000, B2000000}, {2500000, B2500000}, {3000000, B3000000},
    {3500000, B3500000}, {4000000, B4000000},
};

const Speed* find_speed(int baud) {
  for (const Speed& s : kSpeeds)
    if (s.baud == baud) return &s;
  return nullptr;
}

}  // namespace

Parity parse_parity(const std::string& word) {
  if (word == "none") return Parity::none;
  if (word == "even") return Parity::even;
  if (word == "odd") return Parity::odd;
  throw InputError("bad_parity", "--parity",
                   "'" + word + "' is not a parity (expected none, even or odd)");
}

Flow parse_flow(const std::string& word) {
  if (word == "none") return Flow::none;
  if (word == "xonxoff") return Flow::xonxoff;
  if (word == "rtscts") return Flow::rtscts;
  throw InputError("bad_flow", "--flow",
                   "'" + word + "' is not a flow control (expected none, xonxoff or rtscts)");
}

void check_baud(int baud) {
  if (!find_speed(baud))
    throw InputError("bad_baud", "--baud",
                     std::to_string(baud) + " is not a serial speed (e.g. 9600, 19200, 115200)");
}

Link open_serial(const SerialSettings& settings) {
  const Speed* speed = find_speed(settings.baud);
  if (!speed)
    throw LinkError(LinkErrorKind::open, std::to_string(settings.baud) + " is not a serial speed");
  int fd = ::open(settings.device.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK);
  if (fd < 0)
    throw LinkError(LinkErrorKind::open,
                    "cannot open " + settings.device + ": " + std::strerror(errno));
  termios t{};
  if (::tcgetattr(fd, &t) != 0) {
    int e = errno;
    ::close(fd);
    throw LinkError(LinkErrorKind::open,
                    settings.device + " is not a terminal device: " + std::strerror(e));
  }
  // Raw: no line editing, no echo of our own, no CR/LF translation; the controller echoes.
  ::cfmakeraw(&t);
  t.c_cflag |= CLOCAL | CREAD;
  t.c_cflag &= ~(PARENB | PARODD | CSTOPB | CRTSCTS);
  t.c_cflag = (t.c_cflag & ~CSIZE) | CS8;
  if (settings.parity != Parity::none) {
    t.c_cflag |= PARENB;
    if (settings.parity == Parity::odd) t.c_cflag |= PARODD;
    t.c_iflag |= INPCK;
  }
  t.c_iflag &= ~(IXON | IXOFF | IXANY);
  if (settings.flow == Flow::xonxoff) t.c_iflag |= IXON | IXOFF;
  if (settings.flow == Flow::rtscts) t.c_cflag |= CRTSCTS;
  t.c_cc[VMIN] = 1;
  t.c_cc[VTIME] = 0;
  ::cfsetispeed(&t, speed->code);
  ::cfsetospeed(&t, speed->code);
  if (::tcsetattr(fd, TCSANOW, &t) != 0) {
    int e = errno;
    ::close(fd);
    throw LinkError(LinkErrorKind::open,
                    "cannot configure " + settings.device + ": " + std::strerror(e) +
                        (e == EINVAL && settings.parity != Parity::none
                             ? " (the device refuses parity; a pseudo-terminal does: use "
                               "--parity none)"
                             : ""));
  }
  ::tcflush(fd, TCIOFLUSH);
  return Link(fd, settings.device);
}

}  // namespace somaplan::link
