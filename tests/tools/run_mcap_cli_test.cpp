// `capstep run` writes run.mcap beside run_log.csv with the loop still allocation-free, and
// `capstep log` reads it back: the summary counts one /cycle message per logged record, the CSVs
// label joints by name, the plots come out as the run drew them. A folder that does not exist for
// the log is an error at start, not at the end.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "tests/tools/cli.hpp"

namespace {

namespace fs = std::filesystem;
using capstep::test::CliResult;
using capstep::test::fresh_path;
using capstep::test::read_text;
using capstep::test::run_capstep;
using nlohmann::json;

std::size_t lines(const fs::path& p) {
  std::istringstream in(read_text(p));
  std::size_t n = 0;
  for (std::string l; std::getline(in, l);) ++n;
  return n;
}

/// The two CSVs have the same header and rows, their numbers within `tolerance`; returns the rows.
std::size_t expect_same_numbers(const fs::path& a, const fs::path& b, double tolerance) {
  std::istringstream ia(read_text(a)), ib(read_text(b));
  std::string la, lb;
  if (!std::getline(ia, la) || !std::getline(ib, lb)) {
    ADD_FAILURE() << a << " or " << b << " is empty";
    return 0;
  }
  EXPECT_EQ(la, lb);
  std::size_t rows = 0;
  while (std::getline(ia, la)) {
    if (!std::getline(ib, lb)) {
      ADD_FAILURE() << b << " has fewer rows than " << a;
      return rows;
    }
    std::istringstream ca(la), cb(lb);
    for (std::string x, y; std::getline(ca, x, ',') && std::getline(cb, y, ',');)
      EXPECT_NEAR(std::stod(x), std::stod(y), tolerance) << a << " row " << rows;
    ++rows;
  }
  EXPECT_FALSE(std::getline(ib, lb)) << b << " has more rows than " << a;
  return rows;
}

TEST(RunMcap, TheLogToolsReadWhatTheRunWrote) {
  const fs::path out = fresh_path("capstep-run-mcap");
  const CliResult run = run_capstep("run --duration 3 --no-png --no-status --out " + out.string());
  ASSERT_EQ(run.status, 0) << run.output;
  const json summary = json::parse(read_text(out / "summary.json"));
  EXPECT_EQ(summary["loop_allocations_after_warmup"], 0) << "the MCAP writer reached the loop";
  EXPECT_EQ(summary["telemetry_samples_dropped"], 0);
  ASSERT_TRUE(fs::exists(out / "run.mcap"));
  EXPECT_EQ(summary["mcap_bytes"].get<std::uint64_t>(), fs::file_size(out / "run.mcap"));

  const CliResult s = run_capstep("log summary --json " + (out / "run.mcap").string());
  ASSERT_EQ(s.status, 0) << s.output;
  const json log = json::parse(s.output);
  EXPECT_TRUE(log["complete"].get<bool>());
  EXPECT_EQ(log["compression"], "zstd");
  EXPECT_EQ(log["message_count"], summary["mcap_messages"]);
  std::map<std::string, std::uint64_t> n;
  for (const json& c : log["channels"]) n[c["topic"]] = c["message_count"];
  EXPECT_EQ(n["/cycle"], summary["log_records"].get<std::uint64_t>());
  // 100 Hz of a 1 kHz loop: a tenth of the cycles, give or take the last sample.
  EXPECT_NEAR(static_cast<double>(n["/joint_states"]), static_cast<double>(n["/cycle"]) / 10, 2);
  EXPECT_EQ(n["/attitude"], n["/joint_states"]);
  EXPECT_GE(n["/servos"], n["/joint_states"] / 10);
  EXPECT_GE(n["/events"], 2U);  // walk_start ... run_end

  const fs::path csv = out / "csv";
  const CliResult c =
      run_capstep("log csv " + (out / "run.mcap").string() + " --out " + csv.string());
  ASSERT_EQ(c.status, 0) << c.output;
  const std::string joints = read_text(csv / "joint_states.csv");
  const std::string header = joints.substr(0, joints.find('\n'));
  EXPECT_NE(header.find(",position_rad."), std::string::npos) << header;
  EXPECT_EQ(header.find("position_rad[0]"), std::string::npos) << "joint names expected";
  EXPECT_EQ(lines(csv / "cycle.csv"), n["/cycle"] + 1);

  const fs::path plots = out / "replot";
  const CliResult p =
      run_capstep("log plot " + (out / "run.mcap").string() + " --no-png --out " + plots.string());
  ASSERT_EQ(p.status, 0) << p.output;
  // The log keeps positions to 10 um and velocities to 0.1 mm/s (docs/telemetry.md).
  EXPECT_GT(expect_same_numbers(plots / "com_lateral.csv", out / "com_lateral.csv", 5.1e-5), 200U);
  expect_same_numbers(plots / "events.csv", out / "events.csv", 1e-6);
  EXPECT_EQ(read_text(plots / "compute_histogram.csv"), read_text(out / "compute_histogram.csv"));
}

TEST(RunMcap, AMissingFolderForTheLogFailsAtStart) {
  const CliResult r = run_capstep(
      "run --duration 60 --no-png --no-status --mcap "
      "/nonexistent-capstep-dir/run.mcap --out " +
      fresh_path("capstep-run-mcap-bad").string());
  EXPECT_NE(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("the MCAP log /nonexistent-capstep-dir/run.mcap"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("does not exist"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("capstep run summary"), std::string::npos) << "it ran first";
}

}  // namespace
