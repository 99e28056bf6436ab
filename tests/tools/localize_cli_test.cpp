// End to end: `capstep localize` with a few short trials: Figure 2's two PNGs and CSVs, the
// error-over-time CSV and PNGs, summary.json with both compass sections, the table.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "tests/tools/cli.hpp"

namespace {

namespace fs = std::filesystem;
using capstep::test::fresh_path;
using capstep::test::read_text;
using capstep::test::run_capstep;

TEST(LocalizeCli, FewShortTrialsWriteTheFiguresTheTableAndTheSummary) {
  const fs::path out = fresh_path("capstep_localize");
  const auto r = run_capstep(
      "localize --trials 2 --kidnapped 1 --duration 6 --kidnap-at 3 "
      "--scene-runs 4 --jobs 2 --out " +
      out.string());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("figure 2, without compass:"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("sampled_with_compass"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("max_likelihood_without_compass"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("12/12 trials"), std::string::npos) << r.output;
  for (const char* f :
       {"figure2_without_compass.csv", "figure2_with_compass.csv", "figure2_without_compass.png",
        "figure2_with_compass.png", "field.csv", "error_over_time.csv",
        "error_over_time_fraction.png", "kidnapped_over_time.csv", "summary.json"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  const std::string json = read_text(out / "summary.json");
  EXPECT_NE(json.find("\"with_compass\": {"), std::string::npos) << json;
  EXPECT_NE(json.find("\"without_compass\": {"), std::string::npos) << json;
  EXPECT_NE(json.find("\"max_likelihood\": {"), std::string::npos) << json;
  EXPECT_NE(json.find("\"correct_fraction\""), std::string::npos) << json;
}

TEST(LocalizeCli, AKidnapAfterTheEndIsRefused) {
  const auto r = run_capstep("localize --trials 1 --duration 5 --kidnap-at 6 --out /tmp/x");
  EXPECT_NE(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("--kidnap-at"), std::string::npos) << r.output;
}

}  // namespace

namespace {

TEST(FieldHeadingCli, TheStandingRobotsHeadingIsPrintedAsTheConfigValue) {
  const auto r = capstep::test::run_capstep("field-heading --duration 1");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("set compass.field_heading_deg: "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("over 1000 readings"), std::string::npos) << r.output;
}

}  // namespace
