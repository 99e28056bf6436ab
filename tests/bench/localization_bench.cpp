// One particle-filter update (predict, 10 detections with per-particle sampled or maximum-
// likelihood association, the compass, resampling, modes) for 1000 particles. Target: <= 1 ms on
// one core, so 30 Hz uses under 3 % of a core.
#include <benchmark/benchmark.h>

#include <string>

#include "control/localization/particle_filter.hpp"
#include "control/world/field_loader.hpp"

namespace {

using namespace capstep::control;

// Ten detections from a robot in its own half facing the opponent goal: posts, corners, T, mark,
// lines (noise-free; the cost does not depend on the values).
DetectionFrame ten_detections(const FieldModel& field, const FieldPose& pose) {
  DetectionFrame f;
  for (const Landmark& lm : field.landmarks())
    if (f.count < 7 && lm.position_in_field.x_m > 0) f.add(expected_detection(pose, lm));
  for (const LineSegment& line : field.lines()) {
    Detection d;
    if (f.count < 10 && expected_line_detection(pose, line, d)) f.add(d);
  }
  return f;
}

void BM_Update(benchmark::State& state) {
  static const FieldModel field =
      load_field_model(std::string(CAPSTEP_SOURCE_DIR) + "/config/field.yaml");
  LocalizationConfig cfg =
      load_localization_config(std::string(CAPSTEP_SOURCE_DIR) + "/config/localization.yaml");
  cfg.particles = static_cast<int>(state.range(0));
  cfg.association = state.range(1) ? Association::sampled : Association::max_likelihood;
  const LocalizationModel model{field, cfg};
  LocalizationData data(model, 1);
  const FieldPose pose{1.0, 0.5, 0.2};
  LocalizationInput in;
  in.detections = ten_detections(field, pose);
  in.compass = {true, pose.theta_rad};
  in.odometry = {0.01, 0.0, 0.005};
  init_around(model, data, pose, 0.3, 0.2);
  for (auto _ : state) {
    update_localization(model, data, in);
    benchmark::DoNotOptimize(data.estimate);
  }
  state.counters["detections"] = in.detections.count;
}
BENCHMARK(BM_Update)->Args({1000, 1})->Args({1000, 0})->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
