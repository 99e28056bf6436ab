// The paper's step: the CoM in the support-foot frame with the model rotated about the support foot
// so the trunk matches the IMU, against a ground truth built independently from the foot up (KDL
// chain from the sole to the trunk), plus the velocity against finite differences and the support
// foot hysteresis.
#include "control/kinematics/support_frame.hpp"

#include <gtest/gtest.h>
#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/jntarray.hpp>

#include <Eigen/Geometry>
#include <fstream>
#include <random>
#include <sstream>

#include "tests/control/kinematics/kdl_reference.hpp"

namespace capstep::control {
namespace {

const std::string kUrdf = std::string(CAPSTEP_SOURCE_DIR) + "/models/teensize.urdf";
const std::string kConfig = std::string(CAPSTEP_SOURCE_DIR) + "/config/robot.yaml";

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

Eigen::Matrix3d to_eigen(const KDL::Rotation& R) {
  Eigen::Matrix3d m;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) m(r, c) = R(r, c);
  return m;
}

Eigen::Matrix3d rz(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).toRotationMatrix(); }

JointVector random_q(const RobotModel& m, std::mt19937_64& rng) {
  JointVector q(static_cast<Eigen::Index>(m.dof()));
  for (std::size_t j = 0; j < m.dof(); ++j) {
    const double lo = m.joint(j).lower_rad, hi = m.joint(j).upper_rad;
    const double mid = 0.5 * (lo + hi), half = 0.3 * (hi - lo);
    q[static_cast<Eigen::Index>(j)] = std::uniform_real_distribution<double>(mid - half, mid + half)(rng);
  }
  return q;
}

TEST(SupportFrame, RotatedTrunkComEqualsGroundTruthOfTiltedPosedRobot) {
  const RobotModel m = RobotModel::load(kUrdf, kConfig);
  test::KdlReference kdl(slurp(kUrdf), m);
  KinematicsData kin(m);
  std::mt19937_64 rng(11);
  double worst = 0.0, worst_tilt = 0.0;
  for (int trial = 0; trial < 300; ++trial) {
    const JointVector q = random_q(m, rng);
    const Foot foot = trial % 2 ? Foot::left : Foot::right;
    const std::string sole = foot == Foot::left ? "left_sole" : "right_sole";
    // Ground truth, from the foot up: the sole stands flat in the world with yaw psi0 at p0; the
    // trunk pose follows from the sole-to-trunk chain (KDL), the CoM from KDL's tree.
    KDL::Chain chain;
    ASSERT_TRUE(kdl.tree.getChain(sole, "trunk", chain));
    KDL::ChainFkSolverPos_recursive fk(chain);
    KDL::JntArray qc(chain.getNrOfJoints());
    unsigned k = 0;
    for (const auto& seg : chain.segments) {
      if (seg.getJoint().getType() != KDL::Joint::None) {
        qc(k++) = q[m.find_joint(seg.getJoint().getName())];
      }
    }
    KDL::Frame X_sole_trunk;
    ASSERT_GE(fk.JntToCart(qc, X_sole_trunk), 0);
    const double psi0 = std::uniform_real_distribution<double>(-3.0, 3.0)(rng);
    const Eigen::Vector3d p0(0.3, -1.2, 0.0);
    const Eigen::Matrix3d R_world_trunk = rz(psi0) * to_eigen(X_sole_trunk.M);
    const Eigen::Vector3d trunk_in_world = p0 + rz(psi0) * Eigen::Vector3d(X_sole_trunk.p.data);
    const KDL::Vector com_t = kdl.fk_com(q.data());
    const Eigen::Vector3d com_world = trunk_in_world + R_world_trunk * Eigen::Vector3d(com_t.data);
    const Eigen::Vector3d expected = rz(-psi0) * (com_world - p0);

    // capstep: joint angles + trunk attitude (as the IMU would report it, any heading).
    const Eigen::Matrix3d R_imu = rz(0.7) * R_world_trunk;  // heading must not matter
    forward_kinematics(m, kin, q, JointVector::Zero(q.size()));
    center_of_mass_velocity(m, kin);
    SupportFrameData sf;
    sf.support = foot;
    sf.initialised = true;
    com_in_support_frame(m, kin, R_imu, Eigen::Vector3d::Zero(), 0.001, 0.0, sf);
    worst = std::max(worst, (sf.com_in_support - expected).norm());
    // The trunk really is tilted in these poses.
    worst_tilt = std::max(worst_tilt, std::acos(std::clamp(R_world_trunk(2, 2), -1.0, 1.0)));
  }
  EXPECT_LT(worst, 1e-9);
  EXPECT_GT(worst_tilt, 0.3);
}

