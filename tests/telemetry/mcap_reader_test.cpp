// The MCAP reader refuses what is broken and reads what is only cut short: a flipped byte inside
// a chunk fails that chunk's CRC, a flipped byte in the summary fails the summary CRC, a file
// without its end reads its complete chunks.
#include "tools/telemetry/mcap_reader.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "tools/telemetry/mcap_writer.hpp"

namespace {

namespace fs = std::filesystem;
using namespace capstep::telemetry;

std::string file_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void put(const fs::path& p, const std::string& bytes) {
  std::ofstream(p, std::ios::binary) << bytes;
}

/// An uncompressed file, so a byte of a message can be found and changed.
fs::path make_file() {
  // One file per test and process: ctest runs these tests in parallel.
  const fs::path p =
      fs::temp_directory_path() /
      ("capstep-mcap-reader-" +
       std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + "-" +
       std::to_string(::getpid()) + ".mcap");
  McapWriterOptions o;
  o.compress = false;
  o.chunk_size = 2048;
  McapWriter w(p, o);
  const auto c = w.add_channel(w.add_schema("t", "jsonschema", "{}"), "/t", "json");
  for (int i = 0; i < 500; ++i) w.write(c, static_cast<std::uint64_t>(i), "{\"value\":12345}");
  w.close();
  return p;
}

std::string error_of(const fs::path& p) {
  try {
    McapReader r(p);
    r.scan();
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(McapReader, AFlippedByteInAChunkFailsItsCrc) {
  const fs::path p = make_file();
  std::string b = file_text(p);
  const std::size_t at = b.find("12345", b.size() / 3);
  ASSERT_NE(at, std::string::npos);
  b[at] = '9';
  put(p, b);
  const std::string e = error_of(p);
  EXPECT_NE(e.find("fails its CRC"), std::string::npos) << e;
  EXPECT_NE(e.find("chunk"), std::string::npos) << e;
}

TEST(McapReader, AFlippedByteInTheSummaryFailsTheSummaryCrc) {
  const fs::path p = make_file();
  std::string b = file_text(p);
  const std::size_t at = b.rfind("/t");  // the channel's copy in the summary
  ASSERT_NE(at, std::string::npos);
  b[at + 1] = 'x';
  put(p, b);
  const std::string e = error_of(p);
  EXPECT_NE(e.find("summary fails its CRC"), std::string::npos) << e;
}

TEST(McapReader, ReadsTheCompleteChunksOfAFileCutShort) {
  const fs::path p = make_file();
  const std::string b = file_text(p);
  put(p, b.substr(0, b.size() / 2));
  const McapReader r(p);
  EXPECT_FALSE(r.complete());
  EXPECT_FALSE(r.statistics().has_value());
  const McapScan s = r.scan();
  EXPECT_GT(s.message_count, 50U);
  EXPECT_LT(s.message_count, 500U);
}

TEST(McapReader, RefusesAFileThatIsNotMcap) {
  const fs::path p = fs::temp_directory_path() / "capstep-not-mcap.mcap";
  put(p, "t_s,y_m\n0,0\n");
  const std::string e = error_of(p);
  EXPECT_NE(e.find("not an MCAP file"), std::string::npos) << e;
}

}  // namespace
