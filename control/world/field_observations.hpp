#pragma once
/// What perception and odometry hand to the localization, as plain trivially copyable values so
/// they cross the lock-free channels of rt/ (SpscRing, Mailbox) by copy. The simulated perception
/// (sim/field/) fills them today; camera detection and the walking gait's leg odometry will fill
/// the same types.
#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <type_traits>

#include "control/world/field_model.hpp"

namespace capstep::control {

/// A pose in the field plane (field frame of control/world/field_model.hpp); theta counterclockwise
/// from the field's x axis.
struct FieldPose {
  double x_m = 0.0;
  double y_m = 0.0;
  double theta_rad = 0.0;
};

/// `a` wrapped into [-pi, pi].
inline double wrap_angle(double a) noexcept { return std::remainder(a, 2.0 * std::numbers::pi); }

/// True when `a` lies within `tolerance_m` and `tolerance_rad` of `b`.
inline bool pose_within(const FieldPose& a, const FieldPose& b, double tolerance_m,
                        double tolerance_rad) noexcept {
  return std::hypot(a.x_m - b.x_m, a.y_m - b.y_m) < tolerance_m &&
         std::abs(wrap_angle(a.theta_rad - b.theta_rad)) < tolerance_rad;
}

/// The pose the point-symmetric field cannot tell from `p`: (-x, -y, theta + pi).
inline FieldPose mirrored(const FieldPose& p) noexcept {
  return {-p.x_m, -p.y_m, wrap_angle(p.theta_rad + std::numbers::pi)};
}

/// One detection, seen from the robot: distance and bearing of the landmark in the robot's
/// horizontal frame (x forward, y left; bearing counterclockwise from x). For a line, the point is
/// the foot of the perpendicular from the robot onto the line. `orientation_in_robot_rad` is the
/// landmark's orientation (field_model.hpp) in the same frame, meaningful for corners, T-junctions
/// and X-crossings only.
struct Detection {
  LandmarkType type = LandmarkType::goal_post;
  double distance_m = 0.0;
  double bearing_rad = 0.0;
  double orientation_in_robot_rad = 0.0;
};

/// Detections from one camera frame. Capacity is fixed so a frame never allocates.
struct DetectionFrame {
  static constexpr std::size_t kCapacity = 32;
  double t_s = 0.0;
  std::uint32_t count = 0;
  std::array<Detection, kCapacity> items{};
  /// Appends `d`; false (and nothing stored) when the frame is full.
  bool add(const Detection& d) noexcept {
    if (count >= kCapacity) return false;
    items[count++] = d;
    return true;
  }
};

/// Leg odometry: the robot's motion since the previous increment, in the robot frame at the
/// start of the increment (dx forward, dy left, dtheta counterclockwise).
struct OdometryIncrement {
  double dx_m = 0.0;
  double dy_m = 0.0;
  double dtheta_rad = 0.0;
};

/// The trunk's heading in the world frame (control/frames.hpp: x true north, counterclockwise),
/// as control/estimation/attitude_estimator.hpp fuses it from the magnetometer.
struct CompassReading {
  bool valid = false;
  double heading_rad = 0.0;
};

/// One localization input: the odometry since the previous input, the frame's detections and the
/// compass at the frame's time.
struct LocalizationInput {
  double t_s = 0.0;
  OdometryIncrement odometry;
  DetectionFrame detections;
  CompassReading compass;
};

static_assert(std::is_trivially_copyable_v<LocalizationInput>);

}  // namespace capstep::control
