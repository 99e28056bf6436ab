// termios2 lives in <asm/termbits.h>, which clashes with glibc's <termios.h>: this file must not
// include <termios.h> (directly or through another header).
#include "drivers/serial_port.hpp"

#include <asm/termbits.h>
#include <fcntl.h>
#include <linux/serial.h>
#include <poll.h>
#include <sys/file.h>
#include <sys/ioctl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <stdexcept>

#include "rt/clock.hpp"

namespace capstep::drivers {

namespace {
std::string basename_of(const std::string& path) {
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

bool wait_fd(int fd, short events, std::int64_t deadline_ns) noexcept {
  for (;;) {
    const std::int64_t left = deadline_ns - rt::monotonic_now_ns();
    if (left <= 0) return false;
    pollfd p{fd, events, 0};
    const timespec ts = rt::to_timespec(left);
    const int r = ppoll(&p, 1, &ts, nullptr);
    if (r > 0) return (p.revents & (events | POLLERR | POLLHUP)) != 0;
    if (r == 0) return false;
    if (errno != EINTR) return false;
  }
}
std::string busy_fix(const std::string& path) {
  return "busy, another process has it open (see `fuser -v " + path +
         "`; stop that process, e.g. another capstep or a serial monitor, and start again)";
}
}  // namespace

int read_latency_timer_ms(const std::string& tty_path, const std::string& sysfs_root) {
  std::ifstream in(sysfs_root + "/" + basename_of(tty_path) + "/latency_timer");
  int v = -1;
  if (in >> v) return v;
  return -1;
}

SerialPort::SerialPort(const std::string& path, const SerialOptions& options) : path_(path) {
  fd_ = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0) {
    const int err = errno;
    if (err == ENOENT)
      throw std::runtime_error("serial port " + path +
                               ": no such device (is the adapter plugged in? check `ls "
                               "/dev/ttyUSB* /dev/ttyACM*` and the device path)");
    if (err == EACCES || err == EPERM)
      throw std::runtime_error(
          "serial port " + path +
          ": permission denied (add yourself to the dialout group: `sudo usermod -aG dialout "
          "$USER` and log in again, or add a udev rule with MODE=\"0666\")");
    if (err == EBUSY)
      throw std::runtime_error("serial port " + path + ": " + busy_fix(path));
    throw std::runtime_error("serial port " + path + ": " + std::strerror(err));
  }
  // One owner per bus: two processes writing one bus corrupt each other's packets. An advisory
  // lock (as minicom, screen and the ROBOTIS tools' lock files intend) that the kernel drops with
  // the fd, so a crashed process leaves no stale lock.
  if (flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    ::close(fd_);
    fd_ = -1;
    if (err == EWOULDBLOCK)
      throw std::runtime_error("serial port " + path + ": " + busy_fix(path));
    throw std::runtime_error("serial port " + path + ": flock: " + std::strerror(err));
  }
  if (!isatty(fd_)) {
    ::close(fd_);
    fd_ = -1;
    throw std::runtime_error("serial port " + path + ": not a tty (point --port at a serial device)");
  }
  set_baud(options.baud);
  if (options.low_latency) {
    serial_struct ss{};
    if (ioctl(fd_, TIOCGSERIAL, &ss) == 0) {
      ss.flags |= ASYNC_LOW_LATENCY;
      info_.low_latency_set = ioctl(fd_, TIOCSSERIAL, &ss) == 0;
    }
  }
  if (options.rs485) {
    serial_rs485 rs{};
    rs.flags = SER_RS485_ENABLED | SER_RS485_RTS_ON_SEND;
    if (ioctl(fd_, TIOCSRS485, &rs) != 0) {
      const int err = errno;
      ::close(fd_);
      fd_ = -1;
      throw std::runtime_error("serial port " + path + ": RS-485 mode not supported by this adapter (" +
                               std::strerror(err) + "); drop the rs485 option if it switches "
                               "direction itself");
    }
    info_.rs485_set = true;
  }
  info_.latency_timer_ms = read_latency_timer_ms(path);
  static std::atomic<bool> warned{false};  // one warning per process (scan opens many ports)
  if (options.warn_latency_timer && info_.latency_timer_ms > 1 && !warned.exchange(true)) {
    std::fprintf(stderr,
                 "capstep: warning: %s: FTDI latency timer is %d ms (every reply waits that long); "
                 "set it to 1: echo 1 | sudo tee /sys/bus/usb-serial/devices/%s/latency_timer, or "
                 "a udev rule ATTR{latency_timer}=\"1\"\n",
                 path.c_str(), info_.latency_timer_ms, basename_of(path).c_str());
  }
  flush_input();
}

SerialPort SerialPort::adopt(int fd, std::uint32_t baud, const std::string& name) {
  if (fd < 0) throw std::invalid_argument("serial line " + name + ": no file descriptor");
  if (baud == 0) throw std::invalid_argument("serial line " + name + ": baud rate 0");
  SerialPort port;
  const int flags = fcntl(fd, F_GETFL);
  if (flags < 0 || fcntl(fd, F_SETFL, flags | O_NONBLOCK) != 0)
    throw std::runtime_error("serial line " + name + ": " + std::strerror(errno));
  port.fd_ = fd;
  port.baud_ = baud;
  port.path_ = name;
  return port;
}

SerialPort::~SerialPort() { close(); }

SerialPort::SerialPort(SerialPort&& other) noexcept
    : fd_(other.fd_), baud_(other.baud_), path_(std::move(other.path_)), info_(other.info_) {
  other.fd_ = -1;
}

SerialPort& SerialPort::operator=(SerialPort&& other) noexcept {
  if (this != &other) {
    close();
    fd_ = other.fd_;
    baud_ = other.baud_;
    path_ = std::move(other.path_);
    info_ = other.info_;
    other.fd_ = -1;
  }
  return *this;
}

void SerialPort::close() noexcept {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

void SerialPort::set_baud(std::uint32_t baud) {
  if (baud == 0 || baud > 4'500'000)
    throw std::runtime_error("serial port " + path_ + ": baud rate " + std::to_string(baud) +
                             " out of range (1 .. 4500000)");
  termios2 tio{};
  if (ioctl(fd_, TCGETS2, &tio) != 0)
    throw std::runtime_error("serial port " + path_ + ": TCGETS2 failed: " + std::strerror(errno));
  // Raw 8N1, no flow control, no echo, no signals, no translation.
  tio.c_iflag &= ~static_cast<tcflag_t>(IGNBRK | BRKINT | PARMRK | ISTRIP | INLCR | IGNCR | ICRNL |
                                        IXON | IXOFF | IXANY);
  tio.c_oflag &= ~static_cast<tcflag_t>(OPOST);
  tio.c_lflag &= ~static_cast<tcflag_t>(ECHO | ECHONL | ICANON | ISIG | IEXTEN);
  tio.c_cflag &= ~static_cast<tcflag_t>(CSIZE | PARENB | CSTOPB | CRTSCTS | CBAUD);
  tio.c_cflag |= CS8 | CREAD | CLOCAL | BOTHER;
  tio.c_cflag &= ~static_cast<tcflag_t>(CIBAUD);
  tio.c_cflag |= static_cast<tcflag_t>(BOTHER) << IBSHIFT;
  tio.c_ispeed = baud;
  tio.c_ospeed = baud;
  tio.c_cc[VMIN] = 0;
  tio.c_cc[VTIME] = 0;
  if (ioctl(fd_, TCSETS2, &tio) != 0)
    throw std::runtime_error("serial port " + path_ + ": cannot set " + std::to_string(baud) +
                             " baud: " + std::strerror(errno));
  baud_ = baud;
}

bool SerialPort::write_all(const std::uint8_t* data, std::size_t n,
                           std::int64_t deadline_ns) noexcept {
  std::size_t done = 0;
  while (done < n) {
    const ssize_t w = ::write(fd_, data + done, n - done);
    if (w > 0) {
      done += static_cast<std::size_t>(w);
      continue;
    }
    if (w < 0 && errno == EINTR) continue;
    if (w < 0 && errno != EAGAIN) return false;
    const bool ready = wait_fd(fd_, POLLOUT, deadline_ns);
    note_wait_end(deadline_ns);
    if (!ready) return false;
  }
  return true;
}

long SerialPort::read_some(std::uint8_t* buffer, std::size_t capacity,
                           std::int64_t deadline_ns) noexcept {
  return read_some(buffer, capacity, deadline_ns, 0, 0);
}

long SerialPort::read_some(std::uint8_t* buffer, std::size_t capacity, std::int64_t deadline_ns,
                           std::int64_t spin_from_ns, std::int64_t spin_until_ns) noexcept {
  for (;;) {
    const ssize_t r = ::read(fd_, buffer, capacity);
    if (r > 0) return static_cast<long>(r);
    if (r < 0 && errno == EINTR) continue;
    if (r < 0 && errno != EAGAIN) return -1;
    // r == 0 on a tty with VMIN=0 means "nothing yet" (a hung-up pty reads EIO instead).
    const std::int64_t now = rt::monotonic_now_ns();
    if (now >= deadline_ns) return 0;
    if (now >= spin_from_ns && now < spin_until_ns) continue;  // busy wait: read again
    const std::int64_t wake = now < spin_from_ns ? std::min(spin_from_ns, deadline_ns) : deadline_ns;
    const bool ready = wait_fd(fd_, POLLIN, wake);
    note_wait_end(wake);
    if (!ready && wake == deadline_ns) return 0;
  }
}

void SerialPort::note_wait_end(std::int64_t bound_ns) noexcept {
  const std::int64_t late = rt::monotonic_now_ns() - bound_ns;
  if (late > wait_lateness_ns_) wait_lateness_ns_ = late;
}

void SerialPort::flush_input() noexcept {
  if (fd_ >= 0) ioctl(fd_, TCFLSH, TCIFLUSH);
}

std::size_t SerialPort::discard_pending(std::uint8_t* scratch, std::size_t capacity) noexcept {
  std::size_t dropped = 0;
  for (int i = 0; i < 64; ++i) {  // bounded: a babbling device cannot hold the loop here
    const ssize_t r = ::read(fd_, scratch, capacity);
    if (r > 0) {
      dropped += static_cast<std::size_t>(r);
      continue;
    }
    if (r < 0 && errno == EINTR) continue;
    break;
  }
  return dropped;
}

std::int64_t SerialPort::wire_time_ns(std::size_t bytes) const noexcept {
  if (baud_ == 0) return 0;
  return static_cast<std::int64_t>(bytes) * 10 * rt::kNsPerSec / baud_;
}

}  // namespace capstep::drivers
