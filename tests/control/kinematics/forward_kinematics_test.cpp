// Forward kinematics, CoM and CoM velocity against orocos-kdl on random configurations of the
// shipped URDF.
#include "control/kinematics/forward_kinematics.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <random>
#include <sstream>

#include "tests/control/kinematics/kdl_reference.hpp"
#include "tests/models/kidsize_paths.hpp"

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
    std::uniform_real_distribution<double> u(m.joint(j).lower_rad - margin,
                                             m.joint(j).upper_rad + margin);
    q[static_cast<Eigen::Index>(j)] = u(rng);
  }
  return q;
}

struct WorstErrors {
  double p = 0.0, R = 0.0, com = 0.0, com_vel = 0.0, omega = 0.0, v = 0.0;
};

// FK of every link, link velocities, CoM and CoM velocity of `m` against KDL on the same URDF text.
WorstErrors compare_with_kdl(const RobotModel& m, const std::string& urdf_xml, int trials,
                             std::uint64_t seed) {
  test::KdlReference kdl(urdf_xml, m);
  EXPECT_EQ(kdl.items.size(), m.link_count());
  EXPECT_NEAR(kdl.total_mass, m.total_mass(), 1e-12);
  std::vector<std::size_t> kdl_index(m.link_count());
  for (std::size_t i = 0; i < m.link_count(); ++i) {
    const int k = kdl.index_of(m.link(i).name);
    EXPECT_GE(k, 0) << m.link(i).name;
    kdl_index[i] = static_cast<std::size_t>(std::max(k, 0));
  }
  KinematicsData d(m);
  std::mt19937_64 rng(seed);
  WorstErrors e;
  for (int trial = 0; trial < trials; ++trial) {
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
      const KDL::Frame& f = kdl.frames[kdl_index[i]];
      const KDL::FrameVel& fv = kdl.frame_vels[kdl_index[i]];
      const Transform X = d.X_trunk_link[i];
      const Eigen::Vector3d w = d.omega_link_in_trunk[i], v = d.v_link_in_trunk[i];
      for (int r = 0; r < 3; ++r) {
        e.p = std::max(e.p, std::abs(X.p[r] - f.p(r)));
        for (int c = 0; c < 3; ++c) e.R = std::max(e.R, std::abs(X.R(r, c) - f.M(r, c)));
        e.omega = std::max(e.omega, std::abs(w[r] - fv.M.w(r)));
        e.v = std::max(e.v, std::abs(v[r] - fv.p.v(r)));
      }
    }
    for (int r = 0; r < 3; ++r) {
      e.com = std::max(e.com, std::abs(d.com_in_trunk[r] - kcom(r)));
      e.com = std::max(e.com, std::abs(d.com_in_trunk[r] - kcom2(r)));
      e.com = std::max(e.com, std::abs(d.com_in_trunk[r] - kcom3(r)));
      e.com_vel = std::max(e.com_vel, std::abs(d.com_vel_in_trunk[r] - kvel(r)));
    }
    // The position-only overload and center_of_mass agree with the velocity pass.
    KinematicsData d2(m);
    forward_kinematics(m, d2, q);
    const Eigen::Vector3d c2 = center_of_mass(m, d2);
    e.com = std::max(e.com, (c2 - d.com_in_trunk).cwiseAbs().maxCoeff());
    for (std::size_t i = 0; i < m.link_count(); ++i) {
      e.p = std::max(e.p, (d2.X_trunk_link[i].p - d.X_trunk_link[i].p).cwiseAbs().maxCoeff());
    }
  }
  return e;
}

void expect_all_below(const WorstErrors& e, double tol) {
  EXPECT_LT(e.p, tol);
  EXPECT_LT(e.R, tol);
  EXPECT_LT(e.com, tol);
  EXPECT_LT(e.com_vel, tol);
  EXPECT_LT(e.omega, tol);
  EXPECT_LT(e.v, tol);
}

TEST(ForwardKinematics, MatchesKdlOn1000RandomConfigurations) {
  const RobotModel m = RobotModel::load(kUrdf, kConfig);
  const WorstErrors e = compare_with_kdl(m, slurp(kUrdf), 1000, 42);
  expect_all_below(e, 1e-9);
  RecordProperty("worst_link_position_error_m", std::to_string(e.p));
  RecordProperty("worst_com_error_m", std::to_string(e.com));
}

// The shipped robot only has joints about +x/+y/+z with unrotated origins; this variant has a
// rotated revolute origin, a skew axis, negative axes and a rotated fixed joint (the general and
// the swapped-column steps of the pass).
TEST(ForwardKinematics, GeneralJointsMatchKdl) {
  std::string urdf = slurp(kUrdf);
  const auto joint = [&](const std::string& name, const std::string& from, const std::string& to) {
    const auto at = urdf.find("<joint name=\"" + name + "\"");
    ASSERT_NE(at, std::string::npos) << name;
    const auto pos = urdf.find(from, at);
    ASSERT_NE(pos, std::string::npos) << name << ": " << from;
    urdf.replace(pos, from.size(), to);
  };
  joint("left_shoulder_pitch", "rpy=\"0 0 0\"", "rpy=\"0.3 -0.2 0.5\"");
  joint("left_elbow", "<axis xyz=\"0 1 0\"/>", "<axis xyz=\"0 -1 0\"/>");
  joint("right_elbow", "<axis xyz=\"0 1 0\"/>", "<axis xyz=\"0.6 0.8 0\"/>");
  joint("imu_joint", "rpy=\"0 0 0\"", "rpy=\"0.1 0.2 0.3\"");
  joint("neck_yaw", "<axis xyz=\"0 0 1\"/>", "<axis xyz=\"0 0 -1\"/>");
  const RobotModel m = RobotModel::from_strings(urdf, slurp(kConfig), "general.urdf", "robot.yaml");
  const WorstErrors e = compare_with_kdl(m, urdf, 200, 3);
  expect_all_below(e, 1e-9);
}

// The second robot (tests/models): offset hip axes, continuous joints, a base_link root, a rotated
// IMU frame, mesh feet.
TEST(ForwardKinematics, KidsizeRobotMatchesKdl) {
  const RobotModel m = RobotModel::load(capstep::test::kKidsizeUrdf, capstep::test::kKidsizeRobotYaml);
  const WorstErrors e = compare_with_kdl(m, slurp(capstep::test::kKidsizeUrdf), 1000, 19);
  expect_all_below(e, 1e-9);
  RecordProperty("worst_com_error_m", std::to_string(e.com));
  std::printf("kidsize vs KDL, 1000 configurations: worst CoM error %.3g m, link position %.3g m\n",
              e.com, e.p);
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