TEST(SupportFrame, VelocityIsTheTimeDerivative) {
  const RobotModel m = RobotModel::load(kUrdf, kConfig);
  KinematicsData kin(m);
  std::mt19937_64 rng(5);
  auto eval = [&](const JointVector& q, const JointVector& dq, const Eigen::Matrix3d& R,
                  const Eigen::Vector3d& w, Foot f) {
    SupportFrameData sf;
    sf.support = f;
    sf.initialised = true;
    forward_kinematics(m, kin, q, dq);
    center_of_mass_velocity(m, kin);
    com_in_support_frame(m, kin, R, w, 0.001, 0.0, sf);
    return sf;
  };
  for (int trial = 0; trial < 100; ++trial) {
    const JointVector q = random_q(m, rng);
    JointVector dq(q.size());
    for (Eigen::Index j = 0; j < dq.size(); ++j) dq[j] = std::uniform_real_distribution<double>(-3, 3)(rng);
    const Eigen::Vector3d w = Eigen::Vector3d::Random() * 2.0;
    const Eigen::Matrix3d R0 = Eigen::Quaterniond::UnitRandom().toRotationMatrix();
    const Foot f = trial % 2 ? Foot::left : Foot::right;
    const double h = 1e-6;
    auto R_at = [&](double t) {
      return Eigen::Matrix3d(R0 * Eigen::AngleAxisd(w.norm() * t, w.normalized()).toRotationMatrix());
    };
    const SupportFrameData s0 = eval(q, dq, R0, w, f);
    const SupportFrameData sp = eval(q + h * dq, dq, R_at(h), w, f);
    const SupportFrameData sm = eval(q - h * dq, dq, R_at(-h), w, f);
    const Eigen::Vector3d fd = (sp.com_in_support - sm.com_in_support) / (2 * h);
    EXPECT_LT((fd - s0.com_vel_in_support_raw).norm(), 1e-6) << trial;
  }
}

TEST(SupportFrame, SupportFootHysteresis) {
  const RobotModel m = RobotModel::load(kUrdf, kConfig);
  KinematicsData kin(m);
  JointVector q = standing_pose(m);
  const auto lk = static_cast<Eigen::Index>(m.joint_index("left_knee"));
  const auto rk = static_cast<Eigen::Index>(m.joint_index("right_knee"));
  SupportFrameData sf;
  auto step = [&](double left_knee, double right_knee) {
    q[lk] = left_knee;
    q[rk] = right_knee;
    forward_kinematics(m, kin, q);
    update_support_foot(m, kin, Eigen::Matrix3d::Identity(), 0.005, sf);
    const double zl = kin.X_trunk_link[static_cast<std::size_t>(m.sole_link(Foot::left))].p.z();
    const double zr = kin.X_trunk_link[static_cast<std::size_t>(m.sole_link(Foot::right))].p.z();
    return zr - zl;  // > 0: right foot higher
  };
  const double bent = 0.7;
  EXPECT_GT(step(bent, bent + 0.02), 0.0);  // right foot a little higher: left supports
  EXPECT_EQ(sf.support, Foot::left);
  EXPECT_LT(step(bent + 0.02, bent), 0.0);  // now the right is lower, but by < 5 mm
  EXPECT_GT(step(bent + 0.02, bent), -0.005);
  EXPECT_EQ(sf.support, Foot::left);
  EXPECT_FALSE(sf.switched);
  EXPECT_LT(step(bent + 0.1, bent), -0.005);  // lower by more than the hysteresis
  EXPECT_EQ(sf.support, Foot::right);
  EXPECT_TRUE(sf.switched);
  EXPECT_EQ(sf.switch_count, 1u);
  step(bent + 0.1, bent + 0.1);
  EXPECT_EQ(sf.support, Foot::right);  // equal height: keep
}

TEST(SupportFrame, VelocityFilterLagsByTau) {
  // A ramp in the raw velocity: the first-order filter's steady lag equals tau.
  const RobotModel m = RobotModel::load(kUrdf, kConfig);
  KinematicsData kin(m);
  RobotState st(m);
  st.q = standing_pose(m);
  SupportFrameData sf;
  const double dt = 0.001, tau = m.config().kinematics.com_vel_filter_tau_s;
  const auto lk = static_cast<Eigen::Index>(m.joint_index("left_hip_pitch"));
  const auto rk = static_cast<Eigen::Index>(m.joint_index("right_hip_pitch"));
  for (int i = 0; i < 200; ++i) {
    st.dq[lk] = st.dq[rk] = 0.001 * i;  // rate ramps at 1 rad/s^2
    update_proprioception(m, st, dt, kin, sf);
  }
  const double slope = (sf.com_vel_in_support_raw.x()) / (200 * dt - dt);
  const double lag = (sf.com_vel_in_support_raw.x() - sf.com_vel_in_support.x()) / slope;
  EXPECT_NEAR(lag, tau, 0.1 * tau);
}

}  // namespace
}  // namespace capstep::control
