#pragma once
/// Observation models of the particle filter: the likelihood of a detection (distance, bearing,
/// orientation in the robot frame) given a pose and the landmark it is associated with.
///
/// Paper, "Perception": "the weights of the particles are updated according to a probabilistic
/// model of landmark observations (distance and angle) that accounts for measurement noise";
/// corners and T-junctions are associated using their orientation. With the detection (d, b, o)
/// and the landmark's expected detection (d^, b^, o^) from the pose,
///   log l = -1/2 [ (d - d^)^2 / sigma_d^2 + chord(b - b^)^2 / sigma_b^2
///                  + chord_k(o - o^)^2 / sigma_o^2 ]
///   sigma_d = sigma_distance_m + sigma_distance_per_m * d      (the observed distance)
///   chord(e)^2   = 2 (1 - cos e)              = e^2 + O(e^4)
///   chord_k(e)^2 = 2 (1 - cos k e) / k^2      for an orientation defined modulo 2 pi / k
/// The chord is the angle error to second order and wraps by itself, so no atan2 is needed per
/// particle and candidate. The orientation term is present only for landmarks with symmetry k > 0.
/// A detection's weight factor is the mixture with a uniform outlier part:
///   p = outlier + (1 - outlier) exp(log l)
/// Lines: the expected detection is the foot of the perpendicular from the pose onto the line; a
/// foot more than kLineEndMargin beyond the segment's ends makes the line no candidate (the
/// simulated perception sees a line only where the perpendicular meets it).
/// Compass (a heading-only landmark): log l = -1/2 chord(z - (theta + field_heading -
/// declination))^2 / sigma_c^2, mixed with its own outlier part.
/// All functions are loop-safe: noexcept, allocation-free.
#include <cmath>

#include "control/localization/localization_config.hpp"
#include "control/world/field_observations.hpp"

namespace capstep::control {

/// How far beyond a segment's end the perpendicular's foot may fall and the line still count.
inline constexpr double kLineEndMargin = 0.3;

/// A pose with its heading's cosine and sine computed once, for the inner loops.
struct PoseTrig {
  double x_m, y_m, c, s;
  explicit PoseTrig(const FieldPose& p) noexcept
      : x_m(p.x_m), y_m(p.y_m), c(std::cos(p.theta_rad)), s(std::sin(p.theta_rad)) {}
};

/// A detection with its noise terms and angles' cosines and sines computed once per update.
struct PreparedDetection {
  LandmarkType type;
  double distance_m;
  double cos_bearing, sin_bearing;
  double cos_orientation, sin_orientation;
  double inv_var_distance, inv_var_bearing, inv_var_orientation;
  double outlier;
};

/// A point landmark with its orientation's cosine and sine computed once at start-up.
struct PreparedLandmark {
  double x_m, y_m, cos_orientation, sin_orientation;
  int symmetry;
  explicit PreparedLandmark(const Landmark& lm) noexcept
      : x_m(lm.position_in_field.x_m),
        y_m(lm.position_in_field.y_m),
        cos_orientation(std::cos(lm.orientation_in_field_rad)),
        sin_orientation(std::sin(lm.orientation_in_field_rad)),
        symmetry(lm.symmetry) {}
};

/// A line with its unit direction and length computed once at start-up.
struct PreparedLine {
  double ax_m, ay_m, ux, uy, length_m;
  explicit PreparedLine(const LineSegment& s) noexcept
      : ax_m(s.a_in_field.x_m),
        ay_m(s.a_in_field.y_m),
        ux(s.b_in_field.x_m - s.a_in_field.x_m),
        uy(s.b_in_field.y_m - s.a_in_field.y_m),
        length_m(std::hypot(ux, uy)) {
    ux /= length_m;
    uy /= length_m;
  }
};

/// Prepares `d` with the noise of its type.
PreparedDetection prepare_detection(const Detection& d, const ObservationNoise& noise) noexcept;

/// The expected detection of point landmark `lm` from `pose` (distance, bearing, orientation).
Detection expected_detection(const FieldPose& pose, const Landmark& lm) noexcept;
/// The expected detection of `line` from `pose`; false when the perpendicular's foot falls off
/// the segment (see top).
bool expected_line_detection(const FieldPose& pose, const LineSegment& line,
                             Detection& out) noexcept;

/// log l of `d` against point landmark `lm` from the pose (see top), without the outlier part.
double landmark_log_likelihood(const PreparedDetection& d, const PoseTrig& pose,
                               const PreparedLandmark& lm) noexcept;
/// Same against a line; -infinity when the line is no candidate.
double line_log_likelihood(const PreparedDetection& d, const PoseTrig& pose,
                           const PreparedLine& line) noexcept;

/// The mixture p = outlier + (1 - outlier) exp(log_l).
inline double mixture(double outlier, double log_l) noexcept {
  return outlier + (1.0 - outlier) * std::exp(log_l);
}

/// log l of a compass heading reading `z` for a particle heading `theta` (see top), without the
/// outlier part.
double compass_log_likelihood(const CompassModel& m, double z_rad, double theta_rad) noexcept;

}  // namespace capstep::control
