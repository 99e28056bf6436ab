#include "sim/field/corner_scene.hpp"

#include <cmath>
#include <numbers>

#include "sim/field/simulated_perception.hpp"

namespace capstep::sim {

CornerSceneResult run_corner_scene(const control::FieldModel& field,
                                   const control::LocalizationConfig& localization,
                                   const PerceptionConfig& perception, bool use_compass,
                                   std::uint64_t seed, int frames, const control::FieldPose& pose) {
  control::LocalizationConfig cfg = localization;
  cfg.compass.use = use_compass;
  const control::LocalizationModel model{field, cfg};
  control::LocalizationData data(model, seed);
  control::FilterRng sensing(seed ^ 0xc0ffeeULL);
  const double dt = 1.0 / perception.camera.frame_rate_hz;
  control::LocalizationInput input;  // standing: zero odometry, the head looking straight ahead
  CornerSceneResult r;
  for (int f = 0; f < frames; ++f) {
    input.t_s = (f + 1) * dt;
    simulate_detections(field, perception, pose, 0.0, input.t_s, sensing, input.detections);
    input.compass = simulate_compass(perception.compass, pose.theta_rad, sensing);
    control::update_localization(model, data, input);
  }
  r.particles = data.particles;
  r.estimate = data.estimate;
  r.last_frame = input.detections;
  return r;
}

CornerSceneStats run_corner_scenes(const control::FieldModel& field,
                                   const control::LocalizationConfig& localization,
                                   const PerceptionConfig& perception, std::uint64_t seed, int runs,
                                   int frames) {
  CornerSceneStats s;
  s.runs = runs;
  const control::FieldPose& truth = kCornerScenePose;
  for (int k = 0; k < runs; ++k) {
    const std::uint64_t run_seed = seed + static_cast<std::uint64_t>(k);
    const CornerSceneResult without =
        run_corner_scene(field, localization, perception, false, run_seed, frames);
    double true_half = 0.0;
    for (const control::Particle& p : without.particles)
      if (p.pose.x_m * truth.x_m + p.pose.y_m * truth.y_m > 0.0) true_half += std::exp(p.log_w);
    if (without.estimate.modes >= 2) {
      ++s.two_modes_without;
      if (s.first_two_mode_seed == 0) s.first_two_mode_seed = run_seed;
    }
    s.mirror_heavier_without += true_half < 0.5 ? 1 : 0;
    const CornerSceneResult with =
        run_corner_scene(field, localization, perception, true, run_seed, frames);
    const bool at_truth = control::pose_within(with.estimate.pose, truth, 0.3, 0.1745);
    s.one_true_mode_with += with.estimate.modes == 1 && at_truth ? 1 : 0;
  }
  return s;
}

}  // namespace capstep::sim
