// The fall recovery driven by attitudes as the estimator would report them:
// upright nothing happens; a fast tip starts the protective pose (stiffness
// capped); lying still on the front starts the prone get-up at full stiffness;
// upright after it (and the settle time) is a get-up, still lying a failed one;
// lying on a side or on a side without a get-up gives up. No allocation in any
// of it.
#include "control/behavior/fall_recovery.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <string>

#include "control/model/robot_model.hpp"
#include "control/motion/motion_file.hpp"
#include "rt/allocation_counter.hpp"

namespace capstep::control {
namespace {

const std::string kSource = CAPSTEP_SOURCE_DIR;

const RobotModel &model() {
  static const RobotModel m = RobotModel::load(
      kSource + "/models/teensize.urdf", kSource + "/config/robot.yaml");
  return m;
}
const FallConfig &config() {
  static const FallConfig c = load_fall_config(kSource + "/config/falls.yaml");
  return c;
}
const Motion &protect() {
  static const Motion m =
      load_motion(model(), kSource + "/motions/fall_protect.yaml");
  return m;
}
// A stand-in get-up (the recovery judges the attitude, not the motion):
// stand_up.
const Motion &getup() {
  static const Motion m =
      load_motion(model(), kSource + "/motions/stand_up.yaml");
  return m;
}

constexpr double kDt = 1e-3;

ActuatorCommand standing_command() {
  ActuatorCommand out;
  out.joint_count = static_cast<std::uint32_t>(model().dof());
  const auto q = model().standing_pose();
  for (std::size_t j = 0; j < model().dof(); ++j)
    out.q_goal_rad[j] = q[j], out.stiffness[j] = 1.0;
  out.torque_enable = true;
  return out;
}

/// Drives the recovery for `seconds` at attitude `R` (rate `w`), the
/// controller's command standing each cycle as the loop's would be; counts the
/// events.
struct Drive {
  FallRecovery &r;
  int falling = 0, getting_up = 0, got_up = 0, failed = 0, gave_up = 0;
  std::uint64_t allocations = 0; ///< in update() calls
  double max_stiffness_while_protecting = 0.0,
         min_stiffness_while_getting_up = 1.0;
  void run(const Eigen::Matrix3d &R, const Eigen::Vector3d &w, double seconds) {
    for (int i = 0; i < static_cast<int>(seconds / kDt); ++i) {
      ActuatorCommand out = standing_command();
      rt::AllocationScope scope;
      const FallRecoveryEvent e = r.update(R, w, kDt, out);
      allocations += scope.allocations();
      falling += e == FallRecoveryEvent::falling;
      getting_up += e == FallRecoveryEvent::getting_up;
      got_up += e == FallRecoveryEvent::got_up;
      failed += e == FallRecoveryEvent::getup_failed;
      gave_up += e == FallRecoveryEvent::gave_up;
      if (r.active() && !r.getting_up())
        for (std::size_t j = 0; j < out.joint_count; ++j)
          max_stiffness_while_protecting =
              std::max(max_stiffness_while_protecting, out.stiffness[j]);
      if (r.getting_up() &&
          e == FallRecoveryEvent::none) // the get-up's own cycles
        for (std::size_t j = 0; j < out.joint_count; ++j)
          min_stiffness_while_getting_up =
              std::min(min_stiffness_while_getting_up, out.stiffness[j]);
    }
  }
  /// A forward fall: pitch 0 -> `to` at 3 rad/s.
  void tip(double to) {
    for (double a = 0.0; a < to; a += 3.0 * kDt)
      run(pitched(a), Eigen::Vector3d(0, 3.0, 0), kDt);
  }
  static Eigen::Matrix3d pitched(double rad) {
    return Eigen::AngleAxisd(rad, Eigen::Vector3d::UnitY()).toRotationMatrix();
  }
};

TEST(FallRecovery, ProtectsThenGetsUpFromProneAndHandsBackWhenUpright) {
  FallRecovery r(config(), {&protect(), &getup(), nullptr});
  Drive d{r};
  d.run(Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), 0.3);
  EXPECT_FALSE(r.active()) << "upright: the controller's command stands";
  d.tip(1.5);
  EXPECT_EQ(d.falling, 1);
  EXPECT_LE(d.max_stiffness_while_protecting,
            config().protect_stiffness + 1e-12);
  d.run(Drive::pitched(1.5), Eigen::Vector3d::Zero(),
        1.5); // lying still on the front
  ASSERT_EQ(d.getting_up, 1);
  EXPECT_EQ(r.getup_side(), FallPhase::lying_prone);
  // The get-up (stand_up: 3.6 s) stands the robot up: upright attitude from
  // here.
  d.run(Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), 6.0);
  EXPECT_EQ(d.got_up, 1);
  EXPECT_EQ(d.failed, 0);
  EXPECT_EQ(d.gave_up, 0);
  EXPECT_DOUBLE_EQ(d.min_stiffness_while_getting_up, 1.0);
  EXPECT_FALSE(r.active()) << "after the get-up the controller takes over";
  EXPECT_EQ(d.allocations, 0U) << "no allocation across a fall and a get-up";
}

TEST(FallRecovery, AGetUpThatLeavesTheRobotLyingFails) {
  FallRecovery r(config(), {&protect(), &getup(), nullptr});
  Drive d{r};
  d.tip(1.5);
  d.run(Drive::pitched(1.5), Eigen::Vector3d::Zero(),
        8.0); // lies on through the get-up
  EXPECT_EQ(d.getting_up, 1);
  EXPECT_EQ(d.failed, 1);
  EXPECT_EQ(d.got_up, 0);
}

TEST(FallRecovery, GivesUpOnASideOrASideWithoutAGetUp) {
  {
    FallRecovery r(config(), {&protect(), &getup(), &getup()});
    Drive d{r};
    // Tipping sideways (about x) onto the side.
    for (double a = 0.0; a < 1.5; a += 3.0 * kDt)
      d.run(Eigen::AngleAxisd(a, Eigen::Vector3d::UnitX()).toRotationMatrix(),
            Eigen::Vector3d(3.0, 0, 0), kDt);
    d.run(Eigen::AngleAxisd(1.5, Eigen::Vector3d::UnitX()).toRotationMatrix(),
          Eigen::Vector3d::Zero(), 2.0);
    EXPECT_EQ(d.falling, 1);
    EXPECT_EQ(d.getting_up, 0);
    EXPECT_EQ(d.gave_up, 1);
  }
  {
    FallRecovery r(config(),
                   {&protect(), nullptr, nullptr}); // no get-up at all
    Drive d{r};
    d.tip(1.5);
    d.run(Drive::pitched(1.5), Eigen::Vector3d::Zero(), 2.0);
    EXPECT_EQ(d.getting_up, 0);
    EXPECT_EQ(d.gave_up, 1);
  }
}

} // namespace
} // namespace capstep::control
