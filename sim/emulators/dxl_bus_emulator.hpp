#pragma once
/// A Dynamixel Protocol 2.0 bus served on a pseudo-terminal: point any client (capstep's driver,
/// `capstep dxl`, a DynamixelSDK program) at slave_path() and it talks to emulated servos that
/// answer as real ones do: control table, status return level, return delay time, error bits
/// and the alert bit, Sync/Bulk Read replies in the order the IDs were listed, Fast Sync/Bulk
/// Read combined replies (X-series models only).
///
/// pty facts this relies on (protocols.md "Emulating a Dynamixel bus on a pty"): the emulator
/// holds its own slave fd (so the master never reads EIO while a client reopens the port), sets
/// raw termios once before publishing the path, and models wire time itself when asked (a pty
/// ignores the baud rate). Runs on its own (non-real-time) thread.
#include <atomic>
#include <cstdint>
#include <mutex>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "drivers/dxl/packet_parser.hpp"
#include "sim/emulators/emulated_servo.hpp"
#include "sim/emulators/instruction_trace.hpp"
#include "sim/emulators/servo_backend.hpp"

namespace capstep::sim {

/// Fault injection, applied to status packets (and their bytes) the emulator sends.
struct DxlFaults {
  double drop_status = 0.0;  ///< fraction of status packets never sent
  double corrupt_byte = 0.0;  ///< fraction of sent bytes with one bit flipped
  double delay_status = 0.0;  ///< fraction of status packets sent `delay_ns` late
  std::int64_t delay_ns = 5'000'000;
  std::uint64_t seed = 1;
};

/// What the emulator did (injected faults are counted so tests can compare with the driver).
struct DxlEmulatorCounters {
  std::uint64_t instructions = 0;
  std::uint64_t status_sent = 0;
  std::uint64_t status_dropped = 0;
  std::uint64_t status_corrupted = 0;  ///< status packets with at least one flipped bit
  std::uint64_t bytes_corrupted = 0;
  std::uint64_t status_delayed = 0;
  std::uint64_t to_removed_servo = 0;  ///< replies a removed servo would have sent
};

/// What the client talks to: a pty (any serial client, the kernel's tty path) or one end of a
/// socketpair(AF_UNIX, SOCK_STREAM) that the client adopts (drivers::SerialPort::adopt): the
/// same bytes without the tty layer's flip-buffer worker between the two ends.
enum class DxlTransport : std::uint8_t { pty, socket };

struct DxlBusEmulatorOptions {
  /// Model wire time: each status is written when its last byte would have arrived at `baud`
  /// (10 bits per byte) after the instruction's own wire time and the return delay.
  bool model_wire_time = false;
  std::uint32_t baud = 1'000'000;
  DxlFaults faults{};
  /// SCHED_FIFO priority for the serving thread (0 = normal); for wire-time measurements on a
  /// busy machine. Ignored when not permitted.
  int rt_priority = 0;
  /// Pin the serving thread to this CPU (-1: no pinning). On the CPU of the client's thread,
  /// an instruction is taken up the moment the client blocks waiting for the reply, instead
  /// of waiting for another CPU to reschedule (which a non-preemptible kernel path there can
  /// hold off for milliseconds).
  int rt_cpu = -1;
  DxlTransport transport = DxlTransport::pty;
  /// After its last reply the emulator busy-polls for the next instruction this long before it
  /// sleeps in poll(), as a servo's UART is always listening (0 = always poll()). Socket
  /// transport only: on a pty the spin would hold off the kernel worker that delivers the bytes.
  std::int64_t listen_spin_ns = 0;
};

class DxlBusEmulator {
 public:
  /// Servo i of `servos` is the backend's servo i, whatever the order of the IDs.
  DxlBusEmulator(std::vector<EmulatedServoConfig> servos, ServoBackend& backend,
                 const DxlBusEmulatorOptions& options = {});
  ~DxlBusEmulator();
  DxlBusEmulator(const DxlBusEmulator&) = delete;
  DxlBusEmulator& operator=(const DxlBusEmulator&) = delete;

