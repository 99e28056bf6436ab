// The particle filter's steps (see the header for the method and its sources).
#include "control/localization/particle_filter.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

#include "control/localization/compass_heading.hpp"
#include "control/localization/motion_model.hpp"

namespace capstep::control {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr std::size_t kMaxCandidates = 16;

// With no outlier part a far candidate's likelihood underflows to 0; a floor keeps log finite.
double safe_log(double p) noexcept { return std::log(std::max(p, 1e-300)); }

void set_uniform_weights(LocalizationData& data) noexcept {
  const double lw = -std::log(static_cast<double>(data.particles.size()));
  for (Particle& p : data.particles) p.log_w = lw;
}

FieldPose random_pose(const LocalizationModel& model, LocalizationData& data,
                      const CompassReading* compass) noexcept {
  const double hl = model.field.half_length_m(), hw = model.field.half_width_m();
  FieldPose p{data.rng.uniform(-hl, hl), data.rng.uniform(-hw, hw), 0.0};
  if (compass != nullptr) {
    const CompassModel& c = model.config.compass;
    p.theta_rad = wrap_angle(field_theta_from_compass(c, compass->heading_rad) +
                             c.sigma_rad * data.rng.normal());
  } else {
    p.theta_rad = data.rng.uniform(-std::numbers::pi, std::numbers::pi);
  }
  return p;
}

bool is_point_landmark(LandmarkType t) noexcept {
  return t != LandmarkType::ball && t != LandmarkType::line;
}

// log p of one detection for one particle, its association chosen per the config.
double detection_log_factor(const LocalizationModel& model, LocalizationData& data,
                            const PreparedDetection& d, const PoseTrig& pose) noexcept {
  double log_l[kMaxCandidates];
  std::size_t n = 0;
  if (d.type == LandmarkType::line) {
    for (const PreparedLine& line : data.lines) {
      if (n == kMaxCandidates) break;
      log_l[n++] = line_log_likelihood(d, pose, line);
    }
  } else {
    const auto t = static_cast<std::size_t>(d.type);
    for (std::size_t i = data.type_begin[t]; i < data.type_begin[t + 1] && n < kMaxCandidates; ++i)
      log_l[n++] = landmark_log_likelihood(d, pose, data.landmarks[i]);
  }
  if (n == 0) return safe_log(d.outlier);
  double best = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < n; ++i) best = std::max(best, log_l[i]);
  double chosen = best;
  if (model.config.association == Association::sampled && n > 1 && std::isfinite(best)) {
    // Draw candidate i with probability l_i / sum l (relative to the best, so no underflow).
    double total = 0.0;
    // Candidates e^-30 below the best are never drawn in practice; skipping their exp is cheap.
    for (std::size_t i = 0; i < n; ++i)
      total += (log_l[i] = log_l[i] < best - 30.0 ? 0.0 : std::exp(log_l[i] - best));
    double u = data.rng.uniform() * total;
    std::size_t i = 0;
    while (i + 1 < n && u >= log_l[i]) u -= log_l[i++];
    chosen = best + std::log(log_l[i]);
  }
  return safe_log(mixture(d.outlier, chosen));
}

// A pose from which `d` would be seen: a random candidate landmark of its type, the heading from
// the compass, else from the landmark's orientation, else uniform (sensor resetting, Lenser and
// Veloso, "Sensor resetting localization for poorly modelled mobile robots", ICRA 2000).
FieldPose pose_from_detection(const LocalizationModel& model, LocalizationData& data,
                              const Detection& d, const CompassReading* compass) noexcept {
  const auto t = static_cast<std::size_t>(d.type);
  const std::size_t n = data.type_begin[t + 1] - data.type_begin[t];
  const auto pick = std::min(n - 1, static_cast<std::size_t>(data.rng.uniform() * n));
  const PreparedLandmark& lm = data.landmarks[data.type_begin[t] + pick];
  const ObservationNoise& noise = model.config.observations[t];
  double theta = 0.0;
  if (compass != nullptr) {
    theta = random_pose(model, data, compass).theta_rad;
  } else if (lm.symmetry > 0) {
    const double o_field = std::atan2(lm.sin_orientation, lm.cos_orientation);
    const double turn = kTwoPi / lm.symmetry * std::floor(data.rng.uniform() * lm.symmetry);
    theta = o_field + turn - d.orientation_in_robot_rad +
            noise.sigma_orientation_rad * data.rng.normal();
  } else {
    theta = data.rng.uniform(-std::numbers::pi, std::numbers::pi);
  }
  const double sd = noise.sigma_distance_m + noise.sigma_distance_per_m * d.distance_m;
  const double r = d.distance_m + sd * data.rng.normal();
  const double bearing = theta + d.bearing_rad + noise.sigma_bearing_rad * data.rng.normal();
  return {lm.x_m - r * std::cos(bearing), lm.y_m - r * std::sin(bearing), wrap_angle(theta)};
}

