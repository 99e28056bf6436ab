// The MCAP writer read back by capstep's reader: schemas, channels, messages across several
// chunks (zstd and uncompressed), the statistics and metadata of the summary, the CRCs.
#include "tools/telemetry/mcap_writer.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "tools/telemetry/mcap_reader.hpp"

namespace {

namespace fs = std::filesystem;
using namespace capstep::telemetry;

fs::path temp(const std::string& name) { return fs::temp_directory_path() / name; }

/// 2 channels, 3000 messages with a small chunk size: many chunks.
void write_sample_file(const fs::path& p, bool compress) {
  McapWriterOptions o;
  o.compress = compress;
  o.chunk_size = 4096;
  McapWriter w(p, o);
  const auto s = w.add_schema("test.Value", "jsonschema", R"({"type":"object"})");
  const auto a = w.add_channel(s, "/a", "json", {{"k", "v"}});
  const auto b = w.add_channel(s, "/b", "json");
  w.add_metadata("run", {{"controller", "timing"}});
  for (int i = 0; i < 3000; ++i) {
    const std::string msg = "{\"i\":" + std::to_string(i) + "}";
    w.write(i % 3 == 0 ? b : a, 1000 + static_cast<std::uint64_t>(i), msg);
  }
  EXPECT_EQ(w.message_count(a), 2000U);
  EXPECT_EQ(w.message_count(b), 1000U);
  w.close();
}

TEST(McapWriter, WritesChunksAndASummaryTheReaderAgreesWith) {
  for (const bool compress : {true, false}) {
    const fs::path p = temp(compress ? "capstep-mcap-zstd.mcap" : "capstep-mcap-none.mcap");
    write_sample_file(p, compress);
    const McapReader r(p);
    EXPECT_TRUE(r.complete());
    EXPECT_EQ(r.library(), "capstep");
    ASSERT_TRUE(r.statistics().has_value());
    const McapStatistics& st = *r.statistics();
    EXPECT_EQ(st.message_count, 3000U);
    EXPECT_EQ(st.channel_count, 2U);
    EXPECT_EQ(st.schema_count, 1U);
    EXPECT_EQ(st.metadata_count, 1U);
    EXPECT_GT(st.chunk_count, 5U);
    EXPECT_EQ(r.summary_chunk_indexes(), st.chunk_count);
    EXPECT_EQ(st.start_ns, 1000U);
    EXPECT_EQ(st.end_ns, 3999U);
    EXPECT_EQ(st.channel_message_counts.at(1), 2000U);
    EXPECT_EQ(r.summary_channels().at(1).metadata.at(0).second, "v");
    EXPECT_EQ(r.summary_schemas().at(1).name, "test.Value");

    std::vector<std::uint64_t> times;
    std::uint32_t last_seq_b = 0;
    const McapScan scan = r.scan([&](const McapChannel& c, const McapMessage& m) {
      times.push_back(m.log_time_ns);
      EXPECT_EQ(std::string(m.data), "{\"i\":" + std::to_string(m.log_time_ns - 1000) + "}");
      if (c.topic == "/b") last_seq_b = m.sequence;
    });
    EXPECT_EQ(times.size(), 3000U);
    EXPECT_EQ(times.back(), 3999U);
    EXPECT_EQ(last_seq_b, 999U);  // per-channel sequence from 0
    EXPECT_TRUE(scan.data_crc_checked);
    EXPECT_EQ(scan.chunk_count, st.chunk_count);
    EXPECT_EQ(scan.metadata.at("run").at(0).second, "timing");
    EXPECT_EQ(scan.compression.begin()->first, compress ? "zstd" : "");
  }
}

TEST(McapWriter, NamesTheMissingFolderWhenTheFileCannotBeCreated) {
  try {
    McapWriter w("/nonexistent-capstep-folder/run.mcap");
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("/nonexistent-capstep-folder/run.mcap"), std::string::npos) << m;
    EXPECT_NE(m.find("does not exist"), std::string::npos) << m;
  }
}

}  // namespace
