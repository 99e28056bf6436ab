#pragma once
/// Protocol 2.0 packet encoding into caller-provided buffers (no allocation; safe in the loop).
/// Every encoder returns the packet size in bytes, or 0 when the packet does not fit `capacity`
/// (or an argument is out of range). Byte stuffing (an FD inserted after every FF FF FD in the
/// instruction and parameters) is applied before the CRC, as the e-manual prescribes.
#include <cstddef>
#include <cstdint>
#include <span>

#include "drivers/dxl/protocol.hpp"

namespace capstep::dxl {

/// Writes one packet: begin(), then parameters, then finish().
class PacketBuilder {
 public:
  PacketBuilder(std::uint8_t* buffer, std::size_t capacity) noexcept
      : buf_(buffer), cap_(capacity) {}

  /// Starts a packet for `id` with instruction (or 0x55 for a status packet) `inst`.
  void begin(std::uint8_t id, std::uint8_t inst) noexcept;
  void begin(std::uint8_t id, Instruction inst) noexcept {
    begin(id, static_cast<std::uint8_t>(inst));
  }
  void u8(std::uint8_t v) noexcept;
  void u16(std::uint16_t v) noexcept;
  void u32(std::uint32_t v) noexcept;
  void bytes(const std::uint8_t* data, std::size_t n) noexcept;
  /// Stuffs, fills LEN and appends the CRC. `stuff` = false only for the Fast status format.
  /// Returns the packet size, or 0 on overflow.
  std::size_t finish(bool stuff = true) noexcept;
  /// Running CRC over everything written so far (Fast status per-device CRC; unstuffed packets).
  std::uint16_t running_crc() const noexcept;
  bool overflow() const noexcept { return overflow_; }

 private:
  std::uint8_t* buf_;
  std::size_t cap_;
  std::size_t size_ = 0;
  bool overflow_ = false;
};

/// One entry of a Bulk Read / Fast Bulk Read.
struct BulkReadItem {
  std::uint8_t id;
  std::uint16_t address;
  std::uint16_t length;
};

/// One entry of a Bulk Write; `data` holds `length` bytes.
struct BulkWriteItem {
  std::uint8_t id;
  std::uint16_t address;
  std::uint16_t length;
  const std::uint8_t* data;
};

using Buffer = std::span<std::uint8_t>;
using Bytes = std::span<const std::uint8_t>;

std::size_t encode_ping(Buffer out, std::uint8_t id) noexcept;
std::size_t encode_read(Buffer out, std::uint8_t id, std::uint16_t address,
                        std::uint16_t length) noexcept;
std::size_t encode_write(Buffer out, std::uint8_t id, std::uint16_t address, Bytes data) noexcept;
std::size_t encode_reg_write(Buffer out, std::uint8_t id, std::uint16_t address,
                             Bytes data) noexcept;
std::size_t encode_action(Buffer out, std::uint8_t id) noexcept;
std::size_t encode_reboot(Buffer out, std::uint8_t id) noexcept;
/// Clear of the multi-turn position (option 0x01 followed by the fixed key 44 58 4C 22).
std::size_t encode_clear(Buffer out, std::uint8_t id) noexcept;
/// Factory reset. The tool only: the loop never resets a servo.
std::size_t encode_factory_reset(Buffer out, std::uint8_t id, FactoryReset option) noexcept;
/// Sync Read of `length` bytes at `address` from each of `ids` (replies come one per ID, in order).
std::size_t encode_sync_read(Buffer out, std::uint16_t address, std::uint16_t length,
                             Bytes ids) noexcept;
/// Fast Sync Read (X-series firmware >= 45): one combined status packet answers.
std::size_t encode_fast_sync_read(Buffer out, std::uint16_t address, std::uint16_t length,
                                  Bytes ids) noexcept;
/// Sync Write; `data` holds ids.size() * length bytes, servo k's at k * length.
std::size_t encode_sync_write(Buffer out, std::uint16_t address, std::uint16_t length, Bytes ids,
                              Bytes data) noexcept;
std::size_t encode_bulk_read(Buffer out, std::span<const BulkReadItem> items) noexcept;
std::size_t encode_fast_bulk_read(Buffer out, std::span<const BulkReadItem> items) noexcept;
std::size_t encode_bulk_write(Buffer out, std::span<const BulkWriteItem> items) noexcept;
/// A status packet (what a servo sends; used by the emulator and tests).
std::size_t encode_status(Buffer out, std::uint8_t id, std::uint8_t error, Bytes data) noexcept;

/// Little-endian helpers.
constexpr std::uint16_t get_u16(const std::uint8_t* p) noexcept {
  return static_cast<std::uint16_t>(p[0] | (p[1] << 8));
}
constexpr std::uint32_t get_u32(const std::uint8_t* p) noexcept {
  return static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8) |
         (static_cast<std::uint32_t>(p[2]) << 16) | (static_cast<std::uint32_t>(p[3]) << 24);
}
constexpr void put_u16(std::uint8_t* p, std::uint16_t v) noexcept {
  p[0] = static_cast<std::uint8_t>(v & 0xFF);
  p[1] = static_cast<std::uint8_t>(v >> 8);
}
constexpr void put_u32(std::uint8_t* p, std::uint32_t v) noexcept {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<std::uint8_t>((v >> (8 * i)) & 0xFF);
}

}  // namespace capstep::dxl