  /// The pty slave path clients open (valid from construction); "socketpair" for the socket
  /// transport.
  const std::string& slave_path() const noexcept { return slave_path_; }
  /// Socket transport: the client's end (ownership passes to the caller; -1 after the first
  /// call and for the pty transport).
  int take_client_fd() noexcept;
  /// Starts / stops the serving thread (the destructor stops it).
  void start();
  void stop();

  /// Fault injection, callable from any thread.
  void set_faults(const DxlFaults& faults);
  void remove_servo(std::uint8_t id);
  void restore_servo(std::uint8_t id);
  void set_hardware_error(std::uint8_t id, std::uint8_t bits);
  void set_model_wire_time(bool on, std::uint32_t baud);
  /// The replies to the next read instruction (Read, Sync or Fast Sync Read) are held back and
  /// written only when the instruction after it has arrived, just before that one is answered:
  /// one request answered late, as a reply delayed past the master's timeout by USB latency.
  void answer_next_read_late();
  DxlEmulatorCounters counters();
  /// Records every read instruction served into `ring` (nullptr: none). Call before start();
  /// read the ring after stop().
  void set_trace(InstructionTraceRing* ring) noexcept { trace_ = ring; }

 private:
  void run();
  void handle(const dxl::Packet& packet, std::int64_t received_ns);
  /// Starts the trace record of `packet` when it is a traced read instruction.
  void trace_begin(const dxl::Packet& packet, std::int64_t woke_ns, std::int64_t first_rx_ns,
                   std::int64_t last_rx_ns);
  EmulatedServo* find(std::uint8_t id);
  bool answers(const EmulatedServo& s, std::uint8_t inst) const;
  void send_status(EmulatedServo& s, std::uint8_t error_number, const std::uint8_t* data,
                   std::size_t n);
  void send_raw(const std::uint8_t* data, std::size_t n, std::uint8_t return_delay_2us);
  void write_out(const std::uint8_t* data, std::size_t n);
  /// Writes the replies gathered for the instruction being served in one write().
  void flush_replies();
  void wait_until(std::int64_t t_ns);

  std::mutex mutex_;  ///< guards servos_, faults_, options_, counters_
  std::vector<EmulatedServo> servos_;
  std::vector<bool> removed_;
  DxlBusEmulatorOptions options_;
  DxlEmulatorCounters counters_{};
  std::mt19937_64 rng_;
  dxl::PacketParser parser_{dxl::PacketParser::Mode::instruction};
  int master_ = -1;
  int slave_hold_ = -1;  ///< pty: our own slave fd; socket: the client's end until taken
  std::uint32_t client_baud_ = 0;  ///< the client's baud for this batch (0: not known)
  std::string slave_path_;
  std::atomic<bool> running_{false};
  std::thread thread_;
  std::int64_t wire_free_ns_ = 0;  ///< when the modelled wire is next idle
  std::vector<std::uint8_t> out_;
  bool answer_late_pending_ = false;  ///< answer_next_read_late() asked, not yet applied
  bool holding_ = false;              ///< the instruction being served is answered late
  std::vector<std::uint8_t> held_;    ///< its replies, written before the next is answered
  /// Replies to one instruction that are due at once (no wire time to wait out), written
  /// together as a bus delivers them back to back: one write() and one client wake-up per
  /// instruction instead of one per status packet, each of which let the client preempt the
  /// emulator mid-reply when both share a CPU.
  std::vector<std::uint8_t> replies_;
  InstructionTraceRing* trace_ = nullptr;
  InstructionTrace current_{};     ///< the traced instruction being served
  bool tracing_ = false;           ///< current_ is filled in by send_raw
  std::uint64_t present_seq_ = 0;  ///< Sync / Fast Sync Read instructions received
  std::uint64_t slow_seq_ = 0;     ///< Read instructions received
};

}  // namespace capstep::sim
