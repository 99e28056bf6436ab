#pragma once
/// Serial port for the servo bus: raw 8N1 at an arbitrary baud rate (termios2 / BOTHER, up to
/// 4.5 Mbit/s), optional RS-485 half duplex (TIOCSRS485) for adapters that need the kernel to
/// drive DE/RE, ASYNC_LOW_LATENCY, and a check of the FTDI latency timer. The fd is
/// non-blocking; every wait is a poll() bounded by an absolute CLOCK_MONOTONIC deadline.
/// open() may allocate and throws with a clear message; read/write/flush are loop functions.
#include <cstddef>
#include <cstdint>
#include <string>

namespace capstep::drivers {

struct SerialOptions {
  std::uint32_t baud = 1'000'000;
  /// Ask the kernel to toggle RTS for RS-485 direction (only for adapters without automatic
  /// direction control; FTDI/U2D2 style adapters do it in hardware).
  bool rs485 = false;
  bool low_latency = true;
  /// Warn on stderr (once per process) when an FTDI latency timer is above 1 ms.
  bool warn_latency_timer = true;
};

/// What open() found out about the adapter.
struct SerialInfo {
  int latency_timer_ms = -1;  ///< FTDI /sys latency_timer, -1 when not an FTDI usb-serial
  bool low_latency_set = false;
  bool rs485_set = false;
};

class SerialPort {
 public:
  SerialPort() = default;
  /// Opens, locks (flock, exclusive, released with the fd) and configures `path`. Throws
  /// std::runtime_error naming the device and the fix for a missing device, a permission
  /// problem (dialout group / udev rule), a port another process holds (EBUSY or the lock) or a
  /// non-tty.
  SerialPort(const std::string& path, const SerialOptions& options);
  /// Takes over `fd`, a byte stream that is not a tty (one end of an emulator's socketpair),
  /// as a serial line at `baud`: no termios, the baud only sets wire_time_ns(). Made
  /// non-blocking. Throws std::invalid_argument for a negative fd or a zero baud.
  static SerialPort adopt(int fd, std::uint32_t baud, const std::string& name);
  ~SerialPort();
  SerialPort(SerialPort&& other) noexcept;
  SerialPort& operator=(SerialPort&& other) noexcept;
  SerialPort(const SerialPort&) = delete;
  SerialPort& operator=(const SerialPort&) = delete;

  bool is_open() const noexcept { return fd_ >= 0; }
  int fd() const noexcept { return fd_; }
  const std::string& path() const noexcept { return path_; }
  const SerialInfo& info() const noexcept { return info_; }
  std::uint32_t baud() const noexcept { return baud_; }

  /// Changes the baud rate (termios2 BOTHER). Throws on failure (not a loop function).
  void set_baud(std::uint32_t baud);
  /// Writes all `n` bytes before `deadline_ns`; false on timeout or error.
  bool write_all(const std::uint8_t* data, std::size_t n, std::int64_t deadline_ns) noexcept;
  /// Reads what is available, waiting until at least one byte arrives or `deadline_ns` passes.
  /// Returns the byte count, 0 on timeout, -1 on error.
  long read_some(std::uint8_t* buffer, std::size_t capacity, std::int64_t deadline_ns) noexcept;
  /// As read_some, but from `spin_from_ns` on (until `spin_until_ns`, both absolute) the wait
  /// is a busy loop of non-blocking reads instead of poll(): the bytes are taken the moment they
  /// arrive, without a thread wake-up. Before and after that window the wait sleeps in poll().
  long read_some(std::uint8_t* buffer, std::size_t capacity, std::int64_t deadline_ns,
                 std::int64_t spin_from_ns, std::int64_t spin_until_ns) noexcept;
  /// Discards unread input with TCFLSH (tools, configure). Not for the loop: the kernel's flush
  /// takes the tty buffer lock that the (non-real-time) flip-buffer worker holds while it pushes
  /// data, so a loop thread can wait on a preempted kworker (priority inversion).
  void flush_input() noexcept;
  /// Reads and drops whatever input is pending, without waiting (the loop's way to clear stale
  /// replies). Returns the number of bytes dropped. Loop function.
  std::size_t discard_pending(std::uint8_t* scratch, std::size_t capacity) noexcept;
  /// The longest a wait of this port stayed asleep past the deadline bounding it, since the
  /// last call (then reset): time the scheduler took to wake the thread, not the device's.
  std::int64_t take_wait_lateness_ns() noexcept {
    const std::int64_t v = wait_lateness_ns_;
    wait_lateness_ns_ = 0;
    return v;
  }
  /// Time on the wire for `bytes` bytes at the current baud (10 bits per byte, 8N1), in ns.
  std::int64_t wire_time_ns(std::size_t bytes) const noexcept;
  void close() noexcept;

 private:
  int fd_ = -1;
  std::uint32_t baud_ = 0;
  std::string path_;
  SerialInfo info_{};
  std::int64_t wait_lateness_ns_ = 0;
  void note_wait_end(std::int64_t bound_ns) noexcept;
};

/// FTDI latency timer of a tty (/sys/bus/usb-serial/devices/<tty>/latency_timer), -1 if absent.
/// `sysfs_root` is for tests.
int read_latency_timer_ms(const std::string& tty_path,
                          const std::string& sysfs_root = "/sys/bus/usb-serial/devices");

}  // namespace capstep::drivers
