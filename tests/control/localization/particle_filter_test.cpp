// The particle filter on hand-made scenes: association of ambiguous detections (maximum
// likelihood picks the nearest candidate, sampling spreads in proportion to the likelihoods),
// convergence from nothing known onto a fixed pose on a fixed seed, the compass removing the
// symmetric field's mirrored mode in the paper's Figure 2 corner scene, and an update that does
// not allocate.
#include "control/localization/particle_filter.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "rt/allocation_counter.hpp"
#include "tests/control/localization/test_scene.hpp"

namespace capstep::control {
namespace {

using test::shipped_field;
using test::shipped_localization;
using test::visible_scene;

constexpr double kPi = std::numbers::pi;
// In front of the opponent goal's left corner, facing it: lines, L-corners, a T and a goal post.
constexpr FieldPose kCorner{3.0, 1.6, 0.35};

double heading_error(double a, double b) { return std::abs(std::remainder(a - b, 2 * kPi)); }

LocalizationInput standing(const FieldPose& pose, bool compass) {
  LocalizationInput in;
  in.detections = visible_scene(pose);
  in.compass = {compass, pose.theta_rad};  // the field's heading and declination are 0
  return in;
}

LocalizationEstimate run_scene(LocalizationConfig cfg, bool compass, int frames,
                               std::uint64_t seed) {
  cfg.compass.use = compass;
  const LocalizationModel model{shipped_field(), cfg};
  LocalizationData data(model, seed);
  const LocalizationInput in = standing(kCorner, compass);
  for (int f = 0; f < frames; ++f) update_localization(model, data, in);
  return data.estimate;
}

TEST(ParticleFilter, TheCornerSceneSeesLinesCornersAndAPost) {
  const DetectionFrame f = visible_scene(kCorner);
  int posts = 0, corners = 0, lines = 0;
  for (std::uint32_t i = 0; i < f.count; ++i) {
    posts += f.items[i].type == LandmarkType::goal_post;
    corners += f.items[i].type == LandmarkType::l_corner;
    lines += f.items[i].type == LandmarkType::line;
  }
  EXPECT_EQ(posts, 1);
  EXPECT_GE(corners, 2);
  EXPECT_GE(lines, 1);
}

TEST(ParticleFilter, MaximumLikelihoodAssociatesTheNearestPostAndSamplingSpreads) {
  // The post at (4.5, 1.3) seen exactly from (2.5, 0.3, 0): the post at (4.5, -1.3) fits worse
  // but is a candidate too.
  // A wide bearing noise makes both posts plausible; no discount, so the factor is the mixture.
  LocalizationConfig cfg = shipped_localization();
  cfg.particles = 10;
  cfg.observation_discount = 1.0;
  cfg.observations[1].sigma_bearing_rad = 0.7;
  const FieldPose pose{2.5, 0.3, 0.0};
  DetectionFrame frame;
  frame.add(expected_detection(pose, shipped_field().landmarks_of(LandmarkType::goal_post)[0]));
  const PreparedDetection d = prepare_detection(frame.items[0], cfg.observations[1]);
  const auto posts = shipped_field().landmarks_of(LandmarkType::goal_post);
  double l_near = 0.0, l_far = 0.0;
  for (const Landmark& lm : posts) {
    const double l = std::exp(landmark_log_likelihood(d, PoseTrig(pose), PreparedLandmark(lm)));
    if (lm.position_in_field.x_m > 0 && lm.position_in_field.y_m > 0) l_near = l;
    if (lm.position_in_field.x_m > 0 && lm.position_in_field.y_m < 0) l_far = l;
  }
  ASSERT_GT(l_near, l_far);
  ASSERT_GT(l_far, 1e-3);
  const double outlier = cfg.observations[1].outlier;
  // ML: every particle at `pose` gets the near post's factor. Sampled: the expected factor is
  // sum l_i^2 / sum l_i over the candidates.
  auto factor_of = [&](Association a, int draws, double& mean) {
    cfg.association = a;
    const LocalizationModel model{shipped_field(), cfg};
    LocalizationData data(model, 3);
    mean = 0.0;
    for (int k = 0; k < draws; ++k) {
      // Identical particles: normalising hides the factor, but the first update's w_fast is the
      // update's mean per-observation likelihood, i.e. the mean factor over the particles.
      for (Particle& p : data.particles) p = {pose, -std::log(10.0)};
      data.w_slow = data.w_fast = 0.0;
      correct_particles(model, data, frame, {});
      mean += data.w_fast / draws;
    }
  };
  double ml = 0.0, sampled = 0.0;
  factor_of(Association::max_likelihood, 1, ml);
  EXPECT_NEAR(ml, mixture(outlier, std::log(l_near)), 1e-9);
  factor_of(Association::sampled, 400, sampled);
  double sum = 0.0, sum_sq = 0.0;
  for (const Landmark& lm : posts) {
    const double l = std::exp(landmark_log_likelihood(d, PoseTrig(pose), PreparedLandmark(lm)));
    sum += l;
    sum_sq += l * l;
  }
  EXPECT_NEAR(sampled, outlier + (1 - outlier) * sum_sq / sum, 0.01);
  EXPECT_LT(sampled, ml);
}

TEST(ParticleFilter, ConvergesOnAKnownPoseFromNothingKnownOnAFixedSeed) {
  // Facing the opponent goal from the penalty area's front: posts, T-junctions, corners, a
  // penalty mark; the compass tells the halves apart.
  const FieldPose truth{2.0, 0.4, 0.1};
  LocalizationConfig cfg = shipped_localization();
  cfg.particles = 600;
  const LocalizationModel model{shipped_field(), cfg};
  LocalizationData data(model, 11);
  const LocalizationInput in = standing(truth, true);
  for (int f = 0; f < 25; ++f) update_localization(model, data, in);
  const LocalizationEstimate& e = data.estimate;
  EXPECT_EQ(e.modes, 1u);
  EXPECT_GT(e.confidence, 0.8);
  // Within 0.15 m and 0.1 rad, and within three of the published standard deviations.
  const double sx = std::sqrt(e.covariance[0]), sy = std::sqrt(e.covariance[4]);
  const double st = std::sqrt(e.covariance[8]);
  EXPECT_LT(std::abs(e.pose.x_m - truth.x_m), std::min(0.15, 3 * sx)) << sx;
  EXPECT_LT(std::abs(e.pose.y_m - truth.y_m), std::min(0.15, 3 * sy)) << sy;
  EXPECT_LT(heading_error(e.pose.theta_rad, truth.theta_rad), std::min(0.1, 3 * st)) << st;
  EXPECT_LT(sx, 0.15);
  EXPECT_LT(sy, 0.15);
  EXPECT_EQ(e.updates, 25u);
}

TEST(ParticleFilter, CompassRemovesTheMirroredModeOfTheCornerScene) {
  LocalizationConfig cfg = shipped_localization();
  cfg.particles = 1000;
  const FieldPose mirror{-kCorner.x_m, -kCorner.y_m, kCorner.theta_rad + kPi};
  auto near = [](const FieldPose& a, const FieldPose& b) {
    return std::hypot(a.x_m - b.x_m, a.y_m - b.y_m) < 0.2 &&
           heading_error(a.theta_rad, b.theta_rad) < 0.1;
  };
  // One second standing (10 frames) on seed 13: both hypotheses hold weight. (A set standing
  // longer lets one of them drift away, either with equal odds: sim/field/corner_scene.hpp.)
  const LocalizationEstimate without = run_scene(cfg, false, 10, 13);
  ASSERT_EQ(without.modes, 2u);
  const bool first_true = near(without.mode_poses[0], kCorner);
  EXPECT_TRUE(near(without.mode_poses[first_true ? 1 : 0], mirror));
  EXPECT_TRUE(near(without.mode_poses[first_true ? 0 : 1], kCorner));
  EXPECT_GT(without.mode_weights[1], 0.25) << "two equally valid hypotheses";

  const LocalizationEstimate with = run_scene(cfg, true, 10, 13);
  EXPECT_EQ(with.modes, 1u);
  EXPECT_TRUE(near(with.pose, kCorner));
  EXPECT_GT(with.confidence, 0.9);
}

TEST(ParticleFilter, AnUpdateAfterStartUpDoesNotAllocate) {
  LocalizationConfig cfg = shipped_localization();
  const LocalizationModel model{shipped_field(), cfg};
  LocalizationData data(model, 2);
  LocalizationInput in = standing(kCorner, true);
  in.odometry = {0.02, 0.0, 0.01};
  update_localization(model, data, in);  // warm-up
  rt::AllocationScope scope;
  for (int f = 0; f < 20; ++f) update_localization(model, data, in);
  init_uniform(model, data);
  update_localization(model, data, in);
  EXPECT_EQ(scope.allocations(), 0u);
  EXPECT_GT(data.resamples, 0u);
}

TEST(ParticleFilter, TooFewParticlesIsAClearError) {
  LocalizationConfig cfg = shipped_localization();
  cfg.particles = 3;
  const LocalizationModel model{shipped_field(), cfg};
  try {
    LocalizationData data(model, 1);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("set `particles:`"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace capstep::control
