#include "tools/telemetry/log_export.hpp"

#include <cstdio>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <stdexcept>

namespace capstep::telemetry {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;

std::string ns_text(std::uint64_t ns) { return std::to_string(ns); }

std::string seconds_text(std::uint64_t ns) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%llu.%09llu", static_cast<unsigned long long>(ns / 1000000000U),
                static_cast<unsigned long long>(ns % 1000000000U));
  return buf;
}

/// One flattened message: (column, value text) in the message's order.
using Row = std::vector<std::pair<std::string, std::string>>;

std::string scalar_text(const json& v) {
  if (v.is_null()) return "";
  if (v.is_boolean()) return v.get<bool>() ? "1" : "0";
  if (v.is_string()) {
    const std::string s = v.get<std::string>();
    if (s.find_first_of(",\"\n") == std::string::npos) return s;
    std::string q = "\"";
    for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
    return q + "\"";
  }
  return v.dump();
}

/// `prefix` joined with `part` by `sep` (appends in place: gcc 12 warns wrongly of an overlap in
/// chained operator+ on strings).
std::string join(const std::string& prefix, char sep, const std::string& part) {
  std::string k;
  k.reserve(prefix.size() + 2 + part.size());
  k.append(prefix);
  if (!prefix.empty()) k.push_back(sep);
  k.append(part);
  return k;
}

void flatten(const json& v, const std::string& prefix, const std::vector<std::string>* names,
             Row& out) {
  if (v.is_object()) {
    for (auto it = v.begin(); it != v.end(); ++it)
      flatten(it.value(), join(prefix, '.', it.key()), nullptr, out);
  } else if (v.is_array()) {
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (names != nullptr && names->size() == v.size()) {
        flatten(v[i], join(prefix, '.', (*names)[i]), nullptr, out);
      } else {
        std::string k = prefix;
        k.push_back('[');
        k.append(std::to_string(i));
        k.push_back(']');
        flatten(v[i], k, nullptr, out);
      }
    }
  } else {
    out.emplace_back(prefix, scalar_text(v));
  }
}

/// Flattens a message; arrays at the top level take their labels from a `name` array.
Row flatten_message(const json& msg) {
  Row out;
  std::vector<std::string> names;
  const bool named = msg.is_object() && msg.contains("name") && msg["name"].is_array();
  if (named)
    for (const auto& n : msg["name"]) names.push_back(n.is_string() ? n.get<std::string>() : "");
  if (!msg.is_object()) {
    flatten(msg, "value", nullptr, out);
    return out;
  }
  for (auto it = msg.begin(); it != msg.end(); ++it) {
    if (named && it.key() == "name") continue;
    if (named && it.value().is_array() && it.value().size() == names.size()) {
      flatten(it.value(), it.key(), &names, out);
    } else {
      flatten(it.value(), it.key(), nullptr, out);
    }
  }
  return out;
}

json parse_message(const McapChannel& c, const McapMessage& m) {
  try {
    return json::parse(m.data);
  } catch (const json::exception& e) {
    throw std::runtime_error("channel " + c.topic + ": message " + std::to_string(m.sequence) +
                             " is not JSON (" + e.what() + ")");
  }
}

std::string csv_name(const std::string& topic) {
  std::string n = topic;
  while (!n.empty() && n.front() == '/') n.erase(n.begin());
  for (char& ch : n)
    if (ch == '/') ch = '_';
  return (n.empty() ? std::string("channel") : n) + ".csv";
}

}  // namespace

LogSummary summarize_log(const McapReader& reader) {
  const McapScan scan = reader.scan();
  LogSummary s;
  s.profile = reader.profile();
  s.library = reader.library();
  s.complete = reader.complete() && reader.statistics().has_value();
  s.size_bytes = reader.size_bytes();
  s.chunks = scan.chunk_count;
  s.compression = scan.compression.size() == 1 ? scan.compression.begin()->first
                  : scan.compression.empty()   ? ""
                                               : "mixed";
  s.data_crc_checked = scan.data_crc_checked;
  s.metadata = scan.metadata;
  for (const auto& [id, schema] : scan.schemas) s.schemas.push_back(schema);
  s.messages = scan.message_count;
  s.start_ns = scan.start_ns;
  s.end_ns = scan.end_ns;
  const auto& stats = reader.statistics();
  if (stats) {
    if (stats->message_count != scan.message_count)
      throw std::runtime_error(
          "the statistics record says " + std::to_string(stats->message_count) +
          " messages were written; the data section holds " + std::to_string(scan.message_count));
  }
  for (const auto& [id, c] : scan.channels) {
    LogChannelSummary cs;
    cs.id = id;
    cs.topic = c.topic;
    cs.message_encoding = c.message_encoding;
    const auto sc = scan.schemas.find(c.schema_id);
    if (sc != scan.schemas.end()) {
      cs.schema_name = sc->second.name;
      cs.schema_encoding = sc->second.encoding;
    }
    const auto n = scan.message_counts.find(id);
    cs.messages = n == scan.message_counts.end() ? 0 : n->second;
    if (stats) {
      const auto w = stats->channel_message_counts.find(id);
      const std::uint64_t written = w == stats->channel_message_counts.end() ? 0 : w->second;
      if (written != cs.messages)
        throw std::runtime_error("channel " + c.topic + ": the statistics record says " +
                                 std::to_string(written) +
                                 " messages were written; the data "
                                 "section holds " +
                                 std::to_string(cs.messages));
    }
    s.channels.push_back(std::move(cs));
  }
  return s;
}

