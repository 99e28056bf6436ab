// The compliant actuation inside the robot cycle, on the simulated robot: the stance and swing
// roles follow the gait's support foot, and the feed-forward moves the goals off the references
// by the servo model's substitution.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

#include "control/actuation/actuation_config.hpp"
#include "control/balance/balance_config.hpp"
#include "control/model/robot_model.hpp"
#include "sim/lockstep_rig.hpp"
#include "sim/sim_config.hpp"

namespace capstep {
namespace {

const control::RobotModel& robot() {
  static const control::RobotModel m = control::RobotModel::load(
      CAPSTEP_SOURCE_DIR "/models/teensize.urdf", CAPSTEP_SOURCE_DIR "/config/robot.yaml");
  return m;
}

std::string shipped_actuation() {
  std::ifstream in(CAPSTEP_SOURCE_DIR "/config/actuation.yaml");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string replace_all(std::string s, const std::string& from, const std::string& to) {
  for (auto p = s.find(from); p != std::string::npos; p = s.find(from, p + to.size()))
    s.replace(p, from.size(), to);
  return s;
}

TEST(RobotCycleActuation, StanceAnkleComplianceFollowsTheSupportFoot) {
  const control::RobotModel& m = robot();
  const std::string text = replace_all(
      shipped_actuation(), "joints: {}",
      "joints:\n  left_ankle_roll: {stance: 0.3}\n  right_ankle_roll: {stance: 0.3}\n");
  const control::ActuationConfig act = control::parse_actuation_config(text, "a.yaml", m);
  sim::LockstepRig rig(m, control::load_balance_config(CAPSTEP_SOURCE_DIR "/config/balance.yaml"),
                       act, sim::load_sim_config(CAPSTEP_SOURCE_DIR "/config/sim.yaml"), 3);
  ASSERT_TRUE(rig.run_for(0.5));
  const int left_ankle = m.leg_joints(control::Foot::left)[5];
  const int right_ankle = m.leg_joints(control::Foot::right)[5];
  // Standing: every joint at its stand scale.
  EXPECT_DOUBLE_EQ(rig.command().stiffness[static_cast<std::size_t>(left_ankle)], 1.0);
  rig.cycle().set_walking(true);
  const std::uint64_t launch =
      static_cast<std::uint64_t>(rig.cycle().balance().config().startup_open_loop_steps);
  int launched = 0, checked = 0;
  for (int i = 0; i < 3000 && !rig.fell(); ++i) {
    const control::CycleRecord& r = rig.step();
    const int l = rig.cycle().balance().support_sign();  // +1 right support
    const auto stance = static_cast<std::size_t>(l > 0 ? right_ankle : left_ankle);
    const auto swing = static_cast<std::size_t>(l > 0 ? left_ankle : right_ankle);
    if (rig.cycle().balance().output().steps < launch) {
      // The start-up steps launch the sway with every joint stiff.
      EXPECT_DOUBLE_EQ(rig.command().stiffness[stance], 1.0) << "cycle " << i;
      ++launched;
      continue;
    }
    EXPECT_DOUBLE_EQ(rig.command().stiffness[stance], 0.3) << "cycle " << i << " t " << r.t_s;
    EXPECT_DOUBLE_EQ(rig.command().stiffness[swing], 1.0) << "cycle " << i;
    ++checked;
  }
  EXPECT_FALSE(rig.fell());
  EXPECT_GT(launched, 300);   // two steps of ~0.43 s
  EXPECT_GT(checked, 2000);
}

// With stance_stiff_within_m the stance ankle stiffens towards its stand scale as the CoM comes
// near the support sole: 0.3 + (1 - 0.3) (d - y_m) / d, y_m the mirrored CoM (here d = 0.2 m,
// wider than the orbit, so every single-support cycle is blended).
TEST(RobotCycleActuation, TheStanceLegStiffensAsTheComNearsItsSole) {
  const control::RobotModel& m = robot();
  std::string text = replace_all(
      shipped_actuation(), "joints: {}",
      "joints:\n  left_ankle_roll: {stance: 0.3}\n  right_ankle_roll: {stance: 0.3}\n");
  text = replace_all(text, "stance_stiff_within_m: 0.0", "stance_stiff_within_m: 0.2");
  const control::ActuationConfig act = control::parse_actuation_config(text, "a.yaml", m);
  ASSERT_DOUBLE_EQ(act.stance_stiff_within_m, 0.2);
  sim::LockstepRig rig(m, control::load_balance_config(CAPSTEP_SOURCE_DIR "/config/balance.yaml"),
                       act, sim::load_sim_config(CAPSTEP_SOURCE_DIR "/config/sim.yaml"), 3);
  ASSERT_TRUE(rig.run_for(0.5));
  const int left_ankle = m.leg_joints(control::Foot::left)[5];
  const int right_ankle = m.leg_joints(control::Foot::right)[5];
  rig.cycle().set_walking(true);
  const std::uint64_t launch =
      static_cast<std::uint64_t>(rig.cycle().balance().config().startup_open_loop_steps);
  int checked = 0;
  double lo = 1.0, hi = 0.0;
  for (int i = 0; i < 2500 && !rig.fell(); ++i) {
    const control::CycleRecord& r = rig.step();
    if (rig.cycle().balance().output().steps < launch || (r.flags & control::kCycleExchanged))
      continue;
    const int l = rig.cycle().balance().support_sign();
    const auto stance = static_cast<std::size_t>(l > 0 ? right_ankle : left_ankle);
    const double b = std::clamp((0.2 - l * double{r.y_m}) / 0.2, 0.0, 1.0);
    EXPECT_NEAR(rig.command().stiffness[stance], 0.3 + 0.7 * b, 1e-4) << "cycle " << i;
    lo = std::min(lo, rig.command().stiffness[stance]);
    hi = std::max(hi, rig.command().stiffness[stance]);
    ++checked;
  }
  EXPECT_GT(checked, 1500);
  EXPECT_LT(lo, hi - 0.05);  // the blend follows the CoM over the step
}

TEST(RobotCycleActuation, FeedForwardMovesTheGoalsOffTheReferencesAndNeutralDoesNot) {
  const control::RobotModel& m = robot();
  const control::BalanceConfig balance =
      control::load_balance_config(CAPSTEP_SOURCE_DIR "/config/balance.yaml");
  const sim::SimConfig sim_cfg = sim::load_sim_config(CAPSTEP_SOURCE_DIR "/config/sim.yaml");
  const control::ActuationConfig ff = control::parse_actuation_config(
      replace_all(shipped_actuation(), "feed_forward: false}", "feed_forward: true}"), "a.yaml", m);
  sim::LockstepRig with(m, balance, ff, sim_cfg, 3);
  sim::LockstepRig neutral(m, balance, sim_cfg, 3);
  ASSERT_TRUE(with.run_for(0.5));
  ASSERT_TRUE(neutral.run_for(0.5));
  double largest = 0.0, neutral_largest = 0.0;
  for (std::size_t j = 0; j < m.dof(); ++j) {
    largest = std::max(largest, std::abs(with.command().q_goal_rad[j] - with.cycle().q_ref()[j]));
    neutral_largest = std::max(
        neutral_largest, std::abs(neutral.command().q_goal_rad[j] - neutral.cycle().q_ref()[j]));
    // The substitution: K_s (goal - reference) is the joint's feed-forward torque.
    const double k = with.cycle().actuation().servo(j).stiffness_nm_rad;
    EXPECT_NEAR(k * (with.command().q_goal_rad[j] - with.cycle().q_ref()[j]),
                with.cycle().actuation().tau_ff_nm()[j], 1e-6 + 1e-6 * k)
        << m.joint(j).name;
  }
  EXPECT_GT(largest, 1e-3);  // standing: the arms' and legs' gravity torques move the goals
  EXPECT_EQ(neutral_largest, 0.0);
}

}  // namespace
}  // namespace capstep
