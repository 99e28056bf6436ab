// Forward kinematics, CoM and CoM velocity against orocos-kdl on random configurations of the
// shipped URDF.
#include "control/kinematics/forward_kinematics.hpp"

#include <gtest/gtest.h>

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

JointVector random_q(const RobotModel& m, std::mt19937_64& rng, double margin) {
  JointVector q(static_cast<Eigen::Index>(m.dof()));
  for (std::size_t j = 0; j < m.dof(); ++j) {
    std::uniform_real_distribution<double> u(m.joint(j).lower_rad - margin, m.joint(j).upper_rad + margin);
    q[static_cast<Eigen::Index>(j)] = u(rng);
  }
  return q;
}

TEST(ForwardKinematics, MatchesKdlOn1000RandomConfigurations) {
  const RobotModel m = RobotModel::load(kUrdf, kConfig);
  test::KdlReference kdl(slurp(kUrdf), m);
  ASSERT_EQ(kdl.items.size(), m.link_count());
  EXPECT_NEAR(kdl.total_mass, m.total_mass(), 1e-12);
  std::vector<int> kdl_index(m.link_count());
  for (std::size_t i = 0; i < m.link_count(); ++i) {
    kdl_index[i] = kdl.index_of(m.link(i).name);
    ASSERT_GE(kdl_index[i], 0) << m.link(i).name;
  }
  KinematicsData d(m);
  std::mt19937_64 rng(42);
  double worst_p = 0.0, worst_R = 0.0, worst_com = 0.0, worst_vel = 0.0;
  for (int trial = 0; trial < 1000; ++trial) {
    const JointVector q = random_q(m, rng, 0.5);  // a little beyond the limits too
    JointVector dq(q.size());
    std::uniform_real_distribution<double> u(-5.0, 5.0);
    for (Eigen::Index j = 0; j < dq.size(); ++j) dq[j] = u(rng);

    forward_kinematics(m, d, q, dq);
    center_of_mass_velocity(m, d);
    KDL::Vector kcom, kvel;
    kdl.fk_com_vel(q.data(), dq.data(), kcom, kvel);
    const KDL::Vector kcom2 = kdl.fk_com(q.data());
    KDL::JntArray q_kdl(kdl.tree.getNrOfJoints());
    kdl.to_kdl_order(q.data(), q_kdl);
    const KDL::Vector kcom3 = kdl.fk_com_tree_recursive(q_kdl);
    for (std::size_t i = 0; i < m.link_count(); ++i) {
      const KDL::Frame& f = kdl.frames[static_cast<std::size_t>(kdl_index[i])];
      const Transform& X = d.X_trunk_link[i];
      for (int r = 0; r < 3; ++r) {
        worst_p = std::max(worst_p, std::abs(X.p[r] - f.p(r)));
        for (int c = 0; c < 3; ++c) worst_R = std::max(worst_R, std::abs(X.R(r, c) - f.M(r, c)));
      }
    }
    for (int r = 0; r < 3; ++r) {
      worst_com = std::max(worst_com, std::abs(d.com_in_trunk[r] - kcom(r)));
      worst_com = std::max(worst_com, std::abs(d.com_in_trunk[r] - kcom2(r)));
      worst_com = std::max(worst_com, std::abs(d.com_in_trunk[r] - kcom3(r)));
      worst_vel = std::max(worst_vel, std::abs(d.com_vel_in_trunk[r] - kvel(r)));
    }
    // The position-only overload and center_of_mass agree with the velocity pass.
    KinematicsData d2(m);
    forward_kinematics(m, d2, q);
    const Eigen::Vector3d c2 = center_of_mass(m, d2);
    worst_com = std::max(worst_com, (c2 - d.com_in_trunk).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst_p, 1e-9);
  EXPECT_LT(worst_R, 1e-9);
  EXPECT_LT(worst_com, 1e-9);
  EXPECT_LT(worst_vel, 1e-9);
  RecordProperty("worst_link_position_error_m", std::to_string(worst_p));
  RecordProperty("worst_com_error_m", std::to_string(worst_com));
}

TEST(ForwardKinematics, ComVelocityMatchesFiniteDifference) {
  const RobotModel m = RobotModel::load(kUrdf, kConfig);
  KinematicsData d(m), dp(m), dm(m);
  std::mt19937_64 rng(7);
  for (int trial = 0; trial < 50; ++trial) {
    const JointVector q = random_q(m, rng, 0.0);
    JointVector dq = random_q(m, rng, 0.0);
    const double h = 1e-6;
    forward_kinematics(m, d, q, dq);
    center_of_mass_velocity(m, d);
    forward_kinematics(m, dp, (q + h * dq).eval());
    forward_kinematics(m, dm, (q - h * dq).eval());
    const Eigen::Vector3d fd = (center_of_mass(m, dp) - center_of_mass(m, dm)) / (2 * h);
    EXPECT_LT((fd - d.com_vel_in_trunk).norm(), 1e-7);
  }
}

}  // namespace
}  // namespace capstep::control
