#pragma once
/// CRC-16 of Dynamixel Protocol 2.0: polynomial 0x8005, initial value 0, MSB first, no final XOR
/// (CRC-16/BUYPASS, check value 0xFEE8 for "123456789"). Table form as in the e-manual:
///   i = ((crc >> 8) ^ b) & 0xFF; crc = (crc << 8) ^ table[i]
/// Covers the packet from the first header byte to the last parameter, after byte stuffing.
#include <array>
#include <cstddef>
#include <cstdint>

namespace capstep::dxl {

namespace detail {
constexpr std::array<std::uint16_t, 256> make_crc_table() {
  std::array<std::uint16_t, 256> table{};
  for (std::uint32_t i = 0; i < 256; ++i) {
    std::uint32_t crc = i << 8;
    for (int bit = 0; bit < 8; ++bit) crc = (crc & 0x8000u) ? (crc << 1) ^ 0x8005u : crc << 1;
    table[i] = static_cast<std::uint16_t>(crc & 0xFFFFu);
  }
  return table;
}
}  // namespace detail

/// The 256-entry table (0x0000, 0x8005, 0x800F, 0x000A, ..., 0x0202).
inline constexpr std::array<std::uint16_t, 256> kCrcTable = detail::make_crc_table();

/// Continues a CRC over `n` bytes. Safe in the loop.
constexpr std::uint16_t crc16_update(std::uint16_t crc, const std::uint8_t* data,
                                     std::size_t n) noexcept {
  for (std::size_t k = 0; k < n; ++k) {
    const auto i = static_cast<std::uint8_t>((crc >> 8) ^ data[k]);
    crc = static_cast<std::uint16_t>((crc << 8) ^ kCrcTable[i]);
  }
  return crc;
}

/// CRC of `n` bytes from the initial value 0.
constexpr std::uint16_t crc16(const std::uint8_t* data, std::size_t n) noexcept {
  return crc16_update(0, data, n);
}

static_assert(kCrcTable[1] == 0x8005 && kCrcTable[2] == 0x800F && kCrcTable[3] == 0x000A &&
              kCrcTable[255] == 0x0202);

}  // namespace capstep::dxl
