#include "sim/field/simulated_perception.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "control/localization/observation_model.hpp"

namespace capstep::sim {
namespace {

using control::Detection;
using control::LandmarkType;

constexpr double kTwoPi = 2.0 * std::numbers::pi;

double wrap(double a) noexcept { return control::wrap_angle(a); }

bool in_view(const CameraParams& cam, const Detection& d, double yaw) noexcept {
  return d.distance_m >= cam.min_distance_m && d.distance_m <= cam.max_distance_m &&
         std::abs(wrap(d.bearing_rad - yaw)) <= 0.5 * cam.fov_rad;
}

// Adds `d` with noise unless it is missed.
void detect(const DetectionNoise& noise, Detection d, bool oriented, control::FilterRng& rng,
            control::DetectionFrame& out) noexcept {
  if (rng.uniform() < noise.miss_rate) return;
  const double sd = noise.sigma_distance_m + noise.sigma_distance_per_m * d.distance_m;
  d.distance_m = std::max(0.0, d.distance_m + sd * rng.normal());
  d.bearing_rad = wrap(d.bearing_rad + noise.sigma_bearing_rad * rng.normal());
  d.orientation_in_robot_rad =
      oriented ? wrap(d.orientation_in_robot_rad + noise.sigma_orientation_rad * rng.normal())
               : 0.0;
  out.add(d);
}

}  // namespace

double camera_yaw(const CameraParams& camera, double t_s) noexcept {
  return camera.head_pan_amplitude_rad * std::sin(kTwoPi * t_s / camera.head_pan_period_s);
}

void simulate_detections(const control::FieldModel& field, const PerceptionConfig& config,
                         const control::FieldPose& pose, double yaw, double t_s,
                         control::FilterRng& rng, control::DetectionFrame& out) noexcept {
  out.count = 0;
  out.t_s = t_s;
  const CameraParams& cam = config.camera;
  const DetectionNoise& noise = config.detections;
  const control::Landmark ball{LandmarkType::ball, config.ball_in_field, 0.0, 0};
  if (const Detection d = control::expected_detection(pose, ball); in_view(cam, d, yaw))
    detect(noise, d, false, rng, out);
  for (const control::Landmark& lm : field.landmarks()) {
    const Detection d = control::expected_detection(pose, lm);
    if (in_view(cam, d, yaw)) detect(noise, d, lm.symmetry > 0, rng, out);
  }
  for (const control::LineSegment& line : field.lines()) {
    // Visible only where the perpendicular's foot lies on the painted segment itself.
    const double ux = line.b_in_field.x_m - line.a_in_field.x_m;
    const double uy = line.b_in_field.y_m - line.a_in_field.y_m;
    const double len2 = ux * ux + uy * uy;
    const double t =
        ((pose.x_m - line.a_in_field.x_m) * ux + (pose.y_m - line.a_in_field.y_m) * uy) / len2;
    if (t < 0.0 || t > 1.0) continue;
    const control::Landmark foot{
        LandmarkType::line, {line.a_in_field.x_m + t * ux, line.a_in_field.y_m + t * uy}, 0.0, 0};
    const Detection d = control::expected_detection(pose, foot);
    if (in_view(cam, d, yaw)) detect(noise, d, false, rng, out);
  }
  // False positives: a random point-landmark type at a random place in view.
  const double whole = std::floor(noise.false_positives_per_frame);
  const int count =
      static_cast<int>(whole) + (rng.uniform() < noise.false_positives_per_frame - whole ? 1 : 0);
  for (int k = 0; k < count; ++k) {
    const auto type =
        static_cast<LandmarkType>(1 + static_cast<int>(rng.uniform() * 5.0));  // post .. mark
    Detection d{type, rng.uniform(cam.min_distance_m, cam.max_distance_m),
                wrap(yaw + (rng.uniform() - 0.5) * cam.fov_rad),
                rng.uniform(-std::numbers::pi, std::numbers::pi)};
    out.add(d);
  }
}

control::CompassReading simulate_compass(const SimulatedCompass& compass, double theta,
                                         control::FilterRng& rng) noexcept {
  return {true, wrap(theta + compass.field_heading_rad - compass.declination_rad +
                     compass.bias_rad + compass.sigma_rad * rng.normal())};
}

}  // namespace capstep::sim
