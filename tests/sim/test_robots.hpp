#pragma once
// Small hand-built robots for the simulator's tests: closed forms need simple bodies.
#include "sim/robot_description.hpp"

#include <string>

namespace capstep::sim::testing {

/// Uniform solid box: mass m, full side lengths (x, y, z), CoM at the link origin.
inline BodySpec box_body(const std::string& name, double m, const Eigen::Vector3d& size,
                         bool with_shape = true) {
  BodySpec b;
  b.name = name;
  b.mass_kg = m;
  const double x2 = size.x() * size.x(), y2 = size.y() * size.y(), z2 = size.z() * size.z();
  b.inertia_about_com_in_link =
      Eigen::Vector3d(m * (y2 + z2) / 12.0, m * (x2 + z2) / 12.0, m * (x2 + y2) / 12.0)
          .asDiagonal();
  if (with_shape) {
    CollisionShape s;
    s.type = CollisionShape::Type::box;
    s.size = size;
    b.shapes.push_back(s);
  }
  return b;
}

/// One free box (no joints).
inline RobotDescription single_box(double m, const Eigen::Vector3d& size, bool with_shape) {
  RobotDescription r;
  r.bodies.push_back(box_body("box", m, size, with_shape));
  return r;
}

/// A bench rig: a welded base and one link hanging on a hinge about y at the origin, its CoM at
/// distance `l` straight below the hinge at q = 0 (no collision shapes).
inline RobotDescription pendulum_rig(double m, double l, double r_gyration) {
  RobotDescription r;
  r.fixed_root = true;
  r.bodies.push_back(box_body("base", 1.0, {0.1, 0.1, 0.1}, false));
  BodySpec link;
  link.name = "link";
  link.parent = 0;
  link.mass_kg = m;
  link.com_in_link = Eigen::Vector3d(0.0, 0.0, -l);
  const double I = m * r_gyration * r_gyration;
  link.inertia_about_com_in_link = Eigen::Vector3d(I, I, I).asDiagonal();
  r.bodies.push_back(link);
  HingeSpec h;
  h.name = "pivot";
  h.parent_body = 0;
  h.child_body = 1;
  h.axis_in_joint = Eigen::Vector3d::UnitY();
  h.lower_rad = -10.0;  // beyond +-pi: ODE then applies no stop
  h.upper_rad = 10.0;
  r.joints.push_back(h);
  return r;
}

/// A planar biped: trunk box on two legs (hip pitch), each on a box foot (ankle pitch); feet
/// 0.2 m apart. Stands under position control at q = 0.
inline RobotDescription planar_biped() {
  RobotDescription r;
  r.bodies.push_back(box_body("trunk", 6.0, {0.15, 0.3, 0.3}));
  r.bodies[0].com_in_link = Eigen::Vector3d::Zero();
  int idx = 1;
  for (const double y : {0.1, -0.1}) {
    const std::string side = y > 0 ? "left" : "right";
    BodySpec leg = box_body(side + "_leg", 2.0, {0.06, 0.06, 0.5});
    leg.parent = 0;
    leg.com_in_link = Eigen::Vector3d(0.0, 0.0, -0.25);
    leg.shapes[0].X_link_shape.translation() = leg.com_in_link;
    r.bodies.push_back(leg);
    HingeSpec hip;
    hip.name = side + "_hip_pitch";
    hip.parent_body = 0;
    hip.child_body = idx;
    hip.X_parent_joint.translation() = Eigen::Vector3d(0.0, y, -0.15);
    hip.axis_in_joint = Eigen::Vector3d::UnitY();
    hip.lower_rad = -1.5;
    hip.upper_rad = 1.5;
    r.joints.push_back(hip);
    BodySpec foot = box_body(side + "_foot", 0.5, {0.22, 0.12, 0.03});
    foot.parent = idx;
    foot.is_foot = true;
    foot.com_in_link = Eigen::Vector3d(0.02, 0.0, -0.03);
    foot.shapes[0].X_link_shape.translation() = foot.com_in_link;
    r.bodies.push_back(foot);
    HingeSpec ankle;
    ankle.name = side + "_ankle_pitch";
    ankle.parent_body = idx;
    ankle.child_body = idx + 1;
    ankle.X_parent_joint.translation() = Eigen::Vector3d(0.0, 0.0, -0.5);
    ankle.axis_in_joint = Eigen::Vector3d::UnitY();
    ankle.lower_rad = -1.0;
    ankle.upper_rad = 1.0;
    r.joints.push_back(ankle);
    idx += 2;
  }
  r.standing_q_rad.assign(r.joints.size(), 0.0);
  return r;
}

}  // namespace capstep::sim::testing
