// `capstep run`'s status line names the device guard's faults: none on a clean
// HIL run, and the device hold once the emulated servos stop answering most
// reads (the robot stands).
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "tests/tools/cli.hpp"

namespace {

using capstep::test::CliResult;
using capstep::test::run_capstep;

std::string out_dir(const char *name) {
  return (std::filesystem::temp_directory_path() / name).string();
}

TEST(RunStatusLine, ShowsNoFaultOnACleanHilRun) {
  const CliResult r =
      run_capstep("run --hw hil --duration 3 --no-pushes --no-png --out " +
                  out_dir("capstep-status-clean"));
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("faults: none"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("faults: device hold"), std::string::npos)
      << r.output;
}

TEST(RunStatusLine, ShowsTheDeviceHoldWhenTheServosGoSilent) {
  // 97 % of the status packets dropped: some servo is silent for
  // joint_silent_stop_s at once.
  const CliResult r =
      run_capstep("run --hw hil --duration 3 --no-pushes --no-png "
                  "--drop-status 0.97 --out " +
                  out_dir("capstep-status-silent"));
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("  device hold  "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("faults: device hold"), std::string::npos)
      << r.output;
}

} // namespace
