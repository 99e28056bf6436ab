#pragma once
/// The MCAP container's byte layout (mcap.dev/spec, major version 0): the magic, the record
/// opcodes, and little-endian field encoders and a bounds-checked decoder shared by the writer
/// and the reader. A record is <opcode u8><content length u64><content>; strings and byte arrays
/// carry a u32 length, maps and arrays a u32 byte length. Logger thread and tools, not the loop.
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace capstep::telemetry {

/// 0x89 "MCAP" '0' "\r\n": begins and ends every file.
inline constexpr std::string_view kMcapMagic{"\x89MCAP0\r\n", 8};

enum class McapOp : std::uint8_t {
  header = 0x01,
  footer = 0x02,
  schema = 0x03,
  channel = 0x04,
  message = 0x05,
  chunk = 0x06,
  message_index = 0x07,
  chunk_index = 0x08,
  attachment = 0x09,
  attachment_index = 0x0A,
  statistics = 0x0B,
  metadata = 0x0C,
  metadata_index = 0x0D,
  summary_offset = 0x0E,
  data_end = 0x0F,
};

/// Record header: opcode and u64 content length.
inline constexpr std::size_t kRecordPrefix = 9;
/// The footer's content: summary_start, summary_offset_start (u64), summary_crc (u32).
inline constexpr std::size_t kFooterContent = 20;

using StringMap = std::vector<std::pair<std::string, std::string>>;

/// Appends little-endian fields to a byte string.
class ByteSink {
 public:
  explicit ByteSink(std::string& out) noexcept : out_(out) {}
  void u8(std::uint8_t v) { out_.push_back(static_cast<char>(v)); }
  void u16(std::uint16_t v) { le(v, 2); }
  void u32(std::uint32_t v) { le(v, 4); }
  void u64(std::uint64_t v) { le(v, 8); }
  /// u32 length, then the bytes.
  void str(std::string_view s) {
    u32(static_cast<std::uint32_t>(s.size()));
    out_.append(s);
  }
  void bytes(std::string_view s) { out_.append(s); }
  /// Map<string, string>: u32 byte length, then key/value strings.
  void string_map(const StringMap& m) {
    std::uint32_t n = 0;
    for (const auto& [k, v] : m) n += static_cast<std::uint32_t>(8 + k.size() + v.size());
    u32(n);
    for (const auto& [k, v] : m) {
      str(k);
      str(v);
    }
  }
  /// Starts a record; returns the offset of its length field for end_record().
  std::size_t begin_record(McapOp op) {
    u8(static_cast<std::uint8_t>(op));
    const std::size_t at = out_.size();
    u64(0);
    return at;
  }
  /// Fills in the content length of the record begun at `length_at`.
  void end_record(std::size_t length_at) {
    const std::uint64_t n = out_.size() - length_at - 8;
    for (int i = 0; i < 8; ++i) out_[length_at + i] = static_cast<char>((n >> (8 * i)) & 0xFFU);
  }

 private:
  void le(std::uint64_t v, int n) {
    for (int i = 0; i < n; ++i) out_.push_back(static_cast<char>((v >> (8 * i)) & 0xFFU));
  }
  std::string& out_;
};

/// Reads little-endian fields from a byte range; throws std::runtime_error naming `what` and the
/// offset when a field runs past the end (a truncated or malformed record).
class ByteSource {
 public:
  ByteSource(std::string_view bytes, std::string what, std::uint64_t base = 0)
      : b_(bytes), what_(std::move(what)), base_(base) {}
  std::uint8_t u8() { return static_cast<std::uint8_t>(take(1)[0]); }
  std::uint16_t u16() { return static_cast<std::uint16_t>(le(2)); }
  std::uint32_t u32() { return static_cast<std::uint32_t>(le(4)); }
  std::uint64_t u64() { return le(8); }
  std::string_view str() { return take(u32()); }
  std::string_view take(std::uint64_t n) {
    if (n > b_.size() - pos_) {
      throw std::runtime_error(what_ + ": truncated at byte " + std::to_string(base_ + pos_) +
                               " (a field of " + std::to_string(n) + " bytes runs past the end)");
    }
    const std::string_view s = b_.substr(pos_, n);
    pos_ += n;
    return s;
  }
  StringMap string_map() {
    ByteSource m(take(u32()), what_, base_ + pos_);
    StringMap out;
    while (!m.done()) {
      std::string k(m.str());
      out.emplace_back(std::move(k), std::string(m.str()));
    }
    return out;
  }
  bool done() const noexcept { return pos_ == b_.size(); }
  std::size_t pos() const noexcept { return pos_; }
  std::uint64_t offset() const noexcept { return base_ + pos_; }
  std::string_view rest() const noexcept { return b_.substr(pos_); }

 private:
  std::uint64_t le(int n) {
    const std::string_view s = take(static_cast<std::uint64_t>(n));
    std::uint64_t v = 0;
    for (int i = n - 1; i >= 0; --i) v = (v << 8) | static_cast<unsigned char>(s[i]);
    return v;
  }
  std::string_view b_;
  std::string what_;
  std::uint64_t base_;
  std::size_t pos_ = 0;
};

}  // namespace capstep::telemetry
