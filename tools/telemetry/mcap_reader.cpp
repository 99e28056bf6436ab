#include "tools/telemetry/mcap_reader.hpp"

#include <algorithm>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "tools/telemetry/crc32.hpp"
#include "tools/telemetry/zstd_codec.hpp"

namespace capstep::telemetry {
namespace {

namespace fs = std::filesystem;

McapSchema parse_schema(ByteSource& s) {
  McapSchema out;
  out.id = s.u16();
  out.name = s.str();
  out.encoding = s.str();
  out.data = s.str();
  return out;
}

McapChannel parse_channel(ByteSource& s) {
  McapChannel out;
  out.id = s.u16();
  out.schema_id = s.u16();
  out.topic = s.str();
  out.message_encoding = s.str();
  out.metadata = s.string_map();
  return out;
}

/// One record at the source's position: its opcode and content; nullopt when fewer bytes remain
/// than the record needs (the end of a file cut short).
struct Record {
  McapOp op;
  std::string_view content;
  std::uint64_t offset;  // of the opcode, in the enclosing buffer's numbering
};

std::optional<Record> next_record(ByteSource& s) {
  if (s.rest().size() < kRecordPrefix) return std::nullopt;
  const std::uint64_t offset = s.offset();
  const std::string_view rest = s.rest();
  std::uint64_t len = 0;
  for (int i = 8; i >= 1; --i) len = (len << 8) | static_cast<unsigned char>(rest[i]);
  if (len > rest.size() - kRecordPrefix) return std::nullopt;
  const auto op = static_cast<McapOp>(s.u8());
  s.u64();
  return Record{op, s.take(len), offset};
}

}  // namespace

std::string McapReader::what(std::uint64_t offset) const {
  return path_.string() + " (byte " + std::to_string(offset) + ")";
}

McapReader::McapReader(const fs::path& path) : path_(path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path.string() + ": cannot open the MCAP file");
  std::ostringstream ss;
  ss << in.rdbuf();
  bytes_ = std::move(ss).str();
  const std::string_view b(bytes_);
  if (b.size() < kMcapMagic.size() || b.substr(0, kMcapMagic.size()) != kMcapMagic)
    throw std::runtime_error(path.string() + ": not an MCAP file (no leading magic)");
  ByteSource s(b.substr(kMcapMagic.size()), path.string(), kMcapMagic.size());
  const auto header = next_record(s);
  if (!header || header->op != McapOp::header)
    throw std::runtime_error(what(kMcapMagic.size()) + ": the header record is missing");
  ByteSource h(header->content, path.string(), header->offset + kRecordPrefix);
  profile_ = h.str();
  library_ = h.str();
  data_start_ = s.offset();

  const std::size_t tail = kRecordPrefix + kFooterContent + kMcapMagic.size();
  if (b.size() < data_start_ + tail || b.substr(b.size() - kMcapMagic.size()) != kMcapMagic)
    return;  // cut short: no footer, no summary
  const std::uint64_t footer_at = b.size() - tail;
  ByteSource f(b.substr(footer_at, kRecordPrefix + kFooterContent), path.string(), footer_at);
  if (f.u8() != static_cast<std::uint8_t>(McapOp::footer) || f.u64() != kFooterContent)
    throw std::runtime_error(what(footer_at) + ": the footer record is malformed");
  const std::uint64_t summary_start = f.u64();
  const std::uint64_t offsets_start = f.u64();
  const std::uint32_t summary_crc = f.u32();
  complete_ = true;
  if (summary_start == 0) return;
  if (summary_start < data_start_ || summary_start > footer_at ||
      (offsets_start != 0 && (offsets_start < summary_start || offsets_start > footer_at)))
    throw std::runtime_error(what(footer_at) + ": the footer points outside the file");
  if (summary_crc != 0) {
    const std::uint32_t crc =
        crc32(b.substr(summary_start, footer_at + kRecordPrefix + 16 - summary_start));
    if (crc != summary_crc)
      throw std::runtime_error(what(summary_start) + ": the summary fails its CRC");
  }
  read_summary(summary_start, offsets_start != 0 ? offsets_start : footer_at);
}

