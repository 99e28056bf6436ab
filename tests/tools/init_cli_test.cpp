// `capstep init` on the second robot (tests/models): the configs it writes load with capstep's
// loaders, carry the model's geometry with where each value came from, and are not overwritten
// by accident; a URDF without sole frames is refused with the fix.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <string>

#include "control/actuation/actuation_config.hpp"
#include "control/balance/balance_model_check.hpp"
#include "control/kinematics/robot_geometry.hpp"
#include "control/model/robot_model.hpp"
#include "tests/models/kidsize_paths.hpp"
#include "tests/tools/cli.hpp"

namespace capstep::test {
namespace {

namespace fs = std::filesystem;

double value_of(const std::string& text, const std::string& key) {
  std::smatch m;
  EXPECT_TRUE(std::regex_search(text, m, std::regex("\n  " + key + ": ([-0-9.e]+)"))) << key;
  return m.empty() ? 0.0 : std::stod(m[1]);
}

TEST(InitCli, WritesConfigsThatLoadAndSayWhereTheValuesCameFrom) {
  const fs::path out = fresh_path("capstep_init_kidsize");
  const CliResult r = run_capstep("init --urdf " + kKidsizeUrdf + " --out " + out.string());
  ASSERT_EQ(r.status, 0) << r.output;
  const auto model = control::RobotModel::load(kKidsizeUrdf, (out / "robot.yaml").string());
  EXPECT_EQ(model.dof(), 18u);
  const control::RobotGeometry g = control::measure_robot_geometry(model);
  // Loads as the commands load it (checked against the model).
  const control::BalanceConfig b =
      control::load_balance_config((out / "balance.yaml").string(), model);
  (void)control::load_actuation_config((out / "actuation.yaml").string(), model);
  EXPECT_NEAR(b.gait.hip_width, 0.09, 1e-4);
  EXPECT_NEAR(b.gait.leg_height, g.leg_height_m, 1e-4);
  EXPECT_NEAR(b.controller.omega_gravity, g.omega, 1e-3);
  EXPECT_GE(b.controller.min_step_size, g.foot_width_m);
  const std::string robot = read_text(out / "robot.yaml");
  const std::string balance = read_text(out / "balance.yaml");
  // The guesses, from the URDF's structure: soles, the IMU frame, the continuous joints' limits,
  // the servos from the effort limits, the package's folder for package:// meshes.
  EXPECT_NE(robot.find("soles:\n  left: l_sole\n  right: r_sole"), std::string::npos) << robot;
  EXPECT_NE(robot.find("link: imu_frame"), std::string::npos) << robot;
  EXPECT_NE(robot.find("rpy_deg: [0.0, 0.0, -90.0]"), std::string::npos) << robot;
  EXPECT_NE(robot.find("{name: l_hip_yaw_joint, model: MX-64-2.0"), std::string::npos) << robot;
  EXPECT_NE(robot.find("{name: neck_yaw_joint, model: MX-28-2.0"), std::string::npos) << robot;
  EXPECT_NE(robot.find("limits_deg: [-180.0, 180.0]"), std::string::npos) << robot;
  EXPECT_NE(robot.find("mesh_search_path: ["), std::string::npos) << robot;
  // The checked standing pose: knees forward, soles level, the CoM over the feet.
  EXPECT_NE(robot.find("l_knee_joint: 40.0"), std::string::npos) << robot;
  EXPECT_NE(robot.find("l_hip_pitch_joint: -20.0"), std::string::npos) << robot;
  EXPECT_TRUE(g.soles_level);
  EXPECT_EQ(control::check_standing_pose(g), "");
  // Every geometric value says where it came from.
  EXPECT_NE(balance.find("# sqrt(g / h), h = "), std::string::npos) << balance;
  EXPECT_NE(balance.find("# half the hip width"), std::string::npos) << balance;
  EXPECT_NE(balance.find("# the foot width (0.07 m, its collision geometry) + 1 cm"),
            std::string::npos)
      << balance;
  EXPECT_NE(balance.find("# m, hip frame to sole, standing pose"), std::string::npos) << balance;
  EXPECT_NEAR(value_of(balance, "min_step_size"), 0.08, 1e-9);
}

// On the shipped robot's URDF, init finds what was tuned by hand in config/robot.yaml and
// config/balance.yaml.
TEST(InitCli, OnTheShippedRobotItFindsTheShippedValues) {
  const fs::path out = fresh_path("capstep_init_teensize");
  const std::string urdf = std::string(CAPSTEP_SOURCE_DIR) + "/models/teensize.urdf";
  const CliResult r = run_capstep("init --urdf " + urdf + " --out " + out.string());
  ASSERT_EQ(r.status, 0) << r.output;
  const std::string robot = read_text(out / "robot.yaml");
  // Two XM540-W270 in parallel where the URDF's effort is 21.2 N m at 30 rev/min (knee), two MX-106
  // at 16.8 N m (hip pitch), one elsewhere.
  EXPECT_NE(robot.find("{name: left_hip_pitch, model: MX-106-2.0, servos: [{id: 3, direction: 1, "
                       "zero_offset_deg: 0.0}, {id: 4,"),
            std::string::npos)
      << robot;
  EXPECT_NE(robot.find("{name: left_knee, model: XM540-W270, servos: [{id: 5, direction: 1, "
                       "zero_offset_deg: 0.0}, {id: 6,"),
            std::string::npos)
      << robot;
  EXPECT_NE(robot.find("{name: left_ankle_roll, model: MX-106-2.0, servos: [{id: 8, direction: 1, "
                       "zero_offset_deg: 0.0}]}"),
            std::string::npos)
      << robot;
  EXPECT_NE(robot.find("{name: neck_yaw, model: MX-64-2.0"), std::string::npos) << robot;
  EXPECT_NE(robot.find("soles:\n  left: left_sole\n  right: right_sole"), std::string::npos);
  EXPECT_NE(robot.find("left_knee: 40.0"), std::string::npos) << robot;
  const std::string written = read_text(out / "balance.yaml");
  const std::string shipped = read_text(std::string(CAPSTEP_SOURCE_DIR) + "/config/balance.yaml");
  for (const char* key : {"omega", "alpha", "delta", "open_loop_step_time", "nominal_step_size",
                          "min_step_size", "hip_width", "sway_amplitude", "min_step_time"}) {
    EXPECT_NEAR(value_of(written, key), value_of(shipped, key), 1e-3) << key;
  }
  EXPECT_NEAR(value_of(written, "leg_height"), value_of(shipped, "leg_height"), 2e-3);
  EXPECT_NEAR(value_of(written, "step_height"), value_of(shipped, "step_height"), 1e-3);
}

TEST(InitCli, RefusesToOverwriteWithoutForce) {
  const fs::path out = fresh_path("capstep_init_twice");
  ASSERT_EQ(run_capstep("init --urdf " + kKidsizeUrdf + " --out " + out.string()).status, 0);
  const CliResult again = run_capstep("init --urdf " + kKidsizeUrdf + " --out " + out.string());
  EXPECT_EQ(again.status, 2) << again.output;
  EXPECT_NE(again.output.find("robot.yaml exists; pass --force to overwrite it"), std::string::npos)
      << again.output;
  EXPECT_EQ(run_capstep("init --force --urdf " + kKidsizeUrdf + " --out " + out.string()).status,
            0);
}

TEST(InitCli, AUrdfWithoutSoleFramesIsRefusedWithTheFix) {
  std::string urdf = read_text(kKidsizeUrdf);
  for (const std::string side : {"l", "r"}) {
    const std::string link = "<link name=\"" + side + "_sole\"/>";
    urdf.erase(urdf.find(link), link.size());
    const auto j = urdf.find("<joint name=\"" + side + "_sole_joint\"");
    urdf.erase(j, urdf.find("</joint>", j) + 8 - j);
  }
  const fs::path dir = fresh_path("capstep_init_nosole");
  fs::create_directories(dir / "urdf");
  const fs::path u = dir / "urdf" / "robot.urdf";
  std::ofstream(u) << urdf;
  const CliResult r = run_capstep("init --urdf " + u.string() + " --out " + (dir / "cfg").string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find(u.string() + ": no sole frames found"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("origin on the sole, z normal to it"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace capstep::test
