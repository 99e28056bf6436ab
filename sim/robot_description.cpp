#include "sim/robot_description.hpp"

#include <Eigen/Eigenvalues>

#include <cmath>
#include <stdexcept>

namespace capstep::sim {
namespace {

[[noreturn]] void fail(const std::string& what) {
  throw std::invalid_argument("robot description: " + what);
}

void validate_body(const BodySpec& b, std::size_t i) {
  const std::string where = "body '" + b.name + "' (#" + std::to_string(i) + ")";
  if (!(b.mass_kg > 0.0) || !std::isfinite(b.mass_kg)) {
    fail(where + ": mass must be positive and finite, got " + std::to_string(b.mass_kg));
  }
  if (!b.inertia_about_com_in_link.allFinite() ||
      (b.inertia_about_com_in_link - b.inertia_about_com_in_link.transpose()).norm() > 1e-12) {
    fail(where + ": inertia must be finite and symmetric");
  }
  const Eigen::Vector3d ev =
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(b.inertia_about_com_in_link).eigenvalues();
  if (!(ev.minCoeff() > 0.0)) fail(where + ": inertia must be positive definite");
  // Triangle inequality of principal moments: a physical body satisfies I1 + I2 >= I3.
  if (ev(0) + ev(1) < ev(2) * (1.0 - 1e-9)) {
    fail(where + ": principal moments violate the triangle inequality (not a physical body)");
  }
  if (static_cast<long>(i) <= b.parent) fail(where + ": parent must come before the child");
  if (i == 0 && b.parent != -1) fail(where + ": body 0 must be the root (parent -1)");
  if (i != 0 && b.parent < 0) fail(where + ": only body 0 may be a root");
  for (const auto& s : b.shapes) {
    const bool ok = s.type == CollisionShape::Type::box      ? (s.size.array() > 0.0).all()
                    : s.type == CollisionShape::Type::sphere ? s.size(0) > 0.0
                                                             : s.size(0) > 0.0 && s.size(1) >= 0.0;
    if (!ok) fail(where + ": collision shape with non-positive size");
  }
}

}  // namespace

void RobotDescription::validate() const {
  if (bodies.empty()) fail("no bodies");
  for (std::size_t i = 0; i < bodies.size(); ++i) validate_body(bodies[i], i);
  std::vector<int> joint_of_body(bodies.size(), -1);
  for (std::size_t j = 0; j < joints.size(); ++j) {
    const HingeSpec& h = joints[j];
    const std::string where = "joint '" + h.name + "' (#" + std::to_string(j) + ")";
    const int n = static_cast<int>(bodies.size());
    if (h.child_body <= 0 || h.child_body >= n) fail(where + ": child body index out of range");
    if (h.parent_body != bodies[static_cast<std::size_t>(h.child_body)].parent) {
      fail(where + ": parent body is not the child's parent");
    }
    if (joint_of_body[static_cast<std::size_t>(h.child_body)] != -1) {
      fail(where + ": body '" + bodies[static_cast<std::size_t>(h.child_body)].name +
           "' already has a joint");
    }
    joint_of_body[static_cast<std::size_t>(h.child_body)] = static_cast<int>(j);
    if (std::abs(h.axis_in_joint.norm() - 1.0) > 1e-9) fail(where + ": axis is not a unit vector");
    if (!(h.lower_rad <= h.upper_rad)) fail(where + ": lower limit above upper limit");
    const ServoSpec& s = h.servo;
    if (!(s.stall_torque_nm > 0.0 && s.no_load_speed_rad_s > 0.0 && s.stall_current_a > 0.0 &&
          s.supply_voltage_v > 0.0 && s.parallel_count >= 1)) {
      fail(where + ": servo '" + s.model +
           "' needs positive stall torque, no-load speed, stall current, voltage and count");
    }
    if (!(s.reflected_inertia_kg_m2 >= 0.0 && std::isfinite(s.reflected_inertia_kg_m2))) {
      fail(where + ": servo '" + s.model + "' reflected inertia must be finite and >= 0");
    }
  }
  for (std::size_t b = 1; b < bodies.size(); ++b) {
    if (joint_of_body[b] < 0) {
      fail("body '" + bodies[b].name + "' has no hinge to its parent (lump fixed links first)");
    }
  }
  if (imu_body < 0 || imu_body >= static_cast<int>(bodies.size())) fail("IMU body out of range");
  if (!standing_q_rad.empty() && standing_q_rad.size() != joints.size()) {
    fail("standing pose has " + std::to_string(standing_q_rad.size()) + " entries for " +
         std::to_string(joints.size()) + " joints");
  }
}

double RobotDescription::total_mass_kg() const {
  double m = 0.0;
  for (const auto& b : bodies) m += b.mass_kg;
  return m;
}

int RobotDescription::find_body(const std::string& name) const {
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    if (bodies[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

int RobotDescription::find_joint(const std::string& name) const {
  for (std::size_t i = 0; i < joints.size(); ++i) {
    if (joints[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

void link_poses(const RobotDescription& robot, const double* q_rad,
                const Eigen::Isometry3d& X_world_root, std::vector<Eigen::Isometry3d>& X,
                std::vector<int>& joint_of_body) {
  X.assign(robot.bodies.size(), Eigen::Isometry3d::Identity());
  joint_of_body.assign(robot.bodies.size(), -1);
  for (std::size_t j = 0; j < robot.joints.size(); ++j) {
    joint_of_body[static_cast<std::size_t>(robot.joints[j].child_body)] = static_cast<int>(j);
  }
  X[0] = X_world_root;
  for (std::size_t b = 1; b < robot.bodies.size(); ++b) {
    const auto j = static_cast<std::size_t>(joint_of_body[b]);
    const HingeSpec& h = robot.joints[j];
    const double q = q_rad != nullptr ? q_rad[j] : 0.0;
    X[b] = X[static_cast<std::size_t>(h.parent_body)] * h.X_parent_joint *
           Eigen::AngleAxisd(q, h.axis_in_joint);
  }
}

std::vector<Eigen::Isometry3d> link_poses(const RobotDescription& robot, const double* q_rad,
                                          const Eigen::Isometry3d& X_world_root) {
  std::vector<Eigen::Isometry3d> X;
  std::vector<int> joint_of_body;
  link_poses(robot, q_rad, X_world_root, X, joint_of_body);
  return X;
}

}  // namespace capstep::sim
