// `capstep sim stand` tells a robot that does not stand: a URDF without collision shapes sinks
// through the floor, which is a fall (exit 3), not "fell: no".
#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <string>

#include "tests/tools/cli.hpp"

namespace capstep::test {
namespace {

TEST(SimStandCli, ARobotWithoutCollisionShapesFallsThroughTheFloorAndSaysSo) {
  const std::string urdf = read_text(std::string(CAPSTEP_SOURCE_DIR) + "/models/teensize.urdf");
  const std::string stripped =
      std::regex_replace(urdf, std::regex("<collision>[\\s\\S]*?</collision>"), "");
  ASSERT_NE(stripped, urdf);
  const auto path = fresh_path("capstep_no_collision.urdf");
  std::ofstream(path) << stripped;
  const CliResult r = run_capstep("sim stand --duration 2 --urdf " + path.string());
  EXPECT_EQ(r.status, 3) << r.output;
  EXPECT_NE(r.output.find("fell: yes (trunk sank below half its standing height"),
            std::string::npos)
      << r.output;
  const CliResult ok = run_capstep("sim stand --duration 2");
  EXPECT_EQ(ok.status, 0) << ok.output;
  EXPECT_NE(ok.output.find("fell: no"), std::string::npos) << ok.output;
}

}  // namespace
}  // namespace capstep::test
