#pragma once
/// What `capstep log` reads out of an MCAP file: a summary (schemas, channels, message counts,
/// time span), as text or JSON, and one CSV per channel with the JSON messages flattened into
/// columns. Tools only (allocates, reads whole files).
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "tools/telemetry/mcap_reader.hpp"

namespace capstep::telemetry {

struct LogChannelSummary {
  std::uint16_t id = 0;
  std::string topic, schema_name, schema_encoding, message_encoding;
  std::uint64_t messages = 0;
};

struct LogSummary {
  std::string file, profile, library;
  bool complete = false;  ///< the file has its summary section (it was closed)
  std::uint64_t size_bytes = 0, messages = 0, start_ns = 0, end_ns = 0;
  std::uint32_t chunks = 0;
  std::string compression;  ///< of the chunks: "zstd", "" (none), or "mixed"
  bool data_crc_checked = false;
  std::vector<LogChannelSummary> channels;
  std::vector<McapSchema> schemas;  ///< data left out of the text output
  std::map<std::string, StringMap> metadata;
  double duration_s() const noexcept { return static_cast<double>(end_ns - start_ns) * 1e-9; }
};

/// Reads every record of the file and summarises it. The message counts are the ones the file's
/// statistics record says were written; the scan must find the same, else this throws naming the
/// channel and both counts. A file cut short (no summary) is summarised from the scan alone.
LogSummary summarize_log(const McapReader& reader);
/// Aligned text: one line per channel with its schema, count and rate.
std::string summary_text(const LogSummary& s);
/// The summary as one JSON object (times as decimal strings: ns since the epoch exceed 2^53).
std::string summary_json(const LogSummary& s);

/// Writes `<dir>/<topic>.csv` per channel with messages ('/' in topics becomes '_'): a log_time_s
/// column, then one column per JSON leaf (nested keys joined by '.', array items by [i], or by
/// the joint name where the message has a `name` array of the same length). Returns the files.
/// Throws naming the channel when a message is not JSON.
std::vector<std::filesystem::path> export_csv(const McapReader& reader,
                                              const std::filesystem::path& dir);

}  // namespace capstep::telemetry
