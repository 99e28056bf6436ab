#pragma once
/// Streaming Protocol 2.0 packet parser: bytes go in as they arrive from the wire, complete and
/// CRC-checked packets come out. Resynchronises on garbage: a bad reserved byte, an impossible
/// ID or length, an unexpected instruction or a CRC failure drops one byte and rescans (the
/// SDK's rule), so a corrupted byte costs at most the packet it hit. Headers followed by FD
/// (a stuffed FF FF FD FD in a payload) are never taken for a packet start. No allocation;
/// safe in the loop.
#include <array>
#include <cstddef>
#include <cstdint>

#include "drivers/dxl/protocol.hpp"

namespace capstep::dxl {

/// A parsed packet. Pointers stay valid until the next call to feed(), next() or reset().
struct Packet {
  std::uint8_t id = 0;
  std::uint8_t instruction = 0;
  /// Status packets: the ERR byte (alert bit 0x80, error number in bits 6..0); else 0.
  std::uint8_t error = 0;
  /// Parameters after the ERR byte (status) or after INST (instruction), unstuffed.
  const std::uint8_t* data = nullptr;
  std::size_t data_size = 0;
  /// The packet as received (still stuffed), header to CRC.
  const std::uint8_t* raw = nullptr;
  std::size_t raw_size = 0;

  bool is_status() const noexcept { return instruction == 0x55; }
  /// Broadcast-ID status: the combined Fast Sync/Bulk Read reply (never stuffed).
  bool is_fast_status() const noexcept { return is_status() && id == kBroadcastId; }
  bool alert() const noexcept { return (error & kAlertBit) != 0; }
  std::uint8_t error_number() const noexcept { return error & kErrorNumberMask; }
};

/// Fault counters of a parser; monotonically increasing.
struct ParserCounters {
  std::uint64_t packets = 0;
  std::uint64_t garbage_bytes = 0;  ///< bytes dropped while searching for a header
  std::uint64_t crc_errors = 0;
  std::uint64_t bad_headers = 0;  ///< reserved byte, ID or length impossible
  std::uint64_t foreign_packets = 0;  ///< valid packets of the other direction (e.g. an echo)
  std::uint64_t overflow_bytes = 0;  ///< bytes refused because the buffer was full
};

class PacketParser {
 public:
  /// `status` expects status packets (the master side); `instruction` expects instruction
  /// packets (a servo or emulator side).
  enum class Mode : std::uint8_t { status, instruction };

  explicit PacketParser(Mode mode = Mode::status) noexcept : mode_(mode) {}

  /// Appends received bytes; returns how many were taken (all unless the buffer is full).
  std::size_t feed(const std::uint8_t* data, std::size_t n) noexcept;
  /// Extracts the next complete packet, if any. Call until it returns false after each feed().
  bool next(Packet& out) noexcept;
  /// Drops everything buffered (e.g. before a new transaction).
  void reset() noexcept { head_ = tail_ = 0; }
  /// Largest LEN accepted (<= kMaxLength). A master that knows the size of the replies it waits
  /// for sets it, so a corrupted length byte cannot make the parser wait for bytes that never come.
  void set_max_length(std::size_t length) noexcept {
    max_length_ = length < kMaxLength ? length : kMaxLength;
  }
  /// IDs of packets that failed their CRC since clear_crc_error_ids() (the ID byte may itself
  /// be the corrupted one, so this attributes faults, it does not prove them).
  bool had_crc_error(std::uint8_t id) const noexcept {
    return (crc_error_ids_[id >> 6] >> (id & 63)) & 1u;
  }
  void clear_crc_error_ids() noexcept { crc_error_ids_ = {}; }
  std::size_t buffered() const noexcept { return tail_ - head_; }
  const ParserCounters& counters() const noexcept { return counters_; }

  static constexpr std::size_t kBufferSize = 2 * kMaxPacketSize;

 private:
  void drop(std::size_t n) noexcept { head_ += n; }
  Mode mode_;
  std::size_t max_length_ = kMaxLength;
  std::array<std::uint64_t, 4> crc_error_ids_{};
  std::size_t head_ = 0;
  std::size_t tail_ = 0;
  ParserCounters counters_{};
  std::array<std::uint8_t, kBufferSize> buf_{};
  std::array<std::uint8_t, kMaxPacketSize> unstuffed_{};
};

/// Removes byte stuffing (the FD after each FF FF FD) from `n` bytes into `out` (capacity >= n).
/// Returns the unstuffed size.
std::size_t unstuff(const std::uint8_t* in, std::size_t n, std::uint8_t* out) noexcept;

}  // namespace capstep::dxl