// An injected particle: from a random point-landmark detection when the frame has one, else
// uniform over the field.
FieldPose injected_pose(const LocalizationModel& model, LocalizationData& data,
                        const DetectionFrame& frame, const CompassReading* compass) noexcept {
  std::size_t usable = 0;
  for (std::uint32_t k = 0; k < frame.count; ++k)
    usable += is_point_landmark(frame.items[k].type) ? 1 : 0;
  if (usable == 0) return random_pose(model, data, compass);
  auto pick = std::min(usable - 1, static_cast<std::size_t>(data.rng.uniform() * usable));
  for (std::uint32_t k = 0; k < frame.count; ++k) {
    if (!is_point_landmark(frame.items[k].type)) continue;
    if (pick-- == 0) return pose_from_detection(model, data, frame.items[k], compass);
  }
  return random_pose(model, data, compass);
}

void resample(LocalizationData& data, std::size_t inject, const LocalizationModel& model,
              const DetectionFrame& frame, const CompassReading* compass) noexcept {
  const std::size_t n = data.particles.size();
  // Low variance: one random offset, n equally spaced pointers into the cumulative weights.
  const double step = 1.0 / static_cast<double>(n);
  double u = data.rng.uniform() * step;
  double cumulative = std::exp(data.particles[0].log_w);
  std::size_t i = 0;
  for (std::size_t m = 0; m < n; ++m) {
    while (u > cumulative && i + 1 < n) cumulative += std::exp(data.particles[++i].log_w);
    data.resampled[m] = data.particles[i];
    u += step;
  }
  data.particles.swap(data.resampled);
  for (std::size_t k = 0; k < inject; ++k) {
    const std::size_t j = static_cast<std::size_t>(data.rng.uniform() * static_cast<double>(n));
    data.particles[std::min(j, n - 1)].pose = injected_pose(model, data, frame, compass);
  }
  set_uniform_weights(data);
  ++data.resamples;
}

}  // namespace

LocalizationData::LocalizationData(const LocalizationModel& model, std::uint64_t seed) : rng(seed) {
  const int n = model.config.particles;
  if (n < 10 || n > 100000)
    throw std::invalid_argument("localization: particles = " + std::to_string(n) +
                                " outside 10..100000; set `particles:` in the localization config");
  particles.resize(static_cast<std::size_t>(n));
  resampled.resize(particles.size());
  for (std::size_t t = 0; t < kLandmarkTypes; ++t) {
    type_begin[t] = landmarks.size();
    for (const Landmark& lm : model.field.landmarks_of(static_cast<LandmarkType>(t)))
      landmarks.emplace_back(lm);
  }
  type_begin[kLandmarkTypes] = landmarks.size();
  for (const LineSegment& line : model.field.lines()) lines.emplace_back(line);
  mode_scratch.resize(model.field, model.config.modes, model.config.outside_margin_m + 1.0,
                      particles.size());
  init_uniform(model, *this);
}

void init_uniform(const LocalizationModel& model, LocalizationData& data) noexcept {
  for (Particle& p : data.particles) p.pose = random_pose(model, data, nullptr);
  set_uniform_weights(data);
  data.w_slow = data.w_fast = 0.0;
}

void init_around(const LocalizationModel& model, LocalizationData& data, const FieldPose& pose,
                 double sigma_xy_m, double sigma_theta_rad) noexcept {
  (void)model;
  for (Particle& p : data.particles)
    p.pose = {pose.x_m + sigma_xy_m * data.rng.normal(), pose.y_m + sigma_xy_m * data.rng.normal(),
              wrap_angle(pose.theta_rad + sigma_theta_rad * data.rng.normal())};
  set_uniform_weights(data);
  data.w_slow = data.w_fast = 0.0;
}

void predict_particles(const LocalizationModel& model, LocalizationData& data,
                       const OdometryIncrement& u) noexcept {
  for (Particle& p : data.particles) sample_motion(model.config.motion, u, p.pose, data.rng);
}

