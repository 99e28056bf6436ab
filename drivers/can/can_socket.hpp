#pragma once
/// SocketCAN CAN_RAW socket for the loop: non-blocking, drains every pending frame per cycle
/// with recvmmsg into preallocated buffers, filters by ID in the kernel where the socket
/// supports it (CAN_RAW_FILTER) and always again in user space (so an fd that is not a CAN
/// socket, such as one end of socketpair(AF_UNIX, SOCK_SEQPACKET) in tests, behaves the same),
/// counts and surfaces error frames (bus-off, error passive, restarted, controller overflow)
/// and takes receive timestamps (SO_TIMESTAMPNS, wall clock) plus the CLOCK_MONOTONIC read time.
/// Opening and configuring may allocate and throw; drain() and send() are loop functions.
#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace capstep::can {

inline constexpr std::uint32_t kEffFlag = 0x80000000u;
inline constexpr std::uint32_t kRtrFlag = 0x40000000u;
inline constexpr std::uint32_t kErrFlag = 0x20000000u;
inline constexpr std::uint32_t kSffMask = 0x000007FFu;
inline constexpr std::uint32_t kEffMask = 0x1FFFFFFFu;
inline constexpr std::uint32_t kInvFilter = 0x20000000u;
/// Mask for an exact 11-bit ID (extended frames with the same low bits do not pass).
inline constexpr std::uint32_t kExactSffMask = kEffFlag | kRtrFlag | kSffMask;

/// One classic CAN frame as received.
struct Frame {
  std::uint32_t can_id = 0;  ///< ID plus the EFF/RTR/ERR flags, as in struct can_frame
  std::uint8_t len = 0;
  std::array<std::uint8_t, 8> data{};
  std::int64_t rx_realtime_ns = 0;  ///< kernel receive timestamp (CLOCK_REALTIME), 0 if none
  std::int64_t rx_monotonic_ns = 0;  ///< CLOCK_MONOTONIC time the frame was read
};

/// A frame passes when (frame_id & mask) == (id & mask); kInvFilter in `id` inverts it.
struct Filter {
  std::uint32_t id = 0;
  std::uint32_t mask = 0;
};

struct CanCounters {
  std::uint64_t frames = 0;  ///< data frames delivered
  std::uint64_t filtered_out = 0;
  std::uint64_t error_frames = 0;
  std::uint64_t bus_off = 0;
  std::uint64_t error_passive = 0;
  std::uint64_t error_warning = 0;
  std::uint64_t restarted = 0;
  std::uint64_t rx_overflow = 0;  ///< controller RX overflow (error frame)
  std::uint64_t tx_overflow = 0;
  std::uint64_t lost_arbitration = 0;
  std::uint64_t protocol_errors = 0;
  std::uint64_t ack_errors = 0;
  std::uint64_t bus_errors = 0;
  std::uint64_t tx_timeouts = 0;
  std::uint64_t bad_records = 0;  ///< reads that were not one 16-byte can_frame
  std::uint64_t rx_queue_dropped = 0;  ///< socket receive-queue drops (SO_RXQ_OVFL), if known
  std::uint64_t send_failures = 0;
};

/// Controller state derived from error frames.
struct CanBusState {
  bool bus_off = false;
  bool error_passive = false;
  bool error_warning = false;
  std::uint8_t tx_error_count = 0;
  std::uint8_t rx_error_count = 0;
};

class CanSocket {
 public:
  CanSocket() = default;
  /// CAN_RAW socket bound to `interface` (e.g. "can0", "vcan0"). Throws with the fix when the
  /// kernel has no AF_CAN (EAFNOSUPPORT) or the interface does not exist.
  static CanSocket open_interface(const std::string& interface);
  /// Test/emulation hook: connects to a SOCK_SEQPACKET unix socket at `path` whose records are
  /// struct can_frame (a device emulator in another process; `capstep emulate-devices`). Throws
  /// with the fix when nothing listens there.
  static CanSocket open_unix(const std::string& path);
  /// Adopts an already-open fd (a CAN socket, or a SOCK_SEQPACKET stand-in in tests).
  static CanSocket adopt(int fd, bool owns_fd = true);
  ~CanSocket();
  CanSocket(CanSocket&& other) noexcept;
  CanSocket& operator=(CanSocket&& other) noexcept;
  CanSocket(const CanSocket&) = delete;
  CanSocket& operator=(const CanSocket&) = delete;

  /// Sets the ID filters (empty = accept every data frame). Returns true when the kernel
  /// filters too; user-space filtering applies either way.
  bool set_filters(std::span<const Filter> filters);
  /// Error classes to receive (CAN_RAW_ERR_FILTER); returns false where unsupported.
  bool set_error_mask(std::uint32_t mask);
  bool set_loopback(bool on);
  bool set_recv_own_messages(bool on);

  /// Reads pending frames without blocking until none are left or `out` is full (the rest stay
  /// queued); data frames passing the filters go to `out`. Error frames update state() and
  /// counters(). Returns the number of frames stored. Loop function.
  std::size_t drain(std::span<Frame> out) noexcept;
  /// Sends one frame without blocking; false if the queue is full or on error. Loop function.
  bool send(std::uint32_t can_id, const std::uint8_t* data, std::uint8_t len) noexcept;

  int fd() const noexcept { return fd_; }
  bool kernel_filtering() const noexcept { return kernel_filtering_; }
  const CanCounters& counters() const noexcept { return counters_; }
  const CanBusState& state() const noexcept { return state_; }
  /// True when a frame with this ID passes the user-space filters.
  bool passes(std::uint32_t can_id) const noexcept;

  static constexpr std::size_t kBatch = 32;

 private:
  explicit CanSocket(int fd, bool owns);
  void init_buffers();
  void on_error_frame(const Frame& f) noexcept;
  void close() noexcept;

  int fd_ = -1;
  bool owns_ = true;
  bool kernel_filtering_ = false;
  std::vector<Filter> filters_;
  CanCounters counters_{};
  CanBusState state_{};
  std::uint32_t last_rxq_drops_ = 0;
  struct Buffers;
  Buffers* buffers_ = nullptr;  ///< recvmmsg scratch, allocated once
};

/// Human-readable summary of an error frame's classes (tools and logs, not the loop).
std::string describe_error_frame(const Frame& f);

}  // namespace capstep::can
