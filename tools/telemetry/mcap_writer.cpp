#include "tools/telemetry/mcap_writer.hpp"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace capstep::telemetry {

namespace fs = std::filesystem;

McapWriter::McapWriter(const fs::path& path, McapWriterOptions options)
    : path_(path), options_(std::move(options)), zstd_(options_.zstd_level) {
  file_ = std::fopen(path.c_str(), "wb");
  if (file_ == nullptr) {
    const fs::path dir = path.has_parent_path() ? path.parent_path() : fs::path(".");
    std::error_code ec;
    const std::string why =
        fs::is_directory(dir, ec)
            ? std::string(std::strerror(errno)) + "; fix the folder's permissions"
            : "its folder " + dir.string() + " does not exist; create it";
    throw std::runtime_error("the MCAP log " + path.string() + ": cannot create it (" + why +
                             " or choose another path)");
  }
  chunk_.reserve(options_.chunk_size + (64U << 10));
  std::string head(kMcapMagic);
  ByteSink s(head);
  const std::size_t at = s.begin_record(McapOp::header);
  s.str(options_.profile);
  s.str(options_.library);
  s.end_record(at);
  emit(head);
}

McapWriter::~McapWriter() {
  try {
    close();
  } catch (...) {  // a destructor must not throw; close() explicitly to see the error
  }
}

void McapWriter::emit(std::string_view bytes) {
  if (std::fwrite(bytes.data(), 1, bytes.size(), file_) != bytes.size())
    throw std::runtime_error("the MCAP log " + path_.string() + ": write failed (" +
                             std::strerror(errno) + ")");
  data_crc_.update(bytes);
  offset_ += bytes.size();
}

std::uint16_t McapWriter::add_schema(std::string_view name, std::string_view encoding,
                                     std::string_view data) {
  const auto id = static_cast<std::uint16_t>(schemas_.size() + 1);
  std::string rec;
  ByteSink s(rec);
  const std::size_t at = s.begin_record(McapOp::schema);
  s.u16(id);
  s.str(name);
  s.str(encoding);
  s.str(data);  // u32 length-prefixed bytes
  s.end_record(at);
  chunk_ += rec;  // in the chunk before any channel that refers to it
  schemas_.push_back(std::move(rec));
  return id;
}

std::uint16_t McapWriter::add_channel(std::uint16_t schema_id, std::string_view topic,
                                      std::string_view message_encoding,
                                      const StringMap& metadata) {
  if (schema_id > schemas_.size())
    throw std::invalid_argument("McapWriter::add_channel: unknown schema id " +
                                std::to_string(schema_id));
  const auto id = static_cast<std::uint16_t>(channels_.size() + 1);
  ChannelState c;
  ByteSink s(c.record);
  const std::size_t at = s.begin_record(McapOp::channel);
  s.u16(id);
  s.u16(schema_id);
  s.str(topic);
  s.str(message_encoding);
  s.string_map(metadata);
  s.end_record(at);
  chunk_ += c.record;
  channels_.push_back(std::move(c));
  return id;
}

void McapWriter::add_metadata(std::string_view name, const StringMap& values) {
  std::string rec;
  ByteSink s(rec);
  const std::size_t at = s.begin_record(McapOp::metadata);
  s.str(name);
  s.string_map(values);
  s.end_record(at);
  const std::uint64_t offset = offset_;
  emit(rec);  // outside chunks, as the spec wants
  std::string idx;
  ByteSink x(idx);
  const std::size_t xat = x.begin_record(McapOp::metadata_index);
  x.u64(offset);
  x.u64(rec.size());
  x.str(name);
  x.end_record(xat);
  metadata_index_.push_back(std::move(idx));
}

std::uint64_t McapWriter::message_count(std::uint16_t channel_id) const noexcept {
  if (channel_id == 0 || channel_id > channels_.size()) return 0;
  return channels_[channel_id - 1U].count;
}

void McapWriter::write(std::uint16_t channel_id, std::uint64_t log_time_ns, std::string_view data) {
  if (file_ == nullptr) throw std::logic_error("McapWriter::write after close()");
  if (channel_id == 0 || channel_id > channels_.size())
    throw std::invalid_argument("McapWriter::write: unknown channel id " +
                                std::to_string(channel_id));
  ChannelState& c = channels_[channel_id - 1U];
  c.index.push_back(log_time_ns);
  c.index.push_back(chunk_.size());
  ByteSink s(chunk_);
  s.u8(static_cast<std::uint8_t>(McapOp::message));
  s.u64(2 + 4 + 8 + 8 + data.size());
  s.u16(channel_id);
  s.u32(static_cast<std::uint32_t>(c.count));
  s.u64(log_time_ns);
  s.u64(log_time_ns);
  s.bytes(data);
  ++c.count;
  if (!chunk_has_messages_) {
    chunk_start_ns_ = chunk_end_ns_ = log_time_ns;
    chunk_has_messages_ = true;
  }
  chunk_start_ns_ = std::min(chunk_start_ns_, log_time_ns);
  chunk_end_ns_ = std::max(chunk_end_ns_, log_time_ns);
  if (message_count_ == 0) start_ns_ = end_ns_ = log_time_ns;
  start_ns_ = std::min(start_ns_, log_time_ns);
  end_ns_ = std::max(end_ns_, log_time_ns);
  ++message_count_;
  if (chunk_.size() >= options_.chunk_size) flush_chunk();
}

