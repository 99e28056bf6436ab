#include "control/kinematics/leg_ik.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace capstep::control {
namespace {

constexpr double kTol = 1e-12;

bool is_axis(const Eigen::Vector3d& v, int axis) {
  return std::abs(v[axis]) < kTol ? false : v.isApprox(Eigen::Vector3d::Unit(axis), kTol);
}

bool along_z(const Eigen::Vector3d& p) { return std::abs(p.x()) < kTol && std::abs(p.y()) < kTol; }

}  // namespace

LegIkModel make_leg_ik_model(const RobotModel& model, Foot foot) {
  LegIkModel leg;
  leg.foot = foot;
  leg.q_index = model.leg_joints(foot);
  static constexpr int kAxis[6] = {2, 0, 1, 1, 1, 0};
  static constexpr const char* kRole[6] = {"hip yaw (z)", "hip roll (x)", "hip pitch (y)", "knee (y)",
                                           "ankle pitch (y)", "ankle roll (x)"};
  std::array<const Joint*, 6> j{};
  for (int i = 0; i < 6; ++i) {
    j[static_cast<std::size_t>(i)] = &model.joint(static_cast<std::size_t>(leg.q_index[static_cast<std::size_t>(i)]));
    const Joint& jt = *j[static_cast<std::size_t>(i)];
    auto fail = [&](const std::string& what) {
      throw std::runtime_error("leg IK: joint '" + jt.name + "' (" + kRole[i] + "): " + what +
                               "; the analytic leg IK needs yaw-roll-pitch hip axes meeting in one "
                               "point, a pitch knee and pitch-roll ankle axes meeting in one point");
    };
    if (!is_axis(jt.axis_in_child, kAxis[i])) fail("axis is not the expected unit axis");
    if (!jt.X_parent_child_zero.R.isIdentity(kTol)) fail("origin has a rotation");
    if (i > 0 && !along_z(jt.X_parent_child_zero.p)) fail("origin is not straight below its parent");
    if ((i == 2 || i == 5) && jt.X_parent_child_zero.p.norm() > kTol) {
      fail("axis does not pass through the previous joint's axis");
    }
    leg.lower_rad[static_cast<std::size_t>(i)] = jt.lower_rad;
    leg.upper_rad[static_cast<std::size_t>(i)] = jt.upper_rad;
  }
  leg.hip_in_trunk = j[0]->X_parent_child_zero.p + j[1]->X_parent_child_zero.p;
  if (model.link(static_cast<std::size_t>(j[0]->parent_link)).parent != -1) {
    throw std::runtime_error("leg IK: joint '" + j[0]->name + "' is not attached to the trunk");
  }
  leg.thigh_m = -j[3]->X_parent_child_zero.p.z();
  leg.shank_m = -j[4]->X_parent_child_zero.p.z();
  const Link& sole = model.link(static_cast<std::size_t>(model.sole_link(foot)));
  const Joint& sj = model.joint(static_cast<std::size_t>(sole.parent_joint));
  if (sole.parent != j[5]->child_link || !sj.X_parent_child_zero.R.isIdentity(kTol) ||
      !along_z(sj.X_parent_child_zero.p)) {
    throw std::runtime_error("leg IK: sole frame '" + sole.name +
                             "' must be fixed to the ankle roll link, straight below the ankle, "
                             "without rotation");
  }
  leg.ankle_height_m = -sj.X_parent_child_zero.p.z();
  if (!(leg.thigh_m > 0.0 && leg.shank_m > 0.0)) {
    throw std::runtime_error("leg IK: thigh and shank must point down (negative z origins)");
  }
  const double a = leg.thigh_m, b = leg.shank_m;
  auto reach = [&](double knee) { return std::sqrt(a * a + b * b + 2 * a * b * std::cos(knee)); };
  const double kmin = std::max(leg.lower_rad[3], 0.0);
  const double kmax = std::min(leg.upper_rad[3], std::numbers::pi);
  leg.reach_max_m = reach(kmin);
  leg.reach_min_m = reach(kmax);
  return leg;
}

LegIkResult leg_ik(const LegIkModel& leg, const Transform& X_hip_sole,
                   std::array<double, 6>& out) noexcept {
  LegIkResult res;
  const double a = leg.thigh_m, b = leg.shank_m;
  const Eigen::Matrix3d& R = X_hip_sole.R;
  Eigen::Vector3d p = X_hip_sole.p + R.col(2) * leg.ankle_height_m;  // ankle centre
  double d = p.norm();
  if (d > leg.reach_max_m || d < leg.reach_min_m) {
    const double target = std::clamp(d, leg.reach_min_m, leg.reach_max_m);
    const Eigen::Vector3d dir = d > 1e-12 ? Eigen::Vector3d(p / d) : Eigen::Vector3d(-R.col(2));
    const Eigen::Vector3d moved = dir * target;
    res.reach_error_m = (moved - p).norm();
    res.reach_clamped = true;
    p = moved;
    d = target;
  }
  const double cos_inner = std::clamp((a * a + b * b - d * d) / (2 * a * b), -1.0, 1.0);
  const double knee = std::numbers::pi - std::acos(cos_inner);
  const Eigen::Vector3d r = R.transpose() * p;
  const double ankle_roll = std::atan2(-r.y(), -r.z());
  const double ankle_pitch = std::atan2(r.x(), std::sqrt(r.y() * r.y() + r.z() * r.z())) -
                             std::atan2(a * std::sin(knee), a * std::cos(knee) + b);
  // M = R * Rx(-ankle_roll) * Ry(-(ankle_pitch + knee)).
  const double cr = std::cos(ankle_roll), sr = std::sin(ankle_roll);
  const double phi = ankle_pitch + knee;
  const double cp = std::cos(phi), sp = std::sin(phi);
  Eigen::Matrix3d Rx, Ry;
  Rx << 1, 0, 0, 0, cr, sr, 0, -sr, cr;   // Rx(-ankle_roll)
  Ry << cp, 0, -sp, 0, 1, 0, sp, 0, cp;   // Ry(-phi)
  const Eigen::Matrix3d M = R * Rx * Ry;
  const double roll = std::asin(std::clamp(M(2, 1), -1.0, 1.0));
  const double yaw = std::atan2(-M(0, 1), M(1, 1));
  const double hip_pitch = std::atan2(-M(2, 0), M(2, 2));
  out = {yaw, roll, hip_pitch, knee, ankle_pitch, ankle_roll};
  for (std::size_t i = 0; i < 6; ++i) {
    const double c = std::clamp(out[i], leg.lower_rad[i], leg.upper_rad[i]);
    if (c != out[i]) {
      res.limits_clamped = true;
      res.clamped_joints = static_cast<std::uint8_t>(res.clamped_joints | (1u << i));
      out[i] = c;
    }
  }
  return res;
}

LegIkResult leg_ik_in_trunk(const LegIkModel& leg, const Transform& X_trunk_sole, JointVector& q) noexcept {
  Transform X_hip_sole{X_trunk_sole.R, X_trunk_sole.p - leg.hip_in_trunk};
  std::array<double, 6> angles{};
  const LegIkResult res = leg_ik(leg, X_hip_sole, angles);
  for (std::size_t i = 0; i < 6; ++i) q[leg.q_index[i]] = angles[i];
  return res;
}

}  // namespace capstep::control
