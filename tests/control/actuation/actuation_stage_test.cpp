// The actuation stage: roles from the weight share, stiffness per role, the substituted goals
// producing the gravity torques at the reference, the goal-current mode, and no heap allocation in
// any per-cycle function (rt's allocation counter).
#include "control/actuation/actuation_stage.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <random>
#include <sstream>
#include <vector>

#include "rt/allocation_counter.hpp"

namespace capstep::control {
namespace {

const RobotModel& robot() {
  static const RobotModel m =
      RobotModel::load(std::string(CAPSTEP_SOURCE_DIR) + "/models/teensize.urdf",
                       std::string(CAPSTEP_SOURCE_DIR) + "/config/robot.yaml");
  return m;
}

std::string repo_text() {
  std::ifstream in(std::string(CAPSTEP_SOURCE_DIR) + "/config/actuation.yaml");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string replace_all(std::string s, const std::string& from, const std::string& to) {
  for (auto pos = s.find(from); pos != std::string::npos; pos = s.find(from, pos + to.size())) {
    s.replace(pos, from.size(), to);
  }
  return s;
}

// The shipped config with distinct scales per role (stand 0.9, stance 0.7, swing 0.4, double
// support 0.6) and the
// gravity feed-forward on (shipped off).
ActuationConfig role_config(const std::string& extra_from = "", const std::string& extra_to = "") {
  std::string text = replace_all(repo_text(), "stand: 1.0, stance: 1.0, swing: 1.0, double_support: 1.0",
                                 "stand: 0.9, stance: 0.7, swing: 0.4, double_support: 0.6");
  text = replace_all(text, "feed_forward: false}", "feed_forward: true}");
  if (!extra_from.empty()) text = replace_all(text, extra_from, extra_to);
  return parse_actuation_config(text, "actuation.yaml", robot());
}

bool in_leg(const RobotModel& m, Foot f, std::size_t j) {
  for (const int k : m.leg_joints(f)) {
    if (static_cast<std::size_t>(k) == j) return true;
  }
  return false;
}

TEST(ActuationStage, RolesFollowTheWeightShare) {
  const RobotModel& m = robot();
  ActuationStage stage(m, role_config());
  KinematicsData kin(m);
  const JointVector q = standing_pose(m);
  forward_kinematics(m, kin, q);
  ActuatorCommand cmd;
  const Eigen::Vector3d g(0, 0, -9.81);
  struct Case {
    double share;
    bool standing;
    double left, right;
  };
  for (const Case c :
       {Case{1.0, false, 0.7, 0.4}, Case{0.95, false, 0.7, 0.4}, Case{0.0, false, 0.4, 0.7},
        Case{0.08, false, 0.4, 0.7}, Case{0.5, false, 0.6, 0.6}, Case{0.85, false, 0.6, 0.6},
        Case{1.0, true, 0.9, 0.9}, Case{0.3, true, 0.9, 0.9}}) {
    stage.set_standing(c.standing);
    stage.update(kin, g, c.share, q.data(), cmd);
    EXPECT_EQ(cmd.joint_count, m.dof());
    for (std::size_t j = 0; j < m.dof(); ++j) {
      const double expected = in_leg(m, Foot::left, j)    ? c.left
                              : in_leg(m, Foot::right, j) ? c.right
                                                          : 0.9;
      EXPECT_DOUBLE_EQ(cmd.stiffness[j], expected)
          << m.joint(j).name << " share " << c.share << " standing " << c.standing;
    }
  }
  stage.set_standing(false);
  stage.update(kin, g, 1.0, q.data(), cmd);
  EXPECT_EQ(stage.roles()[static_cast<std::size_t>(m.leg_joints(Foot::left)[3])],
            ActuationRole::stance);
  EXPECT_EQ(stage.roles()[static_cast<std::size_t>(m.leg_joints(Foot::right)[3])],
            ActuationRole::swing);
  stage.update(kin, g, 0.5, q.data(), cmd);
  EXPECT_EQ(stage.roles()[static_cast<std::size_t>(m.leg_joints(Foot::left)[3])],
            ActuationRole::double_support);
}

// A stage with role_config() on the standing pose's kinematics, and a command to write.
struct StandingStage {
  explicit StandingStage(const RobotModel& m)
      : stage(m, role_config()), kin(m), q(standing_pose(m)) {
    forward_kinematics(m, kin, q);
  }
  ActuationStage stage;
  KinematicsData kin;
  JointVector q;
  ActuatorCommand cmd;
  Eigen::Vector3d g{0, 0, -9.81};
};

// The stance blend moves only the stance leg towards its stand scale (stand 0.9, stance 0.7):
// half way at 0.5, the stand scale at 1, clamped outside [0, 1]; swing and arms unchanged.
TEST(ActuationStage, StanceBlendStiffensOnlyTheStanceLegTowardsItsStandScale) {
  const RobotModel& m = robot();
  StandingStage st(m);
  ActuationStage& stage = st.stage;
  for (const auto& [blend, stance] :
       {std::pair{0.0, 0.7}, std::pair{0.5, 0.8}, std::pair{1.0, 0.9}, std::pair{3.0, 0.9},
        std::pair{-1.0, 0.7}}) {
    stage.set_stance_blend(blend);
    stage.update(st.kin, st.g, 1.0, st.q.data(), st.cmd);  // left stance, right swing
    for (std::size_t j = 0; j < m.dof(); ++j) {
      const double expected = in_leg(m, Foot::left, j)    ? stance
                              : in_leg(m, Foot::right, j) ? 0.4
                                                          : 0.9;
      EXPECT_NEAR(st.cmd.stiffness[j], expected, 1e-12) << m.joint(j).name << " blend " << blend;
    }
  }
}

// At q = q_ref the servo's static torque K_s(round(s P)) (q_goal - q) equals the gravity torque:
// the posture is held by the feed-forward, not by a position error.
TEST(ActuationStage, SubstitutedGoalsProduceTheGravityTorquesAtTheReference) {
  const RobotModel& m = robot();
  ActuationStage stage(m, role_config());
  KinematicsData kin(m);
  FeedForwardModel ff(m);
  FeedForwardData d;
  std::mt19937_64 rng(7);
  ActuatorCommand cmd;
  for (int trial = 0; trial < 50; ++trial) {
    JointVector q = standing_pose(m);
    for (Eigen::Index j = 0; j < q.size(); ++j) {
      q[j] += std::uniform_real_distribution<double>(-0.2, 0.2)(rng);
    }
    forward_kinematics(m, kin, q);
    const Eigen::Vector3d g = Eigen::Vector3d(0.8, -0.5, -9.7).normalized() * 9.81;
    const double share = std::uniform_real_distribution<double>(0.0, 1.0)(rng);
    stage.update(kin, g, share, q.data(), cmd);
    gravity_torque(ff, kin, g, share, d);
    EXPECT_FALSE(cmd.use_goal_current);
    double largest = 0.0;
    for (std::size_t j = 0; j < m.dof(); ++j) {
      EXPECT_NEAR(stage.tau_ff_nm()[j], d.tau_gravity_nm[j], 1e-12);
      const double tau = servo_torque_nm(stage.servo(j), cmd.stiffness[j], cmd.q_goal_rad[j],
                                         q[static_cast<Eigen::Index>(j)]);
      const double limit = stage.servo(j).torque_limit_nm;
      EXPECT_NEAR(tau, std::clamp(d.tau_gravity_nm[j], -limit, limit), 1e-9) << m.joint(j).name;
      largest = std::max(largest, std::abs(d.tau_gravity_nm[j]));
    }
    EXPECT_GT(largest, 1.0);
  }
}

TEST(ActuationStage, FeedForwardSwitchGravityScaleAndLimpFloor) {
  const RobotModel& m = robot();
  const std::size_t ankle = m.joint_index("left_ankle_pitch");
  const std::size_t knee = m.joint_index("left_knee");
  ActuationConfig c = role_config("gravity_scale: 1.0", "gravity_scale: 0.5");
  c.joints[ankle].feed_forward = false;
  c.joints[knee].stiffness = {0.01, 0.01, 0.01};  // below the limp floor 0.02
  ActuationStage stage(m, c);
  KinematicsData kin(m);
  FeedForwardModel ff(m);
  FeedForwardData d;
  const JointVector q = standing_pose(m);
  forward_kinematics(m, kin, q);
  const Eigen::Vector3d g(0, 0, -9.81);
  gravity_torque(ff, kin, g, 1.0, d);
  ActuatorCommand cmd;
  stage.update(kin, g, 1.0, q.data(), cmd);
  for (std::size_t j = 0; j < m.dof(); ++j) {
    const double qj = q[static_cast<Eigen::Index>(j)];
    if (j == ankle || j == knee) {
      EXPECT_EQ(cmd.q_goal_rad[j], qj) << m.joint(j).name;
    } else if (std::abs(d.tau_gravity_nm[j]) > 1e-3) {
      EXPECT_NE(cmd.q_goal_rad[j], qj);
    }
    EXPECT_NEAR(stage.tau_ff_nm()[j], j == ankle ? 0.0 : 0.5 * d.tau_gravity_nm[j], 1e-12);
  }
  EXPECT_GT(std::abs(d.tau_gravity_nm[knee]), 1.0);  // the knee would have had an offset
}

TEST(ActuationStage, GoalCurrentModeSendsTheBudgetAndTheReference) {
  const RobotModel& m = robot();
  ActuationConfig c = role_config("mode: position_substitution", "mode: goal_current");
  const std::size_t elbow = m.joint_index("right_elbow");
  c.joints[elbow].feed_forward = false;
  ActuationStage stage(m, c);
  KinematicsData kin(m);
  const JointVector q = standing_pose(m);
  forward_kinematics(m, kin, q);
  ActuatorCommand cmd;
  stage.update(kin, Eigen::Vector3d(0, 0, -9.81), 0.0, q.data(), cmd);
  EXPECT_TRUE(cmd.use_goal_current);
  for (std::size_t j = 0; j < m.dof(); ++j) {
    EXPECT_EQ(cmd.q_goal_rad[j], q[static_cast<Eigen::Index>(j)]);
    const ServoJointParams& p = stage.servo(j);
    const double expected =
        j == elbow ? p.stall_current_a
                   : std::min((std::abs(stage.tau_ff_nm()[j]) + c.goal_current_margin_nm) /
                                  (p.servo_count * p.torque_constant_nm_a),
                              p.stall_current_a);
    EXPECT_NEAR(cmd.goal_current_a[j], expected, 1e-12) << m.joint(j).name;
    EXPECT_GT(cmd.goal_current_a[j], 0.0);
  }
}

TEST(LoopAllocation, ActuationAllocatesNothing) {
  ASSERT_TRUE(rt::allocation_counting_active());
  {
    rt::AllocationScope probe;
    std::vector<double> v(100);
    EXPECT_GT(probe.allocations(), 0u);  // so the zero count below means something
  }
  const RobotModel& m = robot();
  for (const bool current : {false, true}) {
    const ActuationConfig c =
        role_config("mode: position_substitution",
                    current ? "mode: goal_current" : "mode: position_substitution");
    ActuationStage stage(m, c);
    KinematicsData kin(m);
    FeedForwardModel ff(m);
    FeedForwardData d;
    JointVector q = standing_pose(m);
    JointVector dq = JointVector::Constant(q.size(), 0.3);
    JointVector qdd = JointVector::Constant(q.size(), 2.0);
    ActuatorCommand cmd;
    double sink = 0.0;
    rt::AllocationScope scope;
    for (int cycle = 0; cycle < 200; ++cycle) {
      q[3] = 0.7 + 0.001 * cycle;
      forward_kinematics(m, kin, q);
      const double share = (cycle % 11) / 10.0;
      stage.set_standing(cycle % 50 == 0);
      stage.update(kin, Eigen::Vector3d(0.1, 0.2, -9.8), share, q.data(), cmd);
      gravity_torque(ff, kin, Eigen::Vector3d(0, 0, -9.81), share, d);
      inertial_torque(ff, kin, dq.data(), qdd.data(), share, d);
      fixed_trunk_inverse_dynamics(ff, kin, dq.data(), qdd.data(), d);
      sink += substituted_goal_rad(stage.servo(0), 0.1, 2.0, 0.5, 0.02) +
              goal_current_a(stage.servo(0), 2.0, 0.5) +
              servo_torque_nm(stage.servo(0), 0.5, 0.2, 0.1) +
              effective_stiffness(stage.servo(0), 0.3) + stage.tau_ff_nm()[0];
    }
    EXPECT_EQ(scope.allocations(), 0u) << "goal_current " << current;
    EXPECT_TRUE(std::isfinite(sink));
  }
}

}  // namespace
}  // namespace capstep::control
