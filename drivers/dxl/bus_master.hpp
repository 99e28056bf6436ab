#pragma once
/// Dynamixel bus master for the control loop. Per cycle: one Sync Write of goal positions (and,
/// on change, torque enable, P gains, goal currents) and one Sync Read (or Fast Sync Read on an
/// all-X-series bus) of Present Current + Velocity + Position (addresses 126..135, 10 bytes);
/// then, while the budget lasts, one slow item on a round robin (voltage + temperature, or the
/// Hardware Error Status of a servo that raised the alert bit).
///
/// Robustness rules (the reasons this exists instead of DynamixelSDK's group helpers):
/// - every wait is bounded by the cycle deadline and a per-transaction timeout computed from the
///   wire time, so a silent servo costs at most that timeout, never the SDK's ~34 ms;
/// - Sync Read replies arrive one per ID: a missing or corrupted reply does not stop the others
///   being read; faults are counted per servo (timeouts, CRC errors, error numbers, alerts);
/// - stale values are held and flagged with their age; a servo unseen for `missing_after_cycles`
///   is reported missing.
/// The constructor and configure() allocate and may throw; write()/read() are loop functions.
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "drivers/dxl/packet_parser.hpp"
#include "drivers/dxl/read_trace.hpp"
#include "drivers/hardware_interface.hpp"
#include "drivers/serial_port.hpp"

namespace capstep::dxl {

/// One servo of the bus, as the robot config describes it (the config loader fills these).
struct ServoConfig {
  std::uint8_t id = 1;
  std::uint16_t model_number = 0;  ///< expected model (0 = accept whatever answers)
  int direction = 1;  ///< +1 or -1: sign between servo and joint angle
  double zero_offset_rad = 0.0;  ///< joint angle when the servo is at its centre (2048)
  std::uint32_t joint_index = 0;  ///< index in the robot model's joint order
  std::uint16_t nominal_p_gain = 0;  ///< Position P gain for stiffness 1 (0 = never write gains)
};

enum class ReadMode : std::uint8_t { automatic, sync_read, fast_sync_read };

struct BusMasterConfig {
  ReadMode read_mode = ReadMode::automatic;  ///< automatic: Fast Sync Read if all are X-series
  std::uint32_t missing_after_cycles = 50;
  /// The slow item (voltage + temperature, or a hardware error read) every this many cycles;
  /// 1 = every cycle. Larger values save one transaction per cycle.
  std::uint32_t slow_period_cycles = 1;
  /// Extra time allowed per transaction beyond the wire time (USB latency, servo turnaround).
  std::int64_t reply_margin_ns = 2'000'000;
  std::int64_t return_delay_ns = 0;  ///< the servos' Return Delay Time (addr 9 x 2 us)
  /// Busy-wait for a reply from this long before the wire should have carried its last byte
  /// until this long after (0 = always sleep in poll()). Saves the thread wake-up per
  /// transaction at the cost of that much CPU; only for a line whose bytes arrive without a
  /// kernel worker (an emulator's socket): on a tty the spin would hold off the flip-buffer
  /// worker that delivers them.
  std::int64_t spin_window_ns = 0;
  /// Consecutive failed Fast Sync Reads before falling back to plain Sync Read for good.
  std::uint32_t fast_read_fallback_after = 10;
  /// configure(): fail when a servo does not answer a ping (false: start with it missing).
  bool require_all_servos = true;
  std::int64_t configure_timeout_ns = 50'000'000;
};

/// Per-servo fault counters, monotonically increasing.
struct ServoCounters {
  std::uint64_t reads_ok = 0;
  std::uint64_t timeouts = 0;
  std::uint64_t crc_errors = 0;
  std::uint64_t error_status = 0;  ///< status packets with a non-zero error number
  std::uint64_t alerts = 0;  ///< status packets with the alert bit
  std::uint64_t hardware_error_reads = 0;
};

/// Latest state of one servo in raw units, plus freshness.
struct ServoState {
  std::int32_t position_ticks = 2048;
  std::int32_t velocity_raw = 0;
  std::int16_t current_raw = 0;
  std::uint16_t voltage_raw = 0;  ///< 0.1 V
  std::uint8_t temperature_c = 0;
  std::uint8_t hardware_error = 0;  ///< addr 70 bits, read after an alert
  std::uint8_t last_error = 0;  ///< last ERR byte
  bool alert = false;
  bool fresh = false;  ///< read this cycle
  bool ever_read = false;
  std::uint32_t age_cycles = 0;
  std::int64_t last_read_ns = 0;
  ServoCounters counters;
};

/// Bus-wide counters.
struct BusCounters {
  std::uint64_t cycles = 0;
  std::uint64_t write_failures = 0;
  std::uint64_t fast_read_failures = 0;
  std::uint64_t fast_read_fallbacks = 0;
  std::uint64_t deadline_hits = 0;  ///< reads cut short by the cycle deadline
  std::uint64_t tx_bytes = 0;  ///< bytes written to the bus
  std::uint64_t rx_bytes = 0;  ///< bytes read from the bus
  std::uint64_t late_bytes = 0;  ///< stale bytes found before a transaction (late replies)
  /// Replies with a valid CRC but the size of another transaction's (a late reply of an
  /// earlier one): dropped, never taken for the reply awaited nor counted as CRC errors.
  std::uint64_t stale_replies = 0;
  /// Servo timeouts in reads whose wait for the replies woke more than kLateWakeNs after it
  /// should have: the thread was not running (the host stalled), which says nothing about the
  /// servos. The rest of the timeouts are the bus's.
  std::uint64_t timeouts_late_wake = 0;
};

/// A wait that returns this much after its bound slept through a host stall.
inline constexpr std::int64_t kLateWakeNs = 300'000;

class BusMaster {
 public:
  BusMaster(drivers::SerialPort& port, std::span<const ServoConfig> servos,
            const BusMasterConfig& config = {});

