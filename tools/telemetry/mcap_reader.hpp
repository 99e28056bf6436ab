#pragma once
/// An MCAP reader (mcap.dev/spec) for `capstep log` and the tests: loads a file, checks its magic,
/// footer and summary CRC, and scans the data section from the start, decompressing chunks
/// (zstd or none) and checking every chunk CRC and the data section CRC. A file cut short (no
/// footer) is read up to its last complete record. Errors name the file, the byte offset and
/// what is wrong. Tools only (reads the whole file into memory).
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <string_view>

#include "tools/telemetry/mcap_format.hpp"

namespace capstep::telemetry {

struct McapSchema {
  std::uint16_t id = 0;
  std::string name, encoding, data;
};

struct McapChannel {
  std::uint16_t id = 0, schema_id = 0;
  std::string topic, message_encoding;
  StringMap metadata;
};

/// One message; `data` points into the reader's buffers and is valid during the callback only.
struct McapMessage {
  std::uint16_t channel_id = 0;
  std::uint32_t sequence = 0;
  std::uint64_t log_time_ns = 0, publish_time_ns = 0;
  std::string_view data;
};

struct McapStatistics {
  std::uint64_t message_count = 0;
  std::uint16_t schema_count = 0;
  std::uint32_t channel_count = 0, attachment_count = 0, metadata_count = 0, chunk_count = 0;
  std::uint64_t start_ns = 0, end_ns = 0;
  std::map<std::uint16_t, std::uint64_t> channel_message_counts;
};

/// What a scan of the data section found.
struct McapScan {
  std::map<std::uint16_t, McapSchema> schemas;
  std::map<std::uint16_t, McapChannel> channels;
  std::map<std::uint16_t, std::uint64_t> message_counts;  ///< by channel id
  std::map<std::string, StringMap> metadata;              ///< by record name
  std::uint64_t message_count = 0, start_ns = 0, end_ns = 0;
  std::uint32_t chunk_count = 0;
  std::map<std::string, std::uint32_t> compression;  ///< chunks by compression ("" = none)
  bool data_crc_checked = false;  ///< the data-end record carried a CRC and it matched
};

class McapReader {
 public:
  /// Loads `path`; throws std::runtime_error naming it when it is missing, not an MCAP file, or
  /// its footer or summary is malformed or fails its CRC.
  explicit McapReader(const std::filesystem::path& path);

  const std::string& profile() const noexcept { return profile_; }
  const std::string& library() const noexcept { return library_; }
  /// The file ends with its footer and magic (false: cut short; summary() is then empty).
  bool complete() const noexcept { return complete_; }
  std::uint64_t size_bytes() const noexcept { return bytes_.size(); }

  /// The summary section's copies of the schemas and channels and its statistics record.
  const std::map<std::uint16_t, McapSchema>& summary_schemas() const noexcept { return schemas_; }
  const std::map<std::uint16_t, McapChannel>& summary_channels() const noexcept {
    return channels_;
  }
  const std::optional<McapStatistics>& statistics() const noexcept { return statistics_; }
  std::uint32_t summary_chunk_indexes() const noexcept { return chunk_indexes_; }

  using MessageCallback = std::function<void(const McapChannel&, const McapMessage&)>;
  /// Reads every record of the data section in file order and calls `on_message` (if given) for
  /// each message with its channel. Throws on a malformed record or a CRC mismatch.
  McapScan scan(const MessageCallback& on_message = {}) const;

 private:
  bool read_records(std::string_view records, std::uint64_t base, bool in_chunk, McapScan& out,
                    const MessageCallback& on_message) const;
  void read_summary(std::uint64_t start, std::uint64_t end);
  std::string what(std::uint64_t offset) const;

  std::filesystem::path path_;
  std::string bytes_;
  std::string profile_, library_;
  bool complete_ = false;
  std::uint64_t data_start_ = 0;
  std::map<std::uint16_t, McapSchema> schemas_;
  std::map<std::uint16_t, McapChannel> channels_;
  std::optional<McapStatistics> statistics_;
  std::uint32_t chunk_indexes_ = 0;
};

}  // namespace capstep::telemetry