void McapWriter::flush_chunk() {
  if (chunk_.empty()) return;
  const std::string compression = options_.compress ? "zstd" : "";
  const std::string_view records = options_.compress ? zstd_.compress(chunk_) : chunk_;
  ChunkIndexEntry e{};
  e.start_ns = chunk_has_messages_ ? chunk_start_ns_ : 0;
  e.end_ns = chunk_has_messages_ ? chunk_end_ns_ : 0;
  e.offset = offset_;
  e.compressed = records.size();
  e.uncompressed = chunk_.size();
  scratch_.clear();
  ByteSink s(scratch_);
  s.u8(static_cast<std::uint8_t>(McapOp::chunk));
  s.u64(8 + 8 + 8 + 4 + 4 + compression.size() + 8 + records.size());
  s.u64(e.start_ns);
  s.u64(e.end_ns);
  s.u64(chunk_.size());
  s.u32(crc32(chunk_));
  s.str(compression);
  s.u64(records.size());
  emit(scratch_);
  emit(records);
  e.length = offset_ - e.offset;
  // One message index per channel with messages in this chunk, in channel order.
  const std::uint64_t index_start = offset_;
  for (std::size_t i = 0; i < channels_.size(); ++i) {
    ChannelState& c = channels_[i];
    if (c.index.empty()) continue;
    const auto id = static_cast<std::uint16_t>(i + 1);
    e.index_offsets.emplace_back(id, offset_);
    scratch_.clear();
    ByteSink m(scratch_);
    const std::size_t at = m.begin_record(McapOp::message_index);
    m.u16(id);
    m.u32(static_cast<std::uint32_t>(c.index.size() * 8));
    for (std::uint64_t v : c.index) m.u64(v);
    m.end_record(at);
    emit(scratch_);
    c.index.clear();
  }
  e.index_length = offset_ - index_start;
  chunks_.push_back(std::move(e));
  chunk_.clear();
  chunk_has_messages_ = false;
  std::fflush(file_);  // a cut-short run keeps every finished chunk
}

std::string McapWriter::summary(std::uint64_t summary_start, std::string& offsets) const {
  std::string out;
  ByteSink s(out);
  ByteSink o(offsets);
  auto group = [&](McapOp op, std::size_t from) {
    if (out.size() == from) return;
    const std::size_t at = o.begin_record(McapOp::summary_offset);
    o.u8(static_cast<std::uint8_t>(op));
    o.u64(summary_start + from);
    o.u64(out.size() - from);
    o.end_record(at);
  };
  std::size_t from = out.size();
  for (const std::string& r : schemas_) out += r;
  group(McapOp::schema, from);
  from = out.size();
  for (const ChannelState& c : channels_) out += c.record;
  group(McapOp::channel, from);

  from = out.size();
  std::size_t at = s.begin_record(McapOp::statistics);
  s.u64(message_count_);
  s.u16(static_cast<std::uint16_t>(schemas_.size()));
  s.u32(static_cast<std::uint32_t>(channels_.size()));
  s.u32(0);  // attachments
  s.u32(static_cast<std::uint32_t>(metadata_index_.size()));
  s.u32(static_cast<std::uint32_t>(chunks_.size()));
  s.u64(message_count_ > 0 ? start_ns_ : 0);
  s.u64(message_count_ > 0 ? end_ns_ : 0);
  s.u32(static_cast<std::uint32_t>(channels_.size() * 10));
  for (std::size_t i = 0; i < channels_.size(); ++i) {
    s.u16(static_cast<std::uint16_t>(i + 1));
    s.u64(channels_[i].count);
  }
  s.end_record(at);
  group(McapOp::statistics, from);

  from = out.size();
  for (const ChunkIndexEntry& e : chunks_) {
    at = s.begin_record(McapOp::chunk_index);
    s.u64(e.start_ns);
    s.u64(e.end_ns);
    s.u64(e.offset);
    s.u64(e.length);
    s.u32(static_cast<std::uint32_t>(e.index_offsets.size() * 10));
    for (const auto& [id, off] : e.index_offsets) {
      s.u16(id);
      s.u64(off);
    }
    s.u64(e.index_length);
    s.str(options_.compress ? "zstd" : "");
    s.u64(e.compressed);
    s.u64(e.uncompressed);
    s.end_record(at);
  }
  group(McapOp::chunk_index, from);
  from = out.size();
  for (const std::string& r : metadata_index_) out += r;
  group(McapOp::metadata_index, from);
  return out;
}

void McapWriter::close() {
  if (file_ == nullptr) return;
  flush_chunk();
  std::string end;
  ByteSink d(end);
  const std::size_t at = d.begin_record(McapOp::data_end);
  d.u32(data_crc_.value());  // every byte from the file's start up to this record
  d.end_record(at);
  emit(end);
  const std::uint64_t summary_start = offset_;
  std::string offsets;
  const std::string sum = summary(summary_start, offsets);
  const std::uint64_t offsets_start = summary_start + sum.size();
  std::string footer;
  ByteSink f(footer);
  f.u8(static_cast<std::uint8_t>(McapOp::footer));
  f.u64(kFooterContent);
  f.u64(summary_start);
  f.u64(offsets.empty() ? 0 : offsets_start);
  Crc32 crc;  // the summary, its offsets and the footer up to this field
  crc.update(sum);
  crc.update(offsets);
  crc.update(footer);
  f.u32(crc.value());
  footer += kMcapMagic;
  emit(sum);
  emit(offsets);
  emit(footer);
  std::FILE* f_ = file_;
  file_ = nullptr;
  if (std::fclose(f_) != 0)
    throw std::runtime_error("the MCAP log " + path_.string() + ": closing failed (" +
                             std::strerror(errno) + ")");
}

}  // namespace capstep::telemetry