  /// Pings every servo, checks its model number, reads present values once. Throws a clear
  /// error for a missing servo (when required) or a model mismatch.
  void configure();
  /// Sends goals (and torque/gains/currents when they change). Loop function.
  bool write(const ActuatorCommand& command, std::int64_t deadline_ns) noexcept;
  /// Reads present current/velocity/position of all servos, then a slow item. Returns true when
  /// at least one servo answered. Loop function.
  bool read(std::int64_t deadline_ns) noexcept;
  /// The same read in three phases, for several buses served by one thread at once
  /// (drivers::RobotHardware): begin_read() sends the present read, take_read() takes the bytes
  /// already received without waiting (true: every reply is in, or there is none to wait for),
  /// end_read() counts what is missing, then does the slow item if the time allows. Between
  /// them the caller waits for fd() to be readable, until read_until_ns() at the latest.
  /// read() is begin_read + its own wait + end_read. Loop functions.
  void begin_read(std::int64_t deadline_ns) noexcept;
  bool take_read() noexcept;
  bool read_complete() const noexcept { return present_complete(); }
  std::int64_t read_until_ns() const noexcept { return present_.until_ns; }
  bool end_read(std::int64_t deadline_ns) noexcept;
  int fd() const noexcept { return port_.fd(); }
  /// Copies the joint values (SI) and statuses into `frame`. Loop function.
  void fill(SensorFrame& frame) const noexcept;

  std::span<const ServoState> states() const noexcept { return states_; }
  std::span<const ServoConfig> servos() const noexcept { return servos_; }
  const BusCounters& counters() const noexcept { return counters_; }
  const ParserCounters& parser_counters() const noexcept { return parser_.counters(); }
  bool using_fast_read() const noexcept { return fast_read_; }
  /// How long the last read()'s waits slept past their deadlines (SerialPort::take_wait_lateness_ns).
  std::int64_t read_wait_lateness_ns() const noexcept { return read_wait_lateness_ns_; }
  /// Records every present and slow read into `ring` from now on (nullptr: stop). The ring
  /// must outlive the master's use of it; set it before the loop starts.
  void set_trace(ReadTraceRing* ring) noexcept { trace_ = ring; }
  /// Bytes of one cycle's transactions (for the wire-time limit of the bus rate).
  std::size_t cycle_tx_bytes() const noexcept;
  std::size_t cycle_rx_bytes() const noexcept;  ///< of the next present read
  /// Reply bytes of a present read of `length` data bytes per servo.
  std::size_t present_rx_size(bool fast, std::uint16_t length) const noexcept;

  static constexpr std::uint16_t kPresentAddress = 126;
  static constexpr std::uint16_t kPresentLength = 10;  ///< current(2) velocity(4) position(4)
  /// Every other present read also asks for Present PWM (124, 2 bytes) before them, so two
  /// consecutive present reads never expect replies of the same length: a reply that comes
  /// one read late (USB latency, an emulator not scheduled) is told apart from the reply
  /// awaited by its size and dropped as stale instead of being taken for this cycle's.
  static constexpr std::uint16_t kPresentLongAddress = 124;
  static constexpr std::uint16_t kPresentLongLength = 12;

