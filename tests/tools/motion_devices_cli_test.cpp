// `capstep motion play --hw hil` (the drivers on in-process emulated devices)
// and `--hw real
// --hardware FILE` (the robot's start-up path, here on emulated devices served
// by this test): the motion plays to its end through the drivers with no loop
// allocation; on the real path every start-up state is passed, torque goes on
// once per servo and off last, and every servo of a joint the motion moves
// received that joint's last keyframe.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "cli.hpp"
#include "control/model/robot_model.hpp"
#include "control/motion/motion_file.hpp"
#include "sim/hil/emulated_robot.hpp"
#include "sim/sim_config.hpp"

namespace capstep::test {
namespace {

namespace fs = std::filesystem;
const std::string kSource = CAPSTEP_SOURCE_DIR;

const control::RobotModel &robot() {
  static const control::RobotModel m = control::RobotModel::load(
      kSource + "/models/teensize.urdf", kSource + "/config/robot.yaml");
  return m;
}

TEST(MotionPlayDevices, SitDownThroughTheDriversOnEmulatedDevices) {
  const CliResult r = run_capstep("motion play sit_down --hw hil");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("through the real drivers on emulated devices"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("motion sit_down: played 2.000 s,"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("loop allocations 0 after warm-up"),
            std::string::npos)
      << r.output;
}

TEST(MotionPlayDevices, SitDownOnTheRealStartUpPathAgainstEmulatedDevices) {
  sim::EmulatedRobotOptions o;
  o.imu_socket = "/tmp/capstep_motion_real.sock";
  sim::EmulatedRobot devices(
      robot(), sim::load_sim_config(kSource + "/config/sim.yaml"), o);
  const fs::path dir = fresh_path("capstep_motion_real");
  fs::create_directories(dir);
  const fs::path hardware = dir / "hardware.yaml";
  std::ofstream(hardware) << devices.hardware_yaml(
      robot(), read_text(kSource + "/config/hardware.yaml"));
  const CliResult r = run_capstep("motion play sit_down --hw real --hardware " +
                                  hardware.string());
  ASSERT_EQ(r.status, 0) << r.output;
  std::size_t at = 0;
  for (const char *state :
       {"state: open_devices", "state: probe_servos", "state: check_supply",
        "state: configure_servos", "state: enable_torque",
        "motion sit_down: played 2.000 s,",
        "loop allocations 0 after warm-up"}) {
    const std::size_t next = r.output.find(state, at);
    ASSERT_NE(next, std::string::npos) << state << " (in order) in\\n"
                                       << r.output;
    at = next;
  }
  // Torque on once per servo, then off for every servo, the offs last.
  const auto events = devices.record().torque_events();
  std::size_t on = 0, off = 0;
  bool off_seen = false;
  for (const auto &e : events) {
    if (e.on) {
      ++on;
      EXPECT_FALSE(off_seen) << "torque on after an off";
    } else {
      ++off;
      off_seen = true;
    }
  }
  const std::size_t servos =
      24; // config/robot.yaml: 20 joints, hips and knees doubled
  EXPECT_EQ(on, servos);
  EXPECT_GE(off, servos);
  // Every servo of a joint sit_down moves went to that joint's last goal (the
  // servo angle: direction * q + zero offset, config/robot.yaml). The last goal
  // a servo received is the present position the drivers write with torque off,
  // within the servo's position error.
  const control::Motion motion =
      control::load_motion(robot(), kSource + "/motions/sit_down.yaml");
  const control::Keyframe &last = motion.keyframes.back();
  std::size_t servo = 0, checked = 0;
  for (std::size_t j = 0; j < robot().dof(); ++j) {
    const auto &sv = robot().joint(j).servo;
    for (std::size_t k = 0; k < sv.count; ++k, ++servo) {
      if (!last.sets_q[j])
        continue;
      const double want =
          sv.direction[k] * last.q_rad[j] + sv.zero_offset_rad[k];
      EXPECT_NEAR(devices.record().last_goal_rad(servo), want, 0.04)
          << "servo " << servo;
      ++checked;
    }
  }
  EXPECT_GE(checked, 8U);
}

} // namespace
} // namespace capstep::test
