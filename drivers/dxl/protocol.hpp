#pragma once
/// Dynamixel Protocol 2.0 constants (ROBOTIS e-manual, "Protocol 2.0"; see
/// shared/reference/protocols.md section 1). Packet layout:
///   FF FF FD 00 | ID | LEN_L LEN_H | INST | params... | CRC_L CRC_H
/// LEN = params + 3 (INST and the CRC). Multi-byte fields are little-endian.
#include <cstddef>
#include <cstdint>

namespace capstep::dxl {

/// Instruction codes (e-manual table "Instruction").
enum class Instruction : std::uint8_t {
  ping = 0x01,
  read = 0x02,
  write = 0x03,
  reg_write = 0x04,
  action = 0x05,
  factory_reset = 0x06,
  reboot = 0x08,
  clear = 0x10,
  backup = 0x20,
  status = 0x55,
  sync_read = 0x82,
  sync_write = 0x83,
  fast_sync_read = 0x8A,
  bulk_read = 0x92,
  bulk_write = 0x93,
  fast_bulk_read = 0x9A,
};

/// Error number in bits 6..0 of a status packet's ERR byte.
enum class StatusError : std::uint8_t {
  none = 0,
  result_fail = 1,
  instruction = 2,
  crc = 3,
  data_range = 4,
  data_length = 5,
  data_limit = 6,
  access = 7,
};

/// Factory Reset options (instruction 0x06). The tool only; never sent by the loop.
enum class FactoryReset : std::uint8_t { all = 0xFF, all_but_id = 0x01, all_but_id_and_baud = 0x02 };

inline constexpr std::uint8_t kBroadcastId = 0xFE;
inline constexpr std::uint8_t kMaxId = 0xFC;  ///< 252, the highest device ID
inline constexpr std::uint8_t kAlertBit = 0x80;
inline constexpr std::uint8_t kErrorNumberMask = 0x7F;
inline constexpr std::size_t kHeaderSize = 7;  ///< FF FF FD 00 ID LEN_L LEN_H
inline constexpr std::size_t kMinPacketSize = 10;  ///< header + INST + CRC
/// Largest LEN accepted by the parser (the SDK's rule: larger means garbage, resync).
inline constexpr std::size_t kMaxLength = 1024;
inline constexpr std::size_t kMaxPacketSize = kHeaderSize + kMaxLength;

/// Total packet size for a LEN field value.
constexpr std::size_t packet_size(std::size_t length_field) { return kHeaderSize + length_field; }

/// True for an ID a device may have (0..252).
constexpr bool is_device_id(std::uint8_t id) { return id <= kMaxId; }

/// Human-readable name of an error number (tool output; not for the loop).
const char* status_error_name(std::uint8_t error_number) noexcept;

}  // namespace capstep::dxl
