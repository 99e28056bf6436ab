#pragma once
/// Simulated perception: what the head camera detects from the robot's pose, as the camera
/// detector would report it (control/world/field_observations.hpp), and the compass reading.
///
/// A landmark is visible when its distance lies within [min_distance_m, max_distance_m] and its
/// bearing within fov/2 of the camera's yaw (the head pans: yaw = A sin(2 pi t / T)). Occlusion is
/// not modelled. A line is visible where the perpendicular from the robot meets it, when that
/// foot is visible. Each visible landmark is missed with miss_rate; the others get Gaussian noise
/// on distance (sigma_distance_m + sigma_distance_per_m d), bearing and (corners, T, X)
/// orientation. false_positives_per_frame detections of a random point-landmark type appear
/// uniformly in view (the integer part every frame, the fraction as a probability).
/// Deterministic for a given RNG state; allocation-free.
#include "control/localization/filter_rng.hpp"
#include "control/world/field_model.hpp"
#include "control/world/field_observations.hpp"
#include "sim/field/perception_config.hpp"

namespace capstep::sim {

/// The camera's yaw in the robot frame at time t_s.
double camera_yaw(const CameraParams& camera, double t_s) noexcept;

/// The detections from `pose_in_field` at `t_s` with the camera looking along `camera_yaw_rad`
/// (robot frame), into `out` (its count reset first; t_s set).
void simulate_detections(const control::FieldModel& field, const PerceptionConfig& config,
                         const control::FieldPose& pose_in_field, double camera_yaw_rad, double t_s,
                         control::FilterRng& rng, control::DetectionFrame& out) noexcept;

/// The compass reading for a robot heading `theta_in_field_rad`: the world heading the attitude
/// estimator would report, theta + field_heading - declination + bias + noise.
control::CompassReading simulate_compass(const SimulatedCompass& compass, double theta_in_field_rad,
                                         control::FilterRng& rng) noexcept;

}  // namespace capstep::sim
