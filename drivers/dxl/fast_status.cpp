#include "drivers/dxl/fast_status.hpp"

#include <cstring>

#include "drivers/dxl/crc.hpp"

namespace capstep::dxl {

namespace {
/// Walks the per-device blocks; `length_of(k)` gives device k's data length.
template <typename LengthOf>
std::size_t split(const Packet& packet, std::size_t count, LengthOf length_of,
                  std::span<FastStatusEntry> out) noexcept {
  if (!packet.is_fast_status() || packet.raw_size < kMinPacketSize + 1) return 0;
  const std::uint8_t* raw = packet.raw;
  std::size_t pos = 8;  // first device's ERR byte
  std::size_t expected_end = 8;
  for (std::size_t k = 0; k < count; ++k) expected_end += 4u + length_of(k);
  if (expected_end != packet.raw_size || count > out.size()) return 0;
  std::uint16_t crc = crc16(raw, pos);
  for (std::size_t k = 0; k < count; ++k) {
    const std::uint16_t len = length_of(k);
    crc = crc16_update(crc, raw + pos, 2u + len);
    const std::uint16_t embedded =
        static_cast<std::uint16_t>(raw[pos + 2 + len] | (raw[pos + 3 + len] << 8));
    if (embedded != crc) return k;
    out[k].error = raw[pos];
    out[k].id = raw[pos + 1];
    out[k].data = raw + pos + 2;
    out[k].length = len;
    crc = crc16_update(crc, raw + pos + 2 + len, 2);  // the running CRC includes earlier CRCs
    pos += 4u + len;
  }
  return count;
}
}  // namespace

std::size_t split_fast_sync_status(const Packet& packet, std::uint16_t length,
                                   std::span<FastStatusEntry> out) noexcept {
  if (packet.raw_size < kMinPacketSize + 1) return 0;
  const std::size_t body = packet.raw_size - 8;
  if (body % (4u + length) != 0) return 0;
  return split(packet, body / (4u + length), [length](std::size_t) { return length; }, out);
}

std::size_t split_fast_bulk_status(const Packet& packet, std::span<const std::uint16_t> lengths,
                                   std::span<FastStatusEntry> out) noexcept {
  return split(packet, lengths.size(), [lengths](std::size_t k) { return lengths[k]; }, out);
}

std::size_t encode_fast_status(std::span<std::uint8_t> buffer,
                               std::span<const FastStatusEntry> entries) noexcept {
  std::size_t total = 8;
  for (const auto& e : entries) total += 4u + e.length;
  if (entries.empty() || total > buffer.size() || total - kHeaderSize > kMaxLength) return 0;
  std::uint8_t* b = buffer.data();
  const std::size_t length_field = total - kHeaderSize;
  const std::uint8_t header[8] = {0xFF, 0xFF, 0xFD, 0x00, kBroadcastId,
                                  static_cast<std::uint8_t>(length_field & 0xFF),
                                  static_cast<std::uint8_t>(length_field >> 8), 0x55};
  std::memcpy(b, header, 8);
  std::size_t pos = 8;
  for (const auto& e : entries) {
    b[pos] = e.error;
    b[pos + 1] = e.id;
    if (e.length > 0) std::memcpy(b + pos + 2, e.data, e.length);
    const std::uint16_t crc = crc16(b, pos + 2 + e.length);
    b[pos + 2 + e.length] = static_cast<std::uint8_t>(crc & 0xFF);
    b[pos + 3 + e.length] = static_cast<std::uint8_t>(crc >> 8);
    pos += 4u + e.length;
  }
  return pos;
}

}  // namespace capstep::dxl
