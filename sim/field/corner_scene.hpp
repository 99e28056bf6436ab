#pragma once
/// The paper's Figure 2 situation: the robot stands in a field corner, its head still, and sees
/// field lines, L-corners and a goal post. The filter starts with nothing known (particles
/// uniform) and updates from `frames` frames of that scene; without the compass the symmetric
/// field leaves two equally likely hypotheses (the true pose and its mirror), with it one.
/// A finite particle set standing still keeps both only for a while: each resampling lets the
/// two modes' shares drift, so after some seconds one of them (either, with equal odds) is gone.
/// run_corner_scenes() therefore counts over many seeds.
#include <cstdint>
#include <vector>

#include "control/localization/localization_config.hpp"
#include "control/localization/particle_filter.hpp"
#include "sim/field/perception_config.hpp"

namespace capstep::sim {

/// The robot's pose in the scene: in front of the opponent goal's left corner, facing it.
inline constexpr control::FieldPose kCornerScenePose{3.0, 1.6, 0.35};

struct CornerSceneResult {
  std::vector<control::Particle> particles;  ///< the final distribution
  control::LocalizationEstimate estimate;
  control::DetectionFrame last_frame;  ///< what the robot saw last
};

/// Runs the scene with the compass used or not (the rest of `localization` as given).
CornerSceneResult run_corner_scene(const control::FieldModel& field,
                                   const control::LocalizationConfig& localization,
                                   const PerceptionConfig& perception, bool use_compass,
                                   std::uint64_t seed, int frames = 10,
                                   const control::FieldPose& pose = kCornerScenePose);

/// The scene over `runs` seeds (seed, seed + 1, ...), without and with the compass.
struct CornerSceneStats {
  int runs = 0;
  int two_modes_without = 0;       ///< runs ending with (at least) two modes, without the compass
  int mirror_heavier_without = 0;  ///< ... whose heavier half of the field is the mirrored one
  int one_true_mode_with = 0;      ///< runs with the compass ending with one mode at the true pose
  std::uint64_t first_two_mode_seed = 0;  ///< the first seed showing both modes (0: none)
};
CornerSceneStats run_corner_scenes(const control::FieldModel& field,
                                   const control::LocalizationConfig& localization,
                                   const PerceptionConfig& perception, std::uint64_t seed, int runs,
                                   int frames = 10);

}  // namespace capstep::sim