void correct_particles(const LocalizationModel& model, LocalizationData& data,
                       const DetectionFrame& detections, const CompassReading& compass) noexcept {
  const LocalizationConfig& cfg = model.config;
  PreparedDetection prepared[DetectionFrame::kCapacity];
  std::size_t nd = 0;
  for (std::uint32_t k = 0; k < detections.count && k < DetectionFrame::kCapacity; ++k) {
    const Detection& d = detections.items[k];
    if (d.type == LandmarkType::ball) continue;  // the ball moves: no information on the pose
    prepared[nd++] = prepare_detection(d, cfg.observations[static_cast<std::size_t>(d.type)]);
  }
  const bool use_compass = cfg.compass.use && compass.valid;
  const std::size_t factors = nd + (use_compass ? 1 : 0);
  if (factors == 0) return;

  const double hl = model.field.half_length_m() + cfg.outside_margin_m;
  const double hw = model.field.half_width_m() + cfg.outside_margin_m;
  const double log_outside = std::log(cfg.outside_weight);
  double max_lw = -std::numeric_limits<double>::infinity();
  for (Particle& p : data.particles) {
    const PoseTrig pose(p.pose);
    double lw = p.log_w;
    double log_detections = 0.0;
    for (std::size_t k = 0; k < nd; ++k)
      log_detections += detection_log_factor(model, data, prepared[k], pose);
    lw += cfg.observation_discount * log_detections;
    if (use_compass)
      lw += safe_log(
          mixture(cfg.compass.outlier,
                  compass_log_likelihood(cfg.compass, compass.heading_rad, p.pose.theta_rad)));
    if (std::abs(p.pose.x_m) > hl || std::abs(p.pose.y_m) > hw) lw += log_outside;
    p.log_w = lw;
    max_lw = std::max(max_lw, lw);
  }
  // Normalise; the weights before were normalised, so the sum is the update's mean likelihood.
  double sum = 0.0;
  for (const Particle& p : data.particles) sum += std::exp(p.log_w - max_lw);
  const double log_sum = max_lw + std::log(sum);
  double sum_sq = 0.0;
  for (Particle& p : data.particles) {
    p.log_w -= log_sum;
    const double w = std::exp(p.log_w);
    sum_sq += w * w;
  }
  // Recovery: averages of the per-observation mean likelihood.
  const double l = std::exp(log_sum / static_cast<double>(factors));
  const RecoveryParams& r = cfg.recovery;
  const bool first = data.w_slow <= 0.0;
  if (first) {
    data.w_slow = data.w_fast = l;
  } else {
    data.w_slow += r.alpha_slow * (l - data.w_slow);
    data.w_fast += r.alpha_fast * (l - data.w_fast);
  }
  // A collapse (the fast average below the slow one by more than min_injection) injects and
  // resamples now; otherwise min_injection is injected whenever the weights call for resampling,
  // so a few fresh hypotheses keep arriving without resampling every frame (each resampling lets
  // one of two equally likely modes drift away).
  const double collapse = std::min(1.0 - data.w_fast / data.w_slow, r.max_injection);
  const double ess = 1.0 / sum_sq;
  const std::size_t n = data.particles.size();
  const bool due = ess < cfg.ess_fraction * static_cast<double>(n);
  double injection = 0.0;
  if (first)
    injection = r.max_injection;  // started knowing nothing: seed hypotheses from the detections
  else if (collapse >= r.min_injection && collapse > 0.0)
    injection = collapse;
  else if (due)
    injection = r.min_injection;
  const auto inject = static_cast<std::size_t>(injection * static_cast<double>(n));
  data.estimate.injected_fraction = static_cast<double>(inject) / static_cast<double>(n);
  if (inject > 0 || due)
    resample(data, inject, model, detections, use_compass ? &compass : nullptr);
}

void estimate_pose(const LocalizationModel& model, LocalizationData& data, double t_s) noexcept {
  const std::size_t count =
      find_modes(model.config.modes, data.particles, data.mode_scratch, data.modes);
  LocalizationEstimate& e = data.estimate;
  e.t_s = t_s;
  e.modes = static_cast<std::uint32_t>(count);
  for (std::size_t k = 0; k < LocalizationEstimate::kModes; ++k) {
    e.mode_poses[k] = k < count ? data.modes[k].pose : FieldPose{};
    e.mode_weights[k] = k < count ? data.modes[k].weight : 0.0;
  }
  if (count > 0) {
    e.pose = data.modes[0].pose;
    e.covariance = data.modes[0].covariance;
    e.confidence = data.modes[0].weight;
  } else {
    e.confidence = 0.0;
  }
}

void update_localization(const LocalizationModel& model, LocalizationData& data,
                         const LocalizationInput& input) noexcept {
  predict_particles(model, data, input.odometry);
  correct_particles(model, data, input.detections, input.compass);
  estimate_pose(model, data, input.t_s);
  ++data.estimate.updates;
}

}  // namespace capstep::control
