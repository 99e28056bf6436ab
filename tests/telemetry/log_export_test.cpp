// `capstep log`'s conversions on a small run log written by RunMcap: the summary's counts and
// time span, its JSON form, and the CSVs with joint names as column labels.
#include "tools/telemetry/log_export.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "tools/telemetry/run_mcap.hpp"

namespace {

namespace fs = std::filesystem;
using namespace capstep;
using namespace capstep::telemetry;

std::string first_line(const fs::path& p) {
  std::ifstream in(p);
  std::string l;
  std::getline(in, l);
  return l;
}

fs::path write_run_log() {
  // One file per test and process: ctest runs these tests in parallel.
  const fs::path p =
      fs::temp_directory_path() /
      ("capstep-log-export-" +
       std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + "-" +
       std::to_string(::getpid()) + ".mcap");
  RunMcap log(p, {"left_knee", "right_knee"}, {{"controller", "timing"}});
  control::CycleRecord r;
  TelemetrySample s;
  s.joint_count = 2;
  for (int i = 0; i < 200; ++i) {
    r.cycle = static_cast<std::uint64_t>(i);
    r.t_s = 0.001 * i;
    r.flags = i >= 50 ? control::kCycleWalking : 0;
    if (i == 120) r.flags |= control::kCyclePushed;
    log.write_cycle(r, 0.0, 0.0);
    if (i % 10 == 0) {
      s.stamp_ns = static_cast<std::int64_t>(i) * 1'000'000;
      s.cycle = r.cycle;
      log.write_sample(s);
    }
  }
  log.write_event("parameter", "gait.step_height_m = 0.05");
  EXPECT_EQ(log.count(RunChannel::cycle), 200U);
  EXPECT_EQ(log.count(RunChannel::pushes), 1U);
  EXPECT_EQ(log.count(RunChannel::events), 2U);  // walk_start, parameter
  EXPECT_EQ(log.count(RunChannel::servos), 2U);  // every tenth sample of 20
  log.close();
  return p;
}

TEST(LogExport, SummaryCountsWhatWasWritten) {
  const McapReader r(write_run_log());
  const LogSummary s = summarize_log(r);
  EXPECT_TRUE(s.complete);
  EXPECT_NEAR(s.duration_s(), 0.199, 1e-6);
  std::map<std::string, std::uint64_t> n;
  for (const auto& c : s.channels) n[c.topic] = c.messages;
  EXPECT_EQ(n["/cycle"], 200U);
  EXPECT_EQ(n["/joint_states"], 20U);
  EXPECT_EQ(n["/falls"], 0U);
  const auto j = nlohmann::json::parse(summary_json(s));
  EXPECT_EQ(j["channels"].size(), run_channels().size());
  EXPECT_EQ(j["metadata"]["capstep_run"]["controller"], "timing");
  EXPECT_NE(summary_text(s).find("/joint_states"), std::string::npos);
}

TEST(LogExport, CsvPerChannelWithJointNamesAsLabels) {
  const McapReader r(write_run_log());
  const fs::path dir = fs::temp_directory_path() / "capstep-log-export-csv";
  fs::remove_all(dir);
  const auto files = export_csv(r, dir);
  EXPECT_EQ(files.size(), run_channels().size() - 1);  // no fall: no /falls file
  const std::string joints = first_line(dir / "joint_states.csv");
  EXPECT_EQ(joints.rfind("log_time_s,timestamp.sec,timestamp.nsec,position_rad.left_knee,", 0), 0U)
      << joints;
  EXPECT_NE(first_line(dir / "cycle.csv").find("com_y_in_support_m"), std::string::npos);
  EXPECT_NE(first_line(dir / "attitude.csv").find("pose.orientation.w"), std::string::npos);
}

}  // namespace
