// Gravity and inertial feed-forward torques against closed-form statics, against the gradient of
// the potential energy with the support sole held fixed (finite differences, every joint), and
// against orocos-kdl's recursive Newton-Euler solver on the fixed-trunk tree.
#include "control/actuation/gravity_torque.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <fstream>
#include <kdl/treeidsolver_recursive_newton_euler.hpp>
#include <numbers>
#include <random>
#include <sstream>

#include "tests/control/kinematics/kdl_reference.hpp"

namespace capstep::control {
namespace {

const std::string kUrdf = std::string(CAPSTEP_SOURCE_DIR) + "/models/teensize.urdf";
const std::string kConfig = std::string(CAPSTEP_SOURCE_DIR) + "/config/robot.yaml";
constexpr double kG = 9.81;

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

const RobotModel& robot() {
  static const RobotModel m = RobotModel::load(kUrdf, kConfig);
  return m;
}

// The shipped URDF with a rotated revolute origin, a skew axis and negative axes (as in the
// forward-kinematics tests), so the formulas are not only exercised on axis-aligned joints.
std::string general_urdf() {
  std::string urdf = slurp(kUrdf);
  const auto joint = [&](const std::string& name, const std::string& from, const std::string& to) {
    const auto at = urdf.find("<joint name=\"" + name + "\"");
    const auto pos = urdf.find(from, at);
    if (at == std::string::npos || pos == std::string::npos) throw std::runtime_error(name);
    urdf.replace(pos, from.size(), to);
  };
  joint("left_shoulder_pitch", "rpy=\"0 0 0\"", "rpy=\"0.3 -0.2 0.5\"");
  joint("left_knee", "rpy=\"0 0 0\"", "rpy=\"0.05 0.1 -0.08\"");
  joint("left_elbow", "<axis xyz=\"0 1 0\"/>", "<axis xyz=\"0 -1 0\"/>");
  joint("right_elbow", "<axis xyz=\"0 1 0\"/>", "<axis xyz=\"0.6 0.8 0\"/>");
  joint("right_hip_roll", "<axis xyz=\"1 0 0\"/>", "<axis xyz=\"0.96 0 0.28\"/>");
  joint("neck_yaw", "<axis xyz=\"0 0 1\"/>", "<axis xyz=\"0 0 -1\"/>");
  return urdf;
}

JointVector random_q(const RobotModel& m, std::mt19937_64& rng) {
  JointVector q(static_cast<Eigen::Index>(m.dof()));
  for (std::size_t j = 0; j < m.dof(); ++j) {
    std::uniform_real_distribution<double> u(m.joint(j).lower_rad, m.joint(j).upper_rad);
    q[static_cast<Eigen::Index>(j)] = u(rng);
  }
  return q;
}

Eigen::Vector3d random_gravity(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::Vector3d g(n(rng), n(rng), n(rng) - 2.0);  // mostly down, any tilt
  return kG * g.normalized();
}

int q_of(const RobotModel& m, const char* joint) { return static_cast<int>(m.joint_index(joint)); }

// (a) The left arm held straight out forward (shoulder pitch -90 deg, trunk upright): the shoulder
// carries sum m_i g d_i with d_i the distance of link i's CoM from the shoulder axis along the arm,
// taken from the URDF's joint origins and link CoMs at the zero pose (no forward kinematics).
TEST(GravityTorque, ArmHeldStraightOutCarriesSumOfMassTimesLever) {
  const RobotModel& m = robot();
  const FeedForwardModel ff(m);
  KinematicsData kin(m);
  FeedForwardData d;
  JointVector q = JointVector::Zero(static_cast<Eigen::Index>(m.dof()));
  const int shoulder = q_of(m, "left_shoulder_pitch");
  const int elbow = q_of(m, "left_elbow");
  q[shoulder] = -std::numbers::pi / 2.0;
  forward_kinematics(m, kin, q);

  // Zero pose: the arm hangs along -z; d_i = -(z of the CoM relative to the shoulder pitch axis).
  double tau_shoulder = 0.0, tau_elbow = 0.0;
  double z_link = 0.0;  // origin of the current arm link below the shoulder, m (zero pose)
  double z_elbow = 0.0;
  for (const char* name : {"left_shoulder_link", "left_upper_arm", "left_forearm"}) {
    const Link& link = m.link(m.link_index(name));
    const Joint& j = m.joint(static_cast<std::size_t>(link.parent_joint));
    if (std::string(name) != "left_shoulder_link") z_link += j.X_parent_child_zero.p.z();
    ASSERT_TRUE(j.X_parent_child_zero.R.isIdentity(0.0));
    if (std::string(name) == "left_forearm") z_elbow = z_link;
    const double d_shoulder = -(z_link + link.com_in_link.z());
    tau_shoulder += link.mass * kG * d_shoulder;
    if (std::string(name) == "left_forearm") {
      tau_elbow += link.mass * kG * -(link.com_in_link.z() + z_link - z_elbow);
    }
  }
  ASSERT_GT(tau_shoulder, 0.5);  // the arm is heavy enough for the check to mean something
  for (const double share : {0.0, 0.4, 1.0}) {
    gravity_torque(ff, kin, Eigen::Vector3d(0, 0, -kG), share, d);
    // Gravity's moment about +y on an arm pointing along +x is +m g d: the servo holds -m g d.
    EXPECT_NEAR(d.tau_gravity_nm[static_cast<std::size_t>(shoulder)], -tau_shoulder, 1e-12);
    EXPECT_NEAR(d.tau_gravity_nm[static_cast<std::size_t>(elbow)], -tau_elbow, 1e-12);
  }
  // Hanging straight down the arm carries nothing about the pitch axis.
  q[shoulder] = 0.0;
  forward_kinematics(m, kin, q);
  gravity_torque(ff, kin, Eigen::Vector3d(0, 0, -kG), 1.0, d);
  EXPECT_NEAR(d.tau_gravity_nm[static_cast<std::size_t>(shoulder)], 0.0, 1e-12);
}

// (b) Standing on one leg in the standing pose, trunk upright or tilted: the support ankle pitch
// and roll carry the whole body's weight M g at the CoM's lever about the ankle axis, less the
// part of the foot below the joint (which rests on the ground).
TEST(GravityTorque, SupportAnkleCarriesTotalWeightAtTheComLever) {
  const RobotModel& m = robot();
  const FeedForwardModel ff(m);
  KinematicsData kin(m);
  FeedForwardData d;
  std::mt19937_64 rng(5);
  for (int trial = 0; trial < 20; ++trial) {
    JointVector q = standing_pose(m);
    if (trial > 0) {
      const JointVector r = random_q(m, rng);
      q = 0.7 * q + 0.3 * r;
    }
    forward_kinematics(m, kin, q);
    const Eigen::Vector3d com = center_of_mass(m, kin);
    const Eigen::Vector3d g = trial == 0 ? Eigen::Vector3d(0, 0, -kG) : random_gravity(rng);
    for (const Foot foot : {Foot::left, Foot::right}) {
      gravity_torque(ff, kin, g, foot == Foot::left ? 1.0 : 0.0, d);
      const auto& leg = m.leg_joints(foot);
      for (const int j : {leg[4], leg[5]}) {  // ankle pitch, ankle roll
        const Joint& joint = m.joint(static_cast<std::size_t>(j));
        const Transform X = kin.X_trunk_link[static_cast<std::size_t>(joint.child_link)];
        const Eigen::Vector3d a = X.R * joint.axis_in_child;
        // Whole-body weight at the CoM, minus the links below the joint (they rest on the sole).
        double m_below = 0.0;
        Eigen::Vector3d h_below = Eigen::Vector3d::Zero();
        for (std::size_t l = 0; l < m.link_count(); ++l) {
          bool below = false;
          for (int k = static_cast<int>(l); k > 0; k = m.link(static_cast<std::size_t>(k)).parent) {
            below = below || k == joint.child_link;
          }
          if (!below) continue;
          const Transform Xl = kin.X_trunk_link[l];
          m_below += m.link(l).mass;
          h_below += m.link(l).mass * (Xl.p + Xl.R * m.link(l).com_in_link);
        }
        const double expected = a.dot((com - X.p).cross(m.total_mass() * g)) -
                                a.dot((h_below - m_below * X.p).cross(g));
        EXPECT_NEAR(d.tau_gravity_nm[static_cast<std::size_t>(j)], expected, 1e-10)
            << joint.name << " trial " << trial;
        if (trial == 0 && j == leg[4]) {
          // Upright in the standing pose the pitch lever is the CoM's x ahead of the ankle.
          const double m_rest = m.total_mass() - m_below;
          const double x_rest = (m.total_mass() * com.x() - h_below.x()) / m_rest;
          EXPECT_NEAR(d.tau_gravity_nm[static_cast<std::size_t>(j)],
                      m_rest * kG * (x_rest - X.p.x()), 1e-10);
          EXPECT_GT(std::abs(x_rest - X.p.x()), 1e-3);  // a lever, not a coincidental zero
        }
      }
    }
  }
}

// V(q) = -sum m_l g . c_l with sole F fixed in the world: the CoM and gravity in sole F's frame.
double potential(const RobotModel& m, KinematicsData& kin, const JointVector& q,
                 const Eigen::Vector3d& g_in_sole, Foot foot) {
  forward_kinematics(m, kin, q);
  const Eigen::Vector3d com = center_of_mass(m, kin);
  const Transform X = kin.X_trunk_link[static_cast<std::size_t>(m.sole_link(foot))];
  const Eigen::Vector3d com_in_sole = X.R.transpose() * (com - X.p);
  return -m.total_mass() * g_in_sole.dot(com_in_sole);
}

// (c) tau_j = dV/dq_j with the support sole fixed, for every joint, on random configurations and
// gravity directions, both feet; on the shipped URDF and the general-joint variant (e).
void expect_gradient_of_potential(const RobotModel& m, std::uint64_t seed, int trials) {
  const FeedForwardModel ff(m);
  KinematicsData kin(m);
  FeedForwardData d;
  std::mt19937_64 rng(seed);
  double worst = 0.0;
  for (int trial = 0; trial < trials; ++trial) {
    const JointVector q = random_q(m, rng);
    const Eigen::Vector3d g = random_gravity(rng);
    for (const Foot foot : {Foot::left, Foot::right}) {
      forward_kinematics(m, kin, q);
      gravity_torque(ff, kin, g, foot == Foot::left ? 1.0 : 0.0, d);
      const Transform X = kin.X_trunk_link[static_cast<std::size_t>(m.sole_link(foot))];
      const Eigen::Vector3d g_in_sole = X.R.transpose() * g;
      double scale = 1.0;
      for (std::size_t j = 0; j < m.dof(); ++j)
        scale = std::max(scale, std::abs(d.tau_gravity_nm[j]));
      for (std::size_t j = 0; j < m.dof(); ++j) {
        const double h = 1e-5;
        JointVector qp = q, qm = q;
        qp[static_cast<Eigen::Index>(j)] += h;
        qm[static_cast<Eigen::Index>(j)] -= h;
        const double fd =
            (potential(m, kin, qp, g_in_sole, foot) - potential(m, kin, qm, g_in_sole, foot)) /
            (2.0 * h);
        const double err = std::abs(d.tau_gravity_nm[j] - fd) / scale;
        worst = std::max(worst, err);
        EXPECT_LT(err, 1e-6) << m.joint(j).name << " trial " << trial << " foot "
                             << static_cast<int>(foot) << ": " << d.tau_gravity_nm[j] << " vs "
                             << fd;
      }
    }
  }
  ::testing::Test::RecordProperty("worst_relative_error", std::to_string(worst));
}

TEST(GravityTorque, EqualsGradientOfPotentialWithSupportSoleFixed) {
  expect_gradient_of_potential(robot(), 17, 100);
}

TEST(GravityTorque, EqualsGradientOfPotentialOnGeneralJointVariant) {
  const RobotModel m =
      RobotModel::from_strings(general_urdf(), slurp(kConfig), "general.urdf", "robot.yaml");
  expect_gradient_of_potential(m, 23, 40);
}

// (d) Double support is the share-weighted sum of the two single-support solutions; arms and head
// do not depend on the share; the share is clamped to [0, 1].
TEST(GravityTorque, DoubleSupportIsShareWeightedSumOfSingleSupports) {
  const RobotModel& m = robot();
  const FeedForwardModel ff(m);
  KinematicsData kin(m);
  FeedForwardData d;
  std::mt19937_64 rng(9);
  for (int trial = 0; trial < 20; ++trial) {
    forward_kinematics(m, kin, random_q(m, rng));
    const Eigen::Vector3d g = random_gravity(rng);
    gravity_torque(ff, kin, g, 1.0, d);
    const auto left = d.tau_gravity_nm;
    gravity_torque(ff, kin, g, 0.0, d);
    const auto right = d.tau_gravity_nm;
    const double share = std::uniform_real_distribution<double>(0.0, 1.0)(rng);
    gravity_torque(ff, kin, g, share, d);
    bool legs_differ = false;
    for (std::size_t j = 0; j < m.dof(); ++j) {
      EXPECT_NEAR(d.tau_gravity_nm[j], share * left[j] + (1.0 - share) * right[j], 1e-12);
      const bool leg = ff.on_support_path[0][j] || ff.on_support_path[1][j];
      if (!leg) {
        EXPECT_NEAR(left[j], right[j], 1e-12) << m.joint(j).name;
      }
      legs_differ = legs_differ || (leg && std::abs(left[j] - right[j]) > 1e-3);
    }
    EXPECT_TRUE(legs_differ);
    gravity_torque(ff, kin, g, 1.7, d);
    for (std::size_t j = 0; j < m.dof(); ++j) EXPECT_EQ(d.tau_gravity_nm[j], left[j]);
    gravity_torque(ff, kin, g, -0.2, d);
    for (std::size_t j = 0; j < m.dof(); ++j) EXPECT_EQ(d.tau_gravity_nm[j], right[j]);
  }
}

TEST(GravityTorque, SupportPathsAreTheLegJoints) {
  const RobotModel& m = robot();
  const FeedForwardModel ff(m);
  for (const Foot f : {Foot::left, Foot::right}) {
    int count = 0;
    for (std::size_t j = 0; j < m.dof(); ++j)
      count += ff.on_support_path[static_cast<std::size_t>(f)][j];
    EXPECT_EQ(count, 6);
    for (const int j : m.leg_joints(f)) {
      EXPECT_TRUE(ff.on_support_path[static_cast<std::size_t>(f)][static_cast<std::size_t>(j)]);
    }
  }
  EXPECT_NEAR(ff.subtree_mass[0], m.total_mass(), 1e-12);
}

// KDL's tree RNE with the trunk as the fixed root: the inverse dynamics of the whole tree.
struct KdlDynamics {
  explicit KdlDynamics(const RobotModel& m, const std::string& urdf, KDL::Vector gravity)
      : ref(urdf, m), solver(ref.tree, gravity) {}
  std::array<double, kMaxDof> torques(const RobotModel& m, const JointVector& q,
                                      const JointVector& dq, const JointVector& qdd) {
    const unsigned n = ref.tree.getNrOfJoints();
    KDL::JntArray kq(n), kdq(n), kqdd(n), tau(n);
    ref.to_kdl_order(q.data(), kq);
    ref.to_kdl_order(dq.data(), kdq);
    ref.to_kdl_order(qdd.data(), kqdd);
    if (solver.CartToJnt(kq, kdq, kqdd, KDL::WrenchMap(), tau) < 0) throw std::runtime_error("kdl");
    std::array<double, kMaxDof> out{};
    for (std::size_t j = 0; j < m.dof(); ++j) out[j] = tau(ref.kdl_q_nr[j]);
    return out;
  }
  test::KdlReference ref;
  KDL::TreeIdSolver_RNE solver;
};

JointVector random_vector(const RobotModel& m, std::mt19937_64& rng, double amplitude) {
  JointVector v(static_cast<Eigen::Index>(m.dof()));
  std::uniform_real_distribution<double> u(-amplitude, amplitude);
  for (Eigen::Index j = 0; j < v.size(); ++j) v[j] = u(rng);
  return v;
}

TEST(InertialTorque, FixedTrunkInverseDynamicsMatchesKdl) {
  for (const bool general : {false, true}) {
    const std::string urdf = general ? general_urdf() : slurp(kUrdf);
    const RobotModel m = RobotModel::from_strings(urdf, slurp(kConfig), "t.urdf", "robot.yaml");
    const FeedForwardModel ff(m);
    KinematicsData kin(m);
    FeedForwardData d;
    KdlDynamics kdl(m, urdf, KDL::Vector::Zero());
    std::mt19937_64 rng(31);
    double worst = 0.0, largest = 0.0;
    for (int trial = 0; trial < 200; ++trial) {
      const JointVector q = random_q(m, rng);
      const JointVector dq = random_vector(m, rng, 5.0);
      const JointVector qdd = random_vector(m, rng, 50.0);
      forward_kinematics(m, kin, q);
      fixed_trunk_inverse_dynamics(ff, kin, dq.data(), qdd.data(), d);
      const auto ref = kdl.torques(m, q, dq, qdd);
      for (std::size_t j = 0; j < m.dof(); ++j) {
        worst = std::max(worst, std::abs(d.tau_inertial_nm[j] - ref[j]));
        largest = std::max(largest, std::abs(ref[j]));
      }
    }
    EXPECT_LT(worst, 1e-9) << "general " << general;
    EXPECT_GT(largest, 1.0);  // the motion is violent enough for the comparison to mean something
  }
}

// Joints off the support path carry their distal subtree; KDL's fixed-trunk RNE with gravity and
// no motion gives exactly that.
TEST(GravityTorque, NonSupportJointsMatchKdlFixedTrunkGravity) {
  const RobotModel& m = robot();
  const FeedForwardModel ff(m);
  KinematicsData kin(m);
  FeedForwardData d;
  std::mt19937_64 rng(41);
  const Eigen::Vector3d g(1.2, -0.7, -9.7);
  KdlDynamics kdl(m, slurp(kUrdf), KDL::Vector(g.x(), g.y(), g.z()));
  const JointVector zero = JointVector::Zero(static_cast<Eigen::Index>(m.dof()));
  for (int trial = 0; trial < 50; ++trial) {
    const JointVector q = random_q(m, rng);
    forward_kinematics(m, kin, q);
    const auto ref = kdl.torques(m, q, zero, zero);
    for (const double share : {0.0, 1.0}) {
      gravity_torque(ff, kin, g, share, d);
      const std::size_t support = share > 0.5 ? 0 : 1;
      for (std::size_t j = 0; j < m.dof(); ++j) {
        if (ff.on_support_path[support][j]) continue;
        EXPECT_NEAR(d.tau_gravity_nm[j], ref[j], 1e-10) << m.joint(j).name;
      }
    }
  }
}

TEST(InertialTorque, SupportLegGetsNothingAndDoubleSupportWeightsLegs) {
  const RobotModel& m = robot();
  const FeedForwardModel ff(m);
  KinematicsData kin(m);
  FeedForwardData d;
  std::mt19937_64 rng(43);
  const JointVector q = random_q(m, rng);
  const JointVector dq = random_vector(m, rng, 3.0);
  const JointVector qdd = random_vector(m, rng, 30.0);
  forward_kinematics(m, kin, q);
  fixed_trunk_inverse_dynamics(ff, kin, dq.data(), qdd.data(), d);
  const auto full = d.tau_inertial_nm;
  for (const double share : {1.0, 0.0, 0.3}) {
    inertial_torque(ff, kin, dq.data(), qdd.data(), share, d);
    for (std::size_t j = 0; j < m.dof(); ++j) {
      const double w = ff.on_support_path[0][j]   ? 1.0 - share
                       : ff.on_support_path[1][j] ? share
                                                  : 1.0;
      EXPECT_NEAR(d.tau_inertial_nm[j], w * full[j], 1e-12) << m.joint(j).name;
    }
  }
  // The left swing leg (right support) has the free-leg dynamics: nonzero.
  inertial_torque(ff, kin, dq.data(), qdd.data(), 0.0, d);
  EXPECT_GT(std::abs(d.tau_inertial_nm[static_cast<std::size_t>(m.leg_joints(Foot::left)[2])]),
            0.01);
}

}  // namespace
}  // namespace capstep::control
