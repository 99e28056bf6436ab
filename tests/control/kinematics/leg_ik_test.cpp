// Leg IK: FK(IK(pose)) round trips inside the workspace, clamping is reported outside it.
#include "control/kinematics/leg_ik.hpp"

#include <gtest/gtest.h>

#include <random>

#include "control/kinematics/forward_kinematics.hpp"

namespace capstep::control {
namespace {

const std::string kUrdf = std::string(CAPSTEP_SOURCE_DIR) + "/models/teensize.urdf";
const std::string kConfig = std::string(CAPSTEP_SOURCE_DIR) + "/config/robot.yaml";

class LegIkTest : public ::testing::Test {
 protected:
  RobotModel m = RobotModel::load(kUrdf, kConfig);
  KinematicsData d{m};

  Transform sole_in_trunk(const JointVector& q, Foot f) {
    forward_kinematics(m, d, q);
    return d.X_trunk_link[static_cast<std::size_t>(m.sole_link(f))];
  }
};

TEST_F(LegIkTest, Geometry) {
  const LegIkModel leg = make_leg_ik_model(m, Foot::left);
  EXPECT_NEAR(leg.thigh_m, 0.28, 1e-12);
  EXPECT_NEAR(leg.shank_m, 0.28, 1e-12);
  EXPECT_NEAR(leg.ankle_height_m, 0.045, 1e-12);
  EXPECT_TRUE(leg.hip_in_trunk.isApprox(Eigen::Vector3d(0, 0.08, -0.06), 1e-12));
  EXPECT_NEAR(make_leg_ik_model(m, Foot::right).hip_in_trunk.y(), -0.08, 1e-12);
}

TEST_F(LegIkTest, RoundTripInsideWorkspace) {
  std::mt19937_64 rng(3);
  double worst_p = 0.0, worst_R = 0.0, worst_q = 0.0;
  int n = 0;
  for (Foot f : {Foot::left, Foot::right}) {
    const LegIkModel leg = make_leg_ik_model(m, f);
    for (int trial = 0; trial < 2000; ++trial) {
      // Random leg angles strictly inside the limits (knee away from straight), FK -> pose.
      JointVector q = JointVector::Zero(static_cast<Eigen::Index>(m.dof()));
      for (std::size_t i = 0; i < 6; ++i) {
        const double lo = leg.lower_rad[i] + 0.02, hi = leg.upper_rad[i] - 0.02;
        double l2 = lo, h2 = hi;
        if (i == 1 || i == 5) { l2 = std::max(lo, -0.45); h2 = std::min(hi, 0.45); }
        if (i == 2) { l2 = -1.4; h2 = 0.5; }  // keep the hip above the ankle in the foot frame
        if (i == 3) { l2 = 0.05; h2 = 2.2; }
        if (i == 4) { l2 = -0.9; h2 = 0.8; }
        q[leg.q_index[i]] = std::uniform_real_distribution<double>(l2, h2)(rng);
      }
      // The workspace of the unique branch: the hip lies above the ankle seen from the foot's
      // pitch frame (|angle of the hip-ankle line from the foot's z| < pi/2).
      const double a = leg.thigh_m, b = leg.shank_m, k = q[leg.q_index[3]];
      if (std::abs(std::atan2(a * std::sin(k), a * std::cos(k) + b) + q[leg.q_index[4]]) > 1.4) continue;
      const Transform target = sole_in_trunk(q, f);
      JointVector q_ik = JointVector::Zero(q.size());
      const LegIkResult r = leg_ik_in_trunk(leg, target, q_ik);
      const Transform got = sole_in_trunk(q_ik, f);
      const double ep = (got.p - target.p).norm();
      const double eR = (got.R - target.R).cwiseAbs().maxCoeff();
      EXPECT_FALSE(r.clamped()) << "reach " << r.reach_clamped << " mask " << int(r.clamped_joints) << " q " << q.segment(leg.q_index[0], 6).transpose() << " ik " << q_ik.segment(leg.q_index[0], 6).transpose();
      if (r.clamped()) continue;
      ++n;
      for (int i : leg.q_index) worst_q = std::max(worst_q, std::abs(q_ik[i] - q[i]));
      worst_p = std::max(worst_p, ep);
      worst_R = std::max(worst_R, eR);
    }
  }
  EXPECT_GT(n, 3000);
  EXPECT_LT(worst_q, 1e-8);  // the solution is unique on this branch: the same angles come back
  EXPECT_LT(worst_p, 1e-9);
  EXPECT_LT(worst_R, 1e-9);
}

TEST_F(LegIkTest, StandingPoseRoundTrip) {
  const JointVector q = standing_pose(m);
  for (Foot f : {Foot::left, Foot::right}) {
    const LegIkModel leg = make_leg_ik_model(m, f);
    JointVector q_ik = JointVector::Zero(q.size());
    const LegIkResult r = leg_ik_in_trunk(leg, sole_in_trunk(q, f), q_ik);
    EXPECT_FALSE(r.clamped());
    for (int i : leg.q_index) EXPECT_NEAR(q_ik[i], q[i], 1e-9);
  }
}

TEST_F(LegIkTest, OutOfReachIsClampedAndReported) {
  const LegIkModel leg = make_leg_ik_model(m, Foot::left);
  Transform X;  // sole 1 m below the hip: beyond the straight leg
  X.p = Eigen::Vector3d(0.1, 0.02, -1.0);
  std::array<double, 6> a{};
  const LegIkResult r = leg_ik(leg, X, a);
  EXPECT_TRUE(r.reach_clamped);
  EXPECT_TRUE(r.clamped());
  EXPECT_NEAR(a[3], 0.0, 1e-12);  // straight knee
  const Eigen::Vector3d ankle = X.p + Eigen::Vector3d(0, 0, leg.ankle_height_m);
  EXPECT_NEAR(r.reach_error_m, ankle.norm() - leg.reach_max_m, 1e-12);
  // The achieved ankle lies on the ray from the hip to the target.
  JointVector q = JointVector::Zero(static_cast<Eigen::Index>(m.dof()));
  for (std::size_t i = 0; i < 6; ++i) q[leg.q_index[i]] = a[i];
  Transform got = sole_in_trunk(q, Foot::left);
  const Eigen::Vector3d got_ankle = got.p - leg.hip_in_trunk + got.R.col(2) * leg.ankle_height_m;
  EXPECT_LT((got_ankle.normalized() - ankle.normalized()).norm(), 1e-9);
  EXPECT_NEAR(got_ankle.norm(), leg.reach_max_m, 1e-9);
  EXPECT_LT((got.R - X.R).cwiseAbs().maxCoeff(), 1e-9);  // orientation kept
}

TEST_F(LegIkTest, TooCloseIsClamped) {
  const LegIkModel leg = make_leg_ik_model(m, Foot::left);
  Transform X;
  X.p = Eigen::Vector3d(0.0, 0.0, -0.1);
  std::array<double, 6> a{};
  const LegIkResult r = leg_ik(leg, X, a);
  EXPECT_TRUE(r.reach_clamped);
  EXPECT_NEAR(a[3], leg.upper_rad[3], 1e-9);
}

TEST_F(LegIkTest, JointLimitsAreClampedAndReported) {
  const LegIkModel leg = make_leg_ik_model(m, Foot::left);
  Transform X;
  X.p = Eigen::Vector3d(0.0, 0.0, -0.5);
  X.R = Eigen::AngleAxisd(1.5, Eigen::Vector3d::UnitZ()).toRotationMatrix();  // yaw beyond 0.8
  std::array<double, 6> a{};
  const LegIkResult r = leg_ik(leg, X, a);
  EXPECT_FALSE(r.reach_clamped);
  EXPECT_TRUE(r.limits_clamped);
  EXPECT_TRUE(r.clamped_joints & 1u);
  EXPECT_DOUBLE_EQ(a[0], leg.upper_rad[0]);
}

}  // namespace
}  // namespace capstep::control
