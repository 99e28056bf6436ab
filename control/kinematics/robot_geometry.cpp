#include "control/kinematics/robot_geometry.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "control/kinematics/forward_kinematics.hpp"
#include "control/kinematics/leg_chain.hpp"
#include "control/physical_constants.hpp"

namespace capstep::control {
namespace {

// Extent of a link's collision shapes along the sole frame's x and y (shape corners for boxes,
// the bounding square of cylinders and spheres).
void foot_extent(const RobotModel& m, const KinematicsData& kin, Foot f, RobotGeometry& g) {
  const int sole = m.sole_link(f);
  const Transform X_trunk_sole = kin.X_trunk_link[static_cast<std::size_t>(sole)];
  Eigen::Vector2d lo(1e9, 1e9), hi(-1e9, -1e9);
  for (int l = sole; l > 0; l = m.link(static_cast<std::size_t>(l)).parent) {
    const Link& link = m.link(static_cast<std::size_t>(l));
    const Transform X_trunk_link = kin.X_trunk_link[static_cast<std::size_t>(l)];
    for (std::uint32_t s = 0; s < link.shape_count; ++s) {
      const CollisionShape& cs = link.shapes[s];
      Eigen::Vector3d half = 0.5 * cs.size;
      if (cs.type == ShapeType::cylinder)
        half = Eigen::Vector3d(cs.size.x(), cs.size.x(), 0.5 * cs.size.y());
      if (cs.type == ShapeType::sphere) half = Eigen::Vector3d::Constant(cs.size.x());
      for (int c = 0; c < 8; ++c) {
        const Eigen::Vector3d corner((c & 1) ? half.x() : -half.x(), (c & 2) ? half.y() : -half.y(),
                                     (c & 4) ? half.z() : -half.z());
        const Eigen::Vector3d in_trunk =
            X_trunk_link.p + X_trunk_link.R * (cs.X_link_shape.p + cs.X_link_shape.R * corner);
        const Eigen::Vector3d in_sole = X_trunk_sole.R.transpose() * (in_trunk - X_trunk_sole.p);
        lo = lo.cwiseMin(in_sole.head<2>());
        hi = hi.cwiseMax(in_sole.head<2>());
      }
    }
    if (link.shape_count > 0) break;  // the foot link (the loader checks it exists)
  }
  g.foot_length_m = hi.x() - lo.x();
  g.foot_width_m = hi.y() - lo.y();
  g.foot_centre_x_m = 0.5 * (hi.x() + lo.x());
}

}  // namespace

RobotGeometry measure_robot_geometry(const RobotModel& model) {
  RobotGeometry g;
  const JointVector q = standing_pose(model);
  KinematicsData kin(model);
  forward_kinematics(model, kin, q);
  const Eigen::Vector3d com = center_of_mass(model, kin);
  const Transform L = kin.X_trunk_link[static_cast<std::size_t>(model.sole_link(Foot::left))];
  const Transform R = kin.X_trunk_link[static_cast<std::size_t>(model.sole_link(Foot::right))];
  const Eigen::Vector3d mid = 0.5 * (L.p + R.p);
  g.com_height_m = com.z() - mid.z();
  g.omega = g.com_height_m > 0.0 ? std::sqrt(kStandardGravity / g.com_height_m) : 0.0;
  g.com_x_over_sole_m = com.x() - mid.x();
  g.sole_spacing_m = std::abs(L.p.y() - R.p.y());
  const double level = std::cos(std::numbers::pi / 180.0);
  g.soles_level = L.R(2, 2) > level && R.R(2, 2) > level;
  const LegChain left = make_leg_chain(model, Foot::left);
  const LegChain right = make_leg_chain(model, Foot::right);
  g.hip_width_m = std::abs(left.hip_in_trunk.y() - right.hip_in_trunk.y());
  g.leg_height_m = left.hip_in_trunk.z() - L.p.z();
  g.straight_leg_m = std::min(left.straight_hip_to_sole_m, right.straight_hip_to_sole_m);
  std::array<double, 6> folded{};
  for (std::size_t k = 0; k < 6; ++k) {
    folded[k] = model.standing_pose()[static_cast<std::size_t>(left.q_index[k])];
  }
  folded[3] = std::abs(left.upper_rad[3]) > std::abs(left.lower_rad[3]) ? left.upper_rad[3]
                                                                        : left.lower_rad[3];
  Transform X;
  leg_fk(left, folded, X);
  g.folded_leg_m = X.p.norm();
  const double splay = g.straight_leg_m * g.straight_leg_m - g.leg_height_m * g.leg_height_m;
  g.max_lateral_step_m = g.hip_width_m + 2.0 * std::sqrt(std::max(splay, 0.0));
  foot_extent(model, kin, Foot::left, g);
  g.soles_level = g.soles_level && std::abs(L.p.z() - R.p.z()) < 1e-3;
  return g;
}

std::vector<std::string> bent_knee_standing_pose(const RobotModel& model, double hip_deg) {
  std::vector<std::string> out;
  constexpr double kDeg = std::numbers::pi / 180.0;
  for (const Foot f : {Foot::left, Foot::right}) {
    const LegChain leg = make_leg_chain(model, f);
    Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
    for (std::size_t k = 0; k < 5; ++k) {
      R = R * leg.X_prev_joint[k].R;
      const double along_y = (R * leg.axis_in_joint[k]).y();
      if (k >= 2 && std::abs(along_y) > 0.5) {
        const double sign = along_y > 0.0 ? 1.0 : -1.0;
        const double want = (k == 3 ? 2.0 * hip_deg : -hip_deg) * sign * kDeg;
        const double rad = std::clamp(want, leg.lower_rad[k], leg.upper_rad[k]);
        std::ostringstream line;
        line.setf(std::ios::fixed);
        line.precision(1);
        line << model.joint(static_cast<std::size_t>(leg.q_index[k])).name << ": " << rad / kDeg;
        out.push_back(line.str());
      }
    }
  }
  return out;
}

std::string check_standing_pose(const RobotGeometry& g) {
  std::ostringstream m;
  if (!g.soles_level) m << "the soles are not level and at one height; ";
  const double half = 0.5 * g.foot_length_m;
  if (std::abs(g.com_x_over_sole_m - g.foot_centre_x_m) > 0.8 * half) {
    m << "the CoM is " << g.com_x_over_sole_m << " m ahead of the soles, outside the feet ("
      << g.foot_centre_x_m - half << " .. " << g.foot_centre_x_m + half << " m); ";
  }
  if (!(g.leg_height_m < g.straight_leg_m && g.leg_height_m > g.folded_leg_m)) {
    m << "the legs are straight or folded; ";
  }
  return m.str();
}

}  // namespace capstep::control
