#include "tools/telemetry/crc32.hpp"

#include <array>

namespace capstep::telemetry {
namespace {

/// One byte at a time through a 256-entry table: the logger checksums well under 1 MB/s, so the
/// table-per-byte form is fast enough and easy to check against the polynomial.
constexpr std::array<std::uint32_t, 256> make_table() noexcept {
  std::array<std::uint32_t, 256> t{};
  for (std::uint32_t i = 0; i < 256; ++i) {
    std::uint32_t c = i;
    for (int k = 0; k < 8; ++k) c = (c & 1U) != 0 ? 0xEDB88320U ^ (c >> 1) : c >> 1;
    t[i] = c;
  }
  return t;
}

constexpr std::array<std::uint32_t, 256> kTable = make_table();

}  // namespace

void Crc32::update(const void* data, std::size_t size) noexcept {
  const auto* p = static_cast<const unsigned char*>(data);
  std::uint32_t c = state_;
  for (std::size_t i = 0; i < size; ++i) c = kTable[(c ^ p[i]) & 0xFFU] ^ (c >> 8);
  state_ = c;
}

std::uint32_t crc32(std::string_view bytes) noexcept {
  Crc32 c;
  c.update(bytes);
  return c.value();
}

}  // namespace capstep::telemetry