void McapReader::read_summary(std::uint64_t start, std::uint64_t end) {
  ByteSource s(std::string_view(bytes_).substr(start, end - start), path_.string(), start);
  while (!s.done()) {
    const auto r = next_record(s);
    if (!r) throw std::runtime_error(what(s.offset()) + ": a summary record is truncated");
    ByteSource c(r->content, path_.string(), r->offset + kRecordPrefix);
    if (r->op == McapOp::schema) {
      McapSchema x = parse_schema(c);
      schemas_[x.id] = std::move(x);
    } else if (r->op == McapOp::channel) {
      McapChannel x = parse_channel(c);
      channels_[x.id] = std::move(x);
    } else if (r->op == McapOp::chunk_index) {
      ++chunk_indexes_;
    } else if (r->op == McapOp::statistics) {
      McapStatistics st;
      st.message_count = c.u64();
      st.schema_count = c.u16();
      st.channel_count = c.u32();
      st.attachment_count = c.u32();
      st.metadata_count = c.u32();
      st.chunk_count = c.u32();
      st.start_ns = c.u64();
      st.end_ns = c.u64();
      ByteSource m(c.take(c.u32()), path_.string(), c.offset());
      while (!m.done()) {
        const std::uint16_t id = m.u16();
        st.channel_message_counts[id] = m.u64();
      }
      statistics_ = std::move(st);
    }
  }
}

bool McapReader::read_records(std::string_view records, std::uint64_t base, bool in_chunk,
                              McapScan& out, const MessageCallback& on_message) const {
  ByteSource s(records, path_.string(), base);
  while (!s.done()) {
    const auto r = next_record(s);
    if (!r) {
      if (in_chunk)
        throw std::runtime_error(what(s.offset()) + ": a record in a chunk is truncated");
      return false;  // the end of a file cut short
    }
    ByteSource c(r->content, path_.string(), r->offset + kRecordPrefix);
    switch (r->op) {
      case McapOp::schema: {
        McapSchema x = parse_schema(c);
        out.schemas[x.id] = std::move(x);
        break;
      }
      case McapOp::channel: {
        McapChannel x = parse_channel(c);
        if (x.schema_id != 0 && out.schemas.count(x.schema_id) == 0)
          throw std::runtime_error(what(r->offset) + ": channel " + x.topic + " refers to schema " +
                                   std::to_string(x.schema_id) + " before its schema record");
        out.channels[x.id] = std::move(x);
        break;
      }
      case McapOp::message: {
        McapMessage m;
        m.channel_id = c.u16();
        m.sequence = c.u32();
        m.log_time_ns = c.u64();
        m.publish_time_ns = c.u64();
        m.data = c.rest();
        const auto ch = out.channels.find(m.channel_id);
        if (ch == out.channels.end())
          throw std::runtime_error(what(r->offset) + ": a message on channel " +
                                   std::to_string(m.channel_id) + " before its channel record");
        if (out.message_count == 0) out.start_ns = out.end_ns = m.log_time_ns;
        out.start_ns = std::min(out.start_ns, m.log_time_ns);
        out.end_ns = std::max(out.end_ns, m.log_time_ns);
        ++out.message_count;
        ++out.message_counts[m.channel_id];
        if (on_message) on_message(ch->second, m);
        break;
      }
      case McapOp::chunk: {
        const std::string where = what(r->offset) + ": chunk";
        if (in_chunk) throw std::runtime_error(where + " inside a chunk");
        c.u64();  // message start and end times: the messages tell
        c.u64();
        const std::uint64_t size = c.u64();
        const std::uint32_t crc = c.u32();
        const std::string compression(c.str());
        const std::string_view data = c.take(c.u64());
        std::string inflated;
        std::string_view plain = data;
        if (compression == "zstd") {
          inflated = zstd_decompress(data, size, where);
          plain = inflated;
        } else if (!compression.empty()) {
          throw std::runtime_error(where + " is compressed with '" + compression +
                                   "', which this reader does not read (zstd or none)");
        } else if (data.size() != size) {
          throw std::runtime_error(where + ": its uncompressed size does not match its records");
        }
        if (crc != 0 && crc32(plain) != crc) throw std::runtime_error(where + " fails its CRC");
        ++out.chunk_count;
        ++out.compression[compression];
        // Offsets inside a chunk count from the start of its uncompressed records.
        read_records(plain, 0, true, out, on_message);
        break;
      }
      case McapOp::metadata: {
        std::string name(c.str());
        out.metadata[name] = c.string_map();
        break;
      }
      case McapOp::data_end: {
        if (in_chunk) throw std::runtime_error(what(r->offset) + ": a data-end record in a chunk");
        const std::uint32_t crc = c.u32();
        if (crc != 0) {
          if (crc32(std::string_view(bytes_).substr(0, r->offset)) != crc)
            throw std::runtime_error(what(r->offset) + ": the data section fails its CRC");
          out.data_crc_checked = true;
        }
        return true;
      }
      default:  // indexes, attachments: not needed for a linear read
        break;
    }
  }
  return false;
}

McapScan McapReader::scan(const MessageCallback& on_message) const {
  McapScan out;
  const std::string_view b(bytes_);
  read_records(b.substr(data_start_), data_start_, false, out, on_message);
  return out;
}

}  // namespace capstep::telemetry
