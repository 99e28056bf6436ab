#pragma once
/// CRC-32 (IEEE 802.3, reflected polynomial 0xEDB88320, initial and final XOR 0xFFFFFFFF): the
/// checksum MCAP uses for chunks, the data section and the summary. Incremental: feed pieces in
/// order through update() and read value() at any point. Logger thread (not the loop).
#include <cstddef>
#include <cstdint>
#include <string_view>

namespace capstep::telemetry {

class Crc32 {
 public:
  /// Adds `size` bytes at `data` to the checksum.
  void update(const void* data, std::size_t size) noexcept;
  void update(std::string_view bytes) noexcept { update(bytes.data(), bytes.size()); }
  /// The checksum of everything added so far.
  std::uint32_t value() const noexcept { return ~state_; }

 private:
  std::uint32_t state_ = 0xFFFFFFFFU;
};

/// The CRC-32 of one buffer.
std::uint32_t crc32(std::string_view bytes) noexcept;

}  // namespace capstep::telemetry
