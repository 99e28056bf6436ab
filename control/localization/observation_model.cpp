// The likelihoods of the header's equations, written over precomputed cosines and sines.
#include "control/localization/observation_model.hpp"

#include <limits>
#include <numbers>

#include "control/localization/compass_heading.hpp"

namespace capstep::control {
namespace {

// cos(k e) from cos e and sin e (k = 1, 2, 4 are the field's symmetries; others by recursion).
double cos_multiple(double c, double s, int k) noexcept {
  if (k == 1) return c;
  double ck = c, sk = s;
  for (int i = 1; i < k; ++i) {
    const double cn = ck * c - sk * s;
    sk = sk * c + ck * s;
    ck = cn;
  }
  return ck;
}

// The exponent for a point at (rx, ry) in the robot frame with orientation cos/sin (oc, os) in
// the robot frame and symmetry k.
double point_log_likelihood(const PreparedDetection& d, double rx, double ry, double oc, double os,
                            int k) noexcept {
  const double dist = std::sqrt(rx * rx + ry * ry);
  const double ed = d.distance_m - dist;
  // cos(b - b^) = (u_b . r) / |r|; a point at the robot gives no bearing information.
  const double cos_eb = dist > 1e-9 ? (d.cos_bearing * rx + d.sin_bearing * ry) / dist : 1.0;
  double q = ed * ed * d.inv_var_distance + 2.0 * (1.0 - cos_eb) * d.inv_var_bearing;
  if (k > 0) {
    // e = o - o^: cos e and sin e from the angle-difference identities.
    const double ce = d.cos_orientation * oc + d.sin_orientation * os;
    const double se = d.sin_orientation * oc - d.cos_orientation * os;
    const double kk = static_cast<double>(k * k);
    q += 2.0 * (1.0 - cos_multiple(ce, se, k)) / kk * d.inv_var_orientation;
  }
  return -0.5 * q;
}

}  // namespace

PreparedDetection prepare_detection(const Detection& d, const ObservationNoise& noise) noexcept {
  const double sd = noise.sigma_distance_m + noise.sigma_distance_per_m * d.distance_m;
  return {d.type,
          d.distance_m,
          std::cos(d.bearing_rad),
          std::sin(d.bearing_rad),
          std::cos(d.orientation_in_robot_rad),
          std::sin(d.orientation_in_robot_rad),
          1.0 / (sd * sd),
          1.0 / (noise.sigma_bearing_rad * noise.sigma_bearing_rad),
          1.0 / (noise.sigma_orientation_rad * noise.sigma_orientation_rad),
          noise.outlier};
}

Detection expected_detection(const FieldPose& pose, const Landmark& lm) noexcept {
  const double dx = lm.position_in_field.x_m - pose.x_m, dy = lm.position_in_field.y_m - pose.y_m;
  return {lm.type, std::hypot(dx, dy), wrap_angle(std::atan2(dy, dx) - pose.theta_rad),
          wrap_angle(lm.orientation_in_field_rad - pose.theta_rad)};
}

namespace {
// The perpendicular's foot from (px, py) onto the line; false when it falls off the segment.
bool line_foot(double px, double py, const PreparedLine& line, double& fx, double& fy) noexcept {
  const double t = (px - line.ax_m) * line.ux + (py - line.ay_m) * line.uy;
  if (t < -kLineEndMargin || t > line.length_m + kLineEndMargin) return false;
  fx = line.ax_m + t * line.ux;
  fy = line.ay_m + t * line.uy;
  return true;
}
}  // namespace

bool expected_line_detection(const FieldPose& pose, const LineSegment& line,
                             Detection& out) noexcept {
  double fx = 0.0, fy = 0.0;
  if (!line_foot(pose.x_m, pose.y_m, PreparedLine(line), fx, fy)) return false;
  const Landmark foot{LandmarkType::line, {fx, fy}, 0.0, 0};
  out = expected_detection(pose, foot);
  out.orientation_in_robot_rad = 0.0;
  return true;
}

double landmark_log_likelihood(const PreparedDetection& d, const PoseTrig& p,
                               const PreparedLandmark& lm) noexcept {
  const double dx = lm.x_m - p.x_m, dy = lm.y_m - p.y_m;
  const double rx = p.c * dx + p.s * dy, ry = -p.s * dx + p.c * dy;
  // The landmark's orientation in the robot frame: o_field - theta.
  const double lc = lm.cos_orientation, ls = lm.sin_orientation;
  const double oc = lc * p.c + ls * p.s, os = ls * p.c - lc * p.s;
  return point_log_likelihood(d, rx, ry, oc, os, lm.symmetry);
}

double line_log_likelihood(const PreparedDetection& d, const PoseTrig& p,
                           const PreparedLine& line) noexcept {
  double fx = 0.0, fy = 0.0;
  if (!line_foot(p.x_m, p.y_m, line, fx, fy)) return -std::numeric_limits<double>::infinity();
  const double dx = fx - p.x_m, dy = fy - p.y_m;
  return point_log_likelihood(d, p.c * dx + p.s * dy, -p.s * dx + p.c * dy, 1.0, 0.0, 0);
}

double compass_log_likelihood(const CompassModel& m, double z_rad, double theta_rad) noexcept {
  const double e = z_rad - expected_compass_heading(m, theta_rad);
  return -(1.0 - std::cos(e)) / (m.sigma_rad * m.sigma_rad);
}

}  // namespace capstep::control
