// `capstep sim stand` on a URDF without collision shapes: refused at load (the feet would sink
// through the floor; the simulator's sink detection is tested in tests/sim/simulation_test.cpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <regex>
#include <string>

#include "tests/tools/cli.hpp"

namespace capstep::test {
namespace {

TEST(SimStandCli, ARobotWithoutCollisionShapesIsRefusedWithTheFootAndItsLine) {
  const std::string urdf = read_text(std::string(CAPSTEP_SOURCE_DIR) + "/models/teensize.urdf");
  const std::string stripped =
      std::regex_replace(urdf, std::regex("<collision>[\\s\\S]*?</collision>"), "");
  ASSERT_NE(stripped, urdf);
  const auto path = fresh_path("capstep_no_collision.urdf");
  std::ofstream(path) << stripped;
  const CliResult r = run_capstep("sim stand --duration 2 --urdf " + path.string());
  EXPECT_NE(r.status, 0) << r.output;
  const auto foot = stripped.find("<link name=\"left_foot\">");
  const int line = 1 + static_cast<int>(std::count(stripped.begin(), stripped.begin() + static_cast<long>(foot), '\n'));
  EXPECT_NE(r.output.find(path.string() + ":" + std::to_string(line) +
                          ": foot link 'left_foot' (of sole 'left_sole') has no <collision>"),
            std::string::npos)
      << r.output;
  const CliResult ok = run_capstep("sim stand --duration 2");
  EXPECT_EQ(ok.status, 0) << ok.output;
  EXPECT_NE(ok.output.find("fell: no"), std::string::npos) << ok.output;
}

}  // namespace
}  // namespace capstep::test
