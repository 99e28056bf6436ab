#include "sim/field/localization_trial.hpp"

#include <cmath>
#include <numbers>

#include "control/localization/particle_filter.hpp"
#include "sim/field/kinematic_walker.hpp"
#include "sim/field/simulated_perception.hpp"

namespace capstep::sim {

TrialResult run_localization_trial(const control::FieldModel& field,
                                   const control::LocalizationConfig& localization,
                                   const PerceptionConfig& perception, const TrialSpec& spec) {
  // Separate streams: the world (walk, detections, compass) from the seed alone, the filter's
  // from the seed and a constant, so variants of the filter see the same world.
  KinematicWalker walker(field, perception.walker, spec.seed);
  control::FilterRng sensing(spec.seed ^ 0x5eed5eed5eedULL);
  walker.reset(walker.random_pose());
  const control::LocalizationModel model{field, localization};
  control::LocalizationData data(model, spec.seed ^ 0xf11e7ULL);

  const double dt = 1.0 / perception.camera.frame_rate_hz;
  const auto frames = static_cast<long>(std::floor(spec.duration_s / dt + 1e-9));
  TrialResult r;
  r.samples.reserve(static_cast<std::size_t>(frames));
  control::LocalizationInput input;
  bool kidnapped = false;
  long last_wrong = -1;
  const long kidnap_frame = spec.kidnap ? static_cast<long>(std::floor(spec.kidnap_at_s / dt)) : -1;
  for (long f = 0; f < frames; ++f) {
    const double t = static_cast<double>(f + 1) * dt;
    input.t_s = t;
    input.odometry = walker.walk(dt);
    if (spec.kidnap && !kidnapped && f >= kidnap_frame) {
      walker.teleport(walker.random_pose());
      kidnapped = true;
    }
    simulate_detections(field, perception, walker.pose(), camera_yaw(perception.camera, t), t,
                        sensing, input.detections);
    input.compass = simulate_compass(perception.compass, walker.pose().theta_rad, sensing);
    control::update_localization(model, data, input);

    const control::FieldPose& truth = walker.pose();
    const control::FieldPose& est = data.estimate.pose;
    TrialSample s;
    s.t_s = t;
    s.position_error_m = std::hypot(est.x_m - truth.x_m, est.y_m - truth.y_m);
    s.heading_error_rad = std::abs(control::wrap_angle(est.theta_rad - truth.theta_rad));
    s.modes = data.estimate.modes;
    const bool valid = data.estimate.modes > 0;
    s.correct = valid && control::pose_within(est, truth, spec.position_tolerance_m,
                                              spec.heading_tolerance_rad);
    s.mirrored =
        valid && control::pose_within(est, control::mirrored(truth), spec.position_tolerance_m,
                                      spec.heading_tolerance_rad);
    if (!s.correct || (spec.kidnap && f < kidnap_frame)) last_wrong = f;
    r.samples.push_back(s);
  }
  if (!r.samples.empty()) {
    const TrialSample& end = r.samples.back();
    r.correct_at_end = end.correct;
    r.mirrored_at_end = end.mirrored;
    r.final_position_error_m = end.position_error_m;
    r.final_heading_error_rad = end.heading_error_rad;
    if (end.correct) {
      const double start = spec.kidnap ? static_cast<double>(kidnap_frame) * dt : 0.0;
      r.convergence_s = r.samples[static_cast<std::size_t>(last_wrong + 1)].t_s - start;
    }
  }
  return r;
}

}  // namespace capstep::sim
