// The simulated perception and walker: without noise the detections are exactly the landmarks in
// view (distance and bearing by trigonometry), misses follow the configured rate, the compass
// adds the field's heading and the bias; the walker's odometry integrates to its true motion when
// noise-free, and it stays on the field. config/perception.yaml loads; its errors are named.
#include "sim/field/simulated_perception.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <regex>
#include <stdexcept>
#include <string>

#include "control/localization/motion_model.hpp"
#include "control/world/field_loader.hpp"
#include "sim/field/kinematic_walker.hpp"

namespace capstep::sim {
namespace {

using control::LandmarkType;

const control::FieldModel& field() {
  static const control::FieldModel f =
      control::load_field_model(std::string(CAPSTEP_SOURCE_DIR) + "/config/field.yaml");
  return f;
}

PerceptionConfig shipped() {
  return load_perception_config(std::string(CAPSTEP_SOURCE_DIR) + "/config/perception.yaml");
}

PerceptionConfig noise_free() {
  PerceptionConfig p = shipped();
  p.detections = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
  p.compass.sigma_rad = 0.0;
  p.walker.odometry_scale_sigma = 0.0;
  p.walker.odometry_sigma_per_m = 0.0;
  return p;
}

TEST(SimulatedPerception, NoiseFreeDetectionsAreTheLandmarksInView) {
  const PerceptionConfig p = noise_free();
  control::FilterRng rng(1);
  control::DetectionFrame frame;
  // At the centre spot facing the opponent goal: both X-crossings (+-90 deg) are outside a 90 deg
  // view; the penalty mark at 2.4 m is straight ahead; the far posts at 4.68 m are in view.
  simulate_detections(field(), p, {0.0, 0.0, 0.0}, 0.0, 0.0, rng, frame);
  int marks = 0, posts = 0, crossings = 0;
  for (std::uint32_t i = 0; i < frame.count; ++i) {
    const control::Detection& d = frame.items[i];
    EXPECT_LE(std::abs(d.bearing_rad), 0.5 * p.camera.fov_rad + 1e-12);
    if (d.type == LandmarkType::penalty_mark) {
      ++marks;
      EXPECT_NEAR(d.distance_m, 2.4, 1e-12);
      EXPECT_NEAR(d.bearing_rad, 0.0, 1e-12);
    }
    if (d.type == LandmarkType::goal_post) {
      ++posts;
      EXPECT_NEAR(d.distance_m, std::hypot(4.5, 1.3), 1e-12);
      EXPECT_NEAR(std::abs(d.bearing_rad), std::atan2(1.3, 4.5), 1e-12);
    }
    crossings += d.type == LandmarkType::x_crossing;
  }
  EXPECT_EQ(marks, 1);
  EXPECT_EQ(posts, 2);
  EXPECT_EQ(crossings, 0);
  // Turning the head left by 90 deg brings the crossing at (0, 0.75) into view.
  simulate_detections(field(), p, {0.0, 0.0, 0.0}, std::numbers::pi / 2, 0.0, rng, frame);
  crossings = 0;
  for (std::uint32_t i = 0; i < frame.count; ++i)
    crossings += frame.items[i].type == LandmarkType::x_crossing;
  EXPECT_EQ(crossings, 1);
}

TEST(SimulatedPerception, MissesFollowTheRateAndTheCompassItsModel) {
  PerceptionConfig p = noise_free();
  p.detections.miss_rate = 0.3;
  control::FilterRng rng(4);
  control::DetectionFrame frame;
  int seen = 0;
  const int frames = 2000;
  for (int i = 0; i < frames; ++i) {
    simulate_detections(field(), p, {0.0, 0.0, 0.0}, 0.0, 0.0, rng, frame);
    for (std::uint32_t k = 0; k < frame.count; ++k)
      seen += frame.items[k].type == LandmarkType::penalty_mark;
  }
  EXPECT_NEAR(static_cast<double>(seen) / frames, 0.7, 0.04);
  p.compass.field_heading_rad = 0.5;
  p.compass.declination_rad = 0.1;
  p.compass.bias_rad = 0.05;
  EXPECT_NEAR(simulate_compass(p.compass, 1.0, rng).heading_rad, 1.0 + 0.5 - 0.1 + 0.05, 1e-12);
}

TEST(KinematicWalker, NoiseFreeOdometryIntegratesToTheTrueMotionAndStaysOnTheField) {
  const PerceptionConfig p = noise_free();
  KinematicWalker walker(field(), p.walker, 3);
  walker.reset({0.0, 0.0, 0.0});
  control::FieldPose dead_reckoned = walker.pose();
  for (int f = 0; f < 600; ++f) {  // 60 s
    dead_reckoned = control::compose(dead_reckoned, walker.walk(0.1));
    EXPECT_LT(std::abs(walker.pose().x_m), field().half_length_m() + 0.5);
    EXPECT_LT(std::abs(walker.pose().y_m), field().half_width_m() + 0.5);
  }
  EXPECT_NEAR(dead_reckoned.x_m, walker.pose().x_m, 1e-9);
  EXPECT_NEAR(dead_reckoned.y_m, walker.pose().y_m, 1e-9);
  EXPECT_GT(std::hypot(walker.pose().x_m, walker.pose().y_m), 0.1) << "it walked";
}

TEST(PerceptionConfig, ErrorsNameFileLineAndKey) {
  const std::string text = "camera: {fov_deg: 90}\n";
  try {
    perception_config_from_string(text, "config/perception.yaml");
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("config/perception.yaml:1: detections: missing key"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace capstep::sim