 private:
  /// The present read (Sync Read, or Fast Sync Read on an all-X bus) in flight.
  struct PresentRead {
    bool fast = false;
    bool sent = false;         ///< the instruction went out (else nothing to wait for)
    std::uint16_t length = kPresentLength;  ///< data bytes per servo asked for
    std::size_t rx_size = 0;                ///< bytes of the replies
    std::size_t pending = 0;   ///< Sync Read: replies still missing
    bool combined_in = false;  ///< Fast Sync Read: the combined reply arrived
    bool crc_failed = false;   ///< Fast Sync Read: it lacked entries
    std::int64_t until_ns = 0; ///< when waiting for it ends
    bool woke_late = false;    ///< a wait returned more than kLateWakeNs past until_ns
  };
  void begin_present(std::int64_t deadline_ns) noexcept;
  bool present_complete() const noexcept;
  void take_present(long bytes) noexcept;  ///< parses `bytes` bytes at rx_, traced
  void take_present_bytes(long bytes) noexcept;
  bool judge_present(std::int64_t deadline_ns) noexcept;  ///< counts what is missing
  static void note_chunk(ReadTrace& trace, long bytes, std::int64_t now) noexcept;
  void wait_present() noexcept;            ///< receive() until complete or until_ns
  bool end_present(std::int64_t deadline_ns) noexcept;
  void read_slow(std::int64_t deadline_ns) noexcept;
  /// One single-servo transaction; the reply lands in `reply`. Loop function.
  bool transact(std::size_t tx_size, std::uint8_t id, std::size_t reply_data_bytes,
                std::int64_t deadline_ns, std::int64_t timeout_ns, Packet& reply) noexcept;
  /// Drops stale input before a transaction, counting it (no TCFLSH in the loop).
  void clear_input() noexcept;
  void apply_present(std::size_t servo, std::uint8_t error, const std::uint8_t* data) noexcept;
  void note_status_error(std::size_t servo, std::uint8_t error) noexcept;
  std::int64_t transaction_timeout_ns(std::size_t tx_bytes, std::size_t rx_bytes,
                                      std::size_t replies) const noexcept;
  /// Writes a transaction and notes when the wire should be idle again (instruction bytes
  /// queued behind earlier ones, then `rx_bytes` of replies and their return delays).
  bool send(std::size_t tx_bytes, std::size_t rx_bytes, std::size_t replies,
            std::int64_t deadline_ns) noexcept;
  /// read_some bounded by `until`, busy-waiting around the expected end of the replies.
  long receive(std::int64_t until) noexcept;

  drivers::SerialPort& port_;
  std::vector<ServoConfig> servos_;
  std::vector<ServoState> states_;
  std::vector<std::uint8_t> ids_;
  std::array<std::int16_t, 256> index_of_id_{};
  BusMasterConfig config_;
  BusCounters counters_{};
  PacketParser parser_{PacketParser::Mode::status};
  bool fast_read_ = false;
  std::uint32_t fast_fail_streak_ = 0;
  std::vector<std::uint8_t> tx_;
  std::vector<std::uint8_t> rx_;
  std::vector<std::uint8_t> scratch_;
  std::vector<std::uint8_t> received_;
  std::uint64_t present_reads_ = 0;  ///< present reads begun: picks the short or long form
  std::size_t slow_next_ = 0;
  std::int32_t torque_state_ = -1;  ///< -1 unknown, else last sent
  std::vector<std::uint16_t> sent_p_gain_;
  std::vector<std::int16_t> sent_goal_current_;
  std::uint32_t joint_count_ = 0;
  std::uint64_t last_slow_cycle_ = 0;
  std::int64_t read_wait_lateness_ns_ = 0;
  std::int64_t wire_idle_ns_ = 0;  ///< when the bytes written so far are off the wire
  std::int64_t replies_done_ns_ = 0;  ///< when the pending transaction's replies should be in
  PresentRead present_{};
  ReadTraceRing* trace_ = nullptr;
  ReadTrace present_trace_{};      ///< the present read in flight
  ReadTrace tx_trace_{};           ///< the last single transaction (transact)
  std::uint64_t present_seq_ = 0;  ///< present read instructions sent
  std::uint64_t slow_seq_ = 0;     ///< slow read instructions sent
};

}  // namespace capstep::dxl
