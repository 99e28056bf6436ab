#include "sim/emulators/pty_util.hpp"

#include <asm/termbits.h>
#include <fcntl.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

namespace capstep::sim {

PtyPair open_raw_pty() {
  PtyPair p;
  p.master = posix_openpt(O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (p.master < 0) throw std::runtime_error(std::string("posix_openpt: ") + std::strerror(errno));
  if (grantpt(p.master) != 0 || unlockpt(p.master) != 0) {
    ::close(p.master);
    throw std::runtime_error(std::string("grantpt/unlockpt: ") + std::strerror(errno));
  }
  char name[128];
  if (ptsname_r(p.master, name, sizeof name) != 0) {
    ::close(p.master);
    throw std::runtime_error(std::string("ptsname_r: ") + std::strerror(errno));
  }
  p.slave_path = name;
  p.slave = ::open(name, O_RDWR | O_NOCTTY | O_CLOEXEC);
  if (p.slave < 0) {
    ::close(p.master);
    throw std::runtime_error("open " + p.slave_path + ": " + std::strerror(errno));
  }
  termios2 tio{};
  if (ioctl(p.slave, TCGETS2, &tio) == 0) {
    tio.c_iflag = 0;
    tio.c_oflag = 0;
    tio.c_lflag = 0;
    tio.c_cflag = (tio.c_cflag & ~static_cast<tcflag_t>(CSIZE | PARENB | CSTOPB | CRTSCTS)) | CS8 |
                  CREAD | CLOCAL;
    tio.c_cc[VMIN] = 0;
    tio.c_cc[VTIME] = 0;
    ioctl(p.slave, TCSETS2, &tio);
  }
  return p;
}

std::uint32_t pty_client_baud(int fd) noexcept {
  termios2 tio{};
  if (ioctl(fd, TCGETS2, &tio) != 0) return 0;
  return tio.c_ospeed;
}

}  // namespace capstep::sim