std::string summary_text(const LogSummary& s) {
  std::ostringstream o;
  char buf[256];
  std::snprintf(buf, sizeof buf, "%s: %.1f MB, %s, %u chunk(s) (%s), %llu messages over %.3f s\n",
                s.file.c_str(), static_cast<double>(s.size_bytes) * 1e-6,
                s.complete ? "complete" : "cut short (no summary: read up to its last record)",
                s.chunks, s.compression.empty() ? "uncompressed" : s.compression.c_str(),
                static_cast<unsigned long long>(s.messages), s.duration_s());
  o << buf;
  o << "  time span   " << seconds_text(s.start_ns) << " .. " << seconds_text(s.end_ns)
    << " s since the epoch\n";
  o << "  writer      " << s.library << (s.profile.empty() ? "" : ", profile " + s.profile)
    << "\n  CRCs        every chunk" << (s.data_crc_checked ? " and the data section" : "")
    << (s.complete ? " and the summary" : "") << " checked\n";
  for (const auto& [name, values] : s.metadata) {
    o << "  " << name << ":";
    for (const auto& [k, v] : values) o << " " << k << "=" << v;
    o << "\n";
  }
  std::snprintf(buf, sizeof buf, "  %-16s %-22s %-10s %10s %10s\n", "topic", "schema", "encoding",
                "messages", "rate Hz");
  o << buf;
  const double span = s.duration_s();
  for (const LogChannelSummary& c : s.channels) {
    std::snprintf(buf, sizeof buf, "  %-16s %-22s %-10s %10llu %10.1f\n", c.topic.c_str(),
                  c.schema_name.c_str(), c.message_encoding.c_str(),
                  static_cast<unsigned long long>(c.messages),
                  span > 0.0 ? static_cast<double>(c.messages) / span : 0.0);
    o << buf;
  }
  return o.str();
}

std::string summary_json(const LogSummary& s) {
  json j;
  j["file"] = s.file;
  j["profile"] = s.profile;
  j["library"] = s.library;
  j["complete"] = s.complete;
  j["size_bytes"] = s.size_bytes;
  j["message_count"] = s.messages;
  j["chunk_count"] = s.chunks;
  j["compression"] = s.compression;
  j["start_ns"] = ns_text(s.start_ns);
  j["end_ns"] = ns_text(s.end_ns);
  j["duration_s"] = s.duration_s();
  j["schemas"] = json::array();
  for (const McapSchema& sc : s.schemas)
    j["schemas"].push_back({{"id", sc.id}, {"name", sc.name}, {"encoding", sc.encoding}});
  j["channels"] = json::array();
  for (const LogChannelSummary& c : s.channels)
    j["channels"].push_back({{"id", c.id},
                             {"topic", c.topic},
                             {"schema", c.schema_name},
                             {"schema_encoding", c.schema_encoding},
                             {"message_encoding", c.message_encoding},
                             {"message_count", c.messages}});
  j["metadata"] = json::object();
  for (const auto& [name, values] : s.metadata) {
    json m = json::object();
    for (const auto& [k, v] : values) m[k] = v;
    j["metadata"][name] = m;
  }
  return j.dump(2) + "\n";
}

std::vector<fs::path> export_csv(const McapReader& reader, const fs::path& dir) {
  // Pass 1: every channel's columns in the order they first appear (a later message may add a
  // leaf, e.g. a value that was null at first).
  std::map<std::uint16_t, std::vector<std::string>> columns;
  std::map<std::uint16_t, std::set<std::string>> seen;
  std::map<std::uint16_t, std::string> topics;
  reader.scan([&](const McapChannel& c, const McapMessage& m) {
    topics[c.id] = c.topic;
    for (auto& [col, value] : flatten_message(parse_message(c, m))) {
      (void)value;
      if (seen[c.id].insert(col).second) columns[c.id].push_back(col);
    }
  });
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (!fs::is_directory(dir))
    throw std::runtime_error(dir.string() + ": cannot create the output folder (" + ec.message() +
                             ")");
  std::map<std::uint16_t, std::ofstream> files;
  std::map<std::uint16_t, std::map<std::string, std::size_t>> slot;
  std::vector<fs::path> written;
  for (const auto& [id, cols] : columns) {
    const fs::path p = dir / csv_name(topics[id]);
    std::ofstream& f = files[id];
    f.open(p);
    if (!f) throw std::runtime_error(p.string() + ": cannot create the CSV file");
    f << "log_time_s";
    for (std::size_t i = 0; i < cols.size(); ++i) {
      f << ',' << cols[i];
      slot[id][cols[i]] = i;
    }
    f << '\n';
    written.push_back(p);
  }
  // Pass 2: the rows.
  std::vector<std::string> cells;
  reader.scan([&](const McapChannel& c, const McapMessage& m) {
    cells.assign(columns[c.id].size(), std::string());
    for (auto& [col, value] : flatten_message(parse_message(c, m))) cells[slot[c.id][col]] = value;
    std::ofstream& f = files[c.id];
    f << seconds_text(m.log_time_ns);
    for (const std::string& v : cells) f << ',' << v;
    f << '\n';
  });
  for (auto& [id, f] : files) {
    f.close();
    if (!f) throw std::runtime_error(topics[id] + ": writing its CSV failed");
  }
  return written;
}

}  // namespace capstep::telemetry
