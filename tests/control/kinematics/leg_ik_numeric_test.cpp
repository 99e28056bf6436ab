// The numerical leg IK against the whole-body forward kinematics (itself checked against KDL):
// random reachable poses of the second robot's legs, whose hip axes do not meet and whose sole is
// offset from the ankle, solved to 1e-9 m and 1e-9 rad.
#include "control/kinematics/leg_ik_numeric.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>

#include "control/gait/model_leg_ik.hpp"
#include "control/kinematics/forward_kinematics.hpp"
#include "rt/allocation_counter.hpp"
#include "tests/models/kidsize_paths.hpp"

namespace capstep::control {
namespace {

const RobotModel& kidsize() {
  static const RobotModel m =
      RobotModel::load(capstep::test::kKidsizeUrdf, capstep::test::kKidsizeRobotYaml);
  return m;
}

const RobotModel& teensize() {
  static const RobotModel m =
      RobotModel::load(std::string(CAPSTEP_SOURCE_DIR) + "/models/teensize.urdf",
                       std::string(CAPSTEP_SOURCE_DIR) + "/config/robot.yaml");
  return m;
}

// Sole pose in the hip frame by the whole-body FK (an implementation independent of leg_chain).
Transform sole_in_hip(const RobotModel& m, const LegChain& leg, const std::array<double, 6>& a) {
  JointVector q = standing_pose(m);
  for (std::size_t k = 0; k < 6; ++k) q[leg.q_index[k]] = a[k];
  KinematicsData kin(m);
  forward_kinematics(m, kin, q);
  Transform X = kin.X_trunk_link[static_cast<std::size_t>(m.sole_link(leg.foot))];
  X.p -= leg.hip_in_trunk;
  return X;
}

double angle_between(const Eigen::Matrix3d& A, const Eigen::Matrix3d& B) {
  return Eigen::AngleAxisd(A * B.transpose()).angle();
}

// Leg angles a stepping robot reaches: within the limits, the knee bent, the hips and ankles
// within +-0.5 rad.
std::array<double, 6> random_leg_angles(const LegChain& leg, std::mt19937_64& rng) {
  std::array<double, 6> a{};
  for (std::size_t k = 0; k < 6; ++k) {
    double lo = std::max(leg.lower_rad[k], -0.5), hi = std::min(leg.upper_rad[k], 0.5);
    if (k == 3) lo = 0.3, hi = std::min(leg.upper_rad[k], 1.8);
    a[k] = std::uniform_real_distribution<double>(lo, hi)(rng);
  }
  return a;
}

TEST(LegIkNumeric, ChainMatchesTheWholeBodyKinematics) {
  std::mt19937_64 rng(7);
  for (const Foot f : {Foot::left, Foot::right}) {
    const LegChain leg = make_leg_chain(kidsize(), f);
    for (int i = 0; i < 200; ++i) {
      const auto a = random_leg_angles(leg, rng);
      Transform X;
      leg_fk(leg, a, X);
      const Transform ref = sole_in_hip(kidsize(), leg, a);
      EXPECT_LT((X.p - ref.p).norm(), 1e-12);
      EXPECT_LT(angle_between(X.R, ref.R), 1e-12);
    }
  }
}

TEST(LegIkNumeric, TheSolverIsChosenFromTheModel) {
  const ModelLegIk teen(teensize());
  EXPECT_EQ(teen.solver(), LegIkSolver::analytic);
  EXPECT_TRUE(teen.analytic_refusal().empty());
  const ModelLegIk kid(kidsize());
  EXPECT_EQ(kid.solver(), LegIkSolver::numeric);
  // Says which joint breaks the analytic structure: the offset hip pitch axis.
  EXPECT_NE(kid.analytic_refusal().find("l_hip_pitch_joint"), std::string::npos)
      << kid.analytic_refusal();
  // The hip frame sits at the hip pitch joint (12 mm ahead of the yaw axis).
  EXPECT_NEAR(kid.leg(GaitLeg::left).hip_in_trunk.x(), 0.012, 1e-12);
  EXPECT_NEAR(kid.hip_width(), 0.09, 1e-12);
}

// Cold start from the standing pose, as the first cycle after start-up: random reachable poses
// within the iteration cap.
TEST(LegIkNumeric, RandomReachablePosesFromTheStandingPose) {
  std::mt19937_64 rng(19);
  const LegIkNumericParams params;
  int worst_iterations = 0;
  double worst_p = 0.0, worst_r = 0.0;
  for (const Foot f : {Foot::left, Foot::right}) {
    const LegChain leg = make_leg_chain(kidsize(), f);
    for (int i = 0; i < 2000; ++i) {
      const auto a = random_leg_angles(leg, rng);
      const Transform target = sole_in_hip(kidsize(), leg, a);
      std::array<double, 6> q{};
      for (std::size_t k = 0; k < 6; ++k) {
        q[k] = kidsize().standing_pose()[static_cast<std::size_t>(leg.q_index[k])];
      }
      const LegIkResult r = leg_ik_numeric(leg, params, target, q);
      ASSERT_FALSE(r.clamped()) << "pose " << i << " error " << r.reach_error_m;
      const Transform got = sole_in_hip(kidsize(), leg, q);
      worst_p = std::max(worst_p, (got.p - target.p).norm());
      worst_r = std::max(worst_r, angle_between(got.R, target.R));
      worst_iterations = std::max(worst_iterations, static_cast<int>(r.iterations));
      for (std::size_t k = 0; k < 6; ++k) {
        EXPECT_GE(q[k], leg.lower_rad[k]);
        EXPECT_LE(q[k], leg.upper_rad[k]);
      }
    }
  }
  EXPECT_LT(worst_p, 1e-9);
  EXPECT_LT(worst_r, 1e-9);
  EXPECT_LE(worst_iterations, params.max_iterations);
  std::printf(
      "numerical leg IK, 4000 random poses from standing: worst %.3g m, %.3g rad, %d "
      "iterations\n",
      worst_p, worst_r, worst_iterations);
}

// Warm-started as in the loop: the gait moves a foot by at most ~1 mm and 0.01 rad per cycle.
TEST(LegIkNumeric, WarmStartedNearbyTargetsTakeFewIterations) {
  std::mt19937_64 rng(5);
  const LegIkNumericParams params;
  const LegChain leg = make_leg_chain(kidsize(), Foot::right);
  int worst = 0;
  for (int i = 0; i < 500; ++i) {
    const auto a = random_leg_angles(leg, rng);
    const Transform start = sole_in_hip(kidsize(), leg, a);
    std::array<double, 6> q = a;
    Transform target = start;
    target.p += Eigen::Vector3d(0.001, -0.0007, 0.0005);
    target.R =
        Eigen::AngleAxisd(0.01, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix() * start.R;
    const LegIkResult r = leg_ik_numeric(leg, params, target, q);
    if (r.clamped()) continue;  // the nudge left the limits (a bent-out pose at its edge)
    const Transform got = sole_in_hip(kidsize(), leg, q);
    EXPECT_LT((got.p - target.p).norm(), 1e-9);
    EXPECT_LT(angle_between(got.R, target.R), 1e-9);
    worst = std::max(worst, static_cast<int>(r.iterations));
  }
  EXPECT_LE(worst, 5);
}

TEST(LegIkNumeric, OutOfReachStopsAtTheCapWithinTheLimits) {
  const LegChain leg = make_leg_chain(kidsize(), Foot::left);
  const LegIkNumericParams params;
  Transform target;
  target.p = Eigen::Vector3d(0.0, 0.0, -1.0);  // far below a 0.3 m leg
  std::array<double, 6> q{0.0, 0.0, -0.3, 0.6, -0.3, 0.0};
  const LegIkResult r = leg_ik_numeric(leg, params, target, q);
  EXPECT_TRUE(r.reach_clamped);
  EXPECT_EQ(r.iterations, params.max_iterations);
  EXPECT_GT(r.reach_error_m, 0.6);
  EXPECT_LT(r.reach_error_m, 0.75);  // the straightened leg points at the target
  for (std::size_t k = 0; k < 6; ++k) {
    EXPECT_GE(q[k], leg.lower_rad[k]);
    EXPECT_LE(q[k], leg.upper_rad[k]);
  }
}

// The same solver on the teen-size robot agrees with its analytic IK where both apply.
TEST(LegIkNumeric, AgreesWithTheAnalyticIk) {
  std::mt19937_64 rng(3);
  const LegChain chain = make_leg_chain(teensize(), Foot::left);
  const LegIkModel analytic = make_leg_ik_model(teensize(), Foot::left);
  EXPECT_LT((chain.hip_in_trunk - analytic.hip_in_trunk).norm(), 1e-12);
  for (int i = 0; i < 500; ++i) {
    const auto a = random_leg_angles(chain, rng);
    Transform target;
    leg_fk(chain, a, target);
    std::array<double, 6> qa{}, qn = a;
    for (auto& v : qn) v += 0.05;  // a nearby warm start
    ASSERT_FALSE(leg_ik(analytic, target, qa).clamped());
    ASSERT_FALSE(leg_ik_numeric(chain, LegIkNumericParams{}, target, qn).clamped());
    for (std::size_t k = 0; k < 6; ++k) EXPECT_NEAR(qn[k], qa[k], 1e-9);
  }
}

TEST(LegIkNumeric, LoopSolvesAllocateNothing) {
  const ModelLegIk ik(kidsize());
  ASSERT_TRUE(rt::allocation_counting_active());
  rt::AllocationScope scope;
  LegAngles q{};
  int failed = 0;
  for (int cycle = 0; cycle < 2000; ++cycle) {
    FootTarget t;
    const double s = 0.01 * std::sin(0.01 * cycle);
    t.p_hip_sole = {s, 0.01 + s, -0.26 + 0.5 * s};
    t.roll = s;
    for (const GaitLeg leg : {GaitLeg::left, GaitLeg::right}) failed += ik.solve(leg, t, q) ? 0 : 1;
  }
  EXPECT_EQ(scope.allocations(), 0u);
  EXPECT_EQ(scope.deallocations(), 0u);
  EXPECT_EQ(failed, 0);
  EXPECT_LE(ik.last_result(GaitLeg::left).iterations, 4);
}

}  // namespace
}  // namespace capstep::control
