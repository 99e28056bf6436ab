#pragma once
/// An MCAP writer (mcap.dev/spec) for the robot process's logger thread: schemas, channels and
/// messages go into chunks of about `chunk_size` uncompressed bytes, each compressed with zstd
/// and followed by one message index per channel; close() writes the data-end record with the
/// data section's CRC, then the summary (schemas, channels, statistics with per-channel message
/// counts, chunk indexes, metadata indexes), the summary offsets and the footer with the
/// summary's CRC. Every chunk carries the CRC of its uncompressed records.
///
/// A file cut short (the process killed) keeps every chunk written so far: readers that scan
/// from the start read them without the summary. Not for the loop: it allocates and writes files.
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "tools/telemetry/crc32.hpp"
#include "tools/telemetry/mcap_format.hpp"
#include "tools/telemetry/zstd_codec.hpp"

namespace capstep::telemetry {

struct McapWriterOptions {
  std::string profile;              ///< the header's profile ("" = none of the well-known ones)
  std::string library = "capstep";  ///< the header's writer name
  bool compress = true;             ///< zstd chunks (else uncompressed)
  /// zstd's default: level 9 makes run logs ~15 % smaller but costs 3x the CPU in bursts that
  /// compete with the devices' threads on a small machine (docs/telemetry.md).
  int zstd_level = 3;
  /// Uncompressed bytes before a chunk is closed: ~0.4 s of a 1 kHz run, so each compression is
  /// a short burst and a killed run loses little; larger chunks compress no better.
  std::size_t chunk_size = 256U << 10;
};

class McapWriter {
 public:
  /// Creates `path` and writes the magic and header. Throws std::runtime_error naming the path,
  /// the reason and the fix when it cannot be created.
  McapWriter(const std::filesystem::path& path, McapWriterOptions options = {});
  /// Finishes the file if close() was not called (errors are then swallowed).
  ~McapWriter();
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;

  /// A schema (`encoding` e.g. "jsonschema"); returns its id (1, 2, ...).
  std::uint16_t add_schema(std::string_view name, std::string_view encoding, std::string_view data);
  /// A channel on `topic` with messages in `message_encoding` (e.g. "json"); returns its id.
  std::uint16_t add_channel(std::uint16_t schema_id, std::string_view topic,
                            std::string_view message_encoding, const StringMap& metadata = {});
  /// A metadata record (name and key/value pairs), indexed in the summary.
  void add_metadata(std::string_view name, const StringMap& values);
  /// One message; `log_time_ns` also serves as its publish time.
  void write(std::uint16_t channel_id, std::uint64_t log_time_ns, std::string_view data);
  /// Writes the last chunk, the summary and the footer, and closes the file. Throws on a write
  /// error. Idempotent.
  void close();

  std::uint64_t message_count() const noexcept { return message_count_; }
  /// Messages written on `channel_id` (0 for an unknown id).
  std::uint64_t message_count(std::uint16_t channel_id) const noexcept;
  std::uint32_t chunk_count() const noexcept { return static_cast<std::uint32_t>(chunks_.size()); }
  /// Bytes in the file so far (the open chunk not included).
  std::uint64_t bytes_written() const noexcept { return offset_; }
  const std::filesystem::path& path() const noexcept { return path_; }

 private:
  struct ChannelState {
    std::string record;  // the channel record, repeated in the summary
    std::uint64_t count = 0;
    std::vector<std::uint64_t> index;  // this chunk: log time, offset pairs
  };
  struct ChunkIndexEntry {
    std::uint64_t start_ns, end_ns, offset, length, index_length, compressed, uncompressed;
    std::vector<std::pair<std::uint16_t, std::uint64_t>> index_offsets;
  };
  void emit(std::string_view bytes);
  void flush_chunk();
  std::string summary(std::uint64_t summary_start, std::string& offsets) const;

  std::filesystem::path path_;
  McapWriterOptions options_;
  std::FILE* file_ = nullptr;
  std::uint64_t offset_ = 0;
  Crc32 data_crc_;
  ZstdCompressor zstd_;
  std::vector<std::string> schemas_;    // schema records, repeated in the summary
  std::vector<ChannelState> channels_;  // [id - 1]
  std::vector<ChunkIndexEntry> chunks_;
  std::vector<std::string> metadata_index_;
  std::string chunk_;  // the open chunk's uncompressed records
  std::uint64_t chunk_start_ns_ = 0, chunk_end_ns_ = 0;
  bool chunk_has_messages_ = false;
  std::uint64_t message_count_ = 0, start_ns_ = 0, end_ns_ = 0;
  std::string scratch_;
};

}  // namespace capstep::telemetry
