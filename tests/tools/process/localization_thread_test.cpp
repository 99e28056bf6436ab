// The robot process's localization feeder on its own: snapshots written as the loop writes them
// (every millisecond, leg odometry growing, the gait reset once on the way) reach the filter as
// increments that add up to the distance walked, and the compass reading is the snapshot's
// estimator heading. Real threads, 1.2 s.
#include "tools/process/localization_thread.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <string>
#include <thread>

#include "control/localization/compass_heading.hpp"
#include "control/world/field_loader.hpp"
#include "tools/process/localization_setup.hpp"

namespace capstep::tools {
namespace {

std::string shipped(const char* name) {
  return std::string(CAPSTEP_SOURCE_DIR) + "/config/" + name;
}

TEST(LocalizationThread, OdometryAcrossAGaitResetAddsUpAndTheCompassIsTheEstimatorHeading) {
  const control::FieldModel field = control::load_field_model(shipped("field.yaml"));
  control::LocalizationConfig config =
      control::load_localization_config(shipped("localization.yaml"));
  config.compass.field_heading_rad = 0.5;  // the field's +x axis 0.5 rad from north
  const control::LocalizationModel model{field, config};
  control::LocalizationRunConfig run =
      control::load_localization_run_config(shipped("localization_run.yaml"));
  run.rate_hz = 50.0;
  run.start_pose = {1.0, -0.5, 0.3};
  run.start_sigma_xy_m = 0.02;
  run.start_sigma_theta_rad = 0.02;

  rt::Mailbox<StateSnapshot> state;
  LocalizationThread thread(model, run, state, nullptr);
  thread.start();
  // The robot walks 0.25 m/s straight ahead for 1 s; at 0.5 s the gait restarts its odometry.
  StateSnapshot snap;
  snap.heading_valid = true;
  snap.heading_rad = control::expected_compass_heading(config.compass, run.start_pose.theta_rad);
  double walked_before_reset_m = 0.0;
  const auto t0 = std::chrono::steady_clock::now();
  for (int ms = 0; ms <= 1000; ++ms) {
    const double t = 1e-3 * ms;
    if (ms == 500) {
      walked_before_reset_m = 0.25 * t;
      snap.odometry_epoch = 1;
    }
    snap.record.t_s = t;
    snap.odometry = {0.25 * t - walked_before_reset_m, 0.0, 0.0};
    state.write(snap);
    std::this_thread::sleep_until(t0 + std::chrono::milliseconds(ms + 1));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(100));  // the last snapshot is read
  thread.stop();

  const LocalizationFeedReport r = thread.report();
  EXPECT_GE(r.inputs, 40u);
  EXPECT_EQ(r.dropped, 0u);
  EXPECT_EQ(r.updates, r.inputs);
  EXPECT_EQ(r.worker_allocations, 0u);
  EXPECT_FALSE(r.vision);
  EXPECT_EQ(r.detections, 0u);
  EXPECT_TRUE(r.compass_valid);
  EXPECT_EQ(r.compass_heading_rad, snap.heading_rad);
  control::LocalizationEstimate e;
  ASSERT_NE(thread.estimates().read(e), 0u);
  // 0.25 m along the start heading 0.3 rad: the odometry of both epochs, nothing lost or doubled.
  EXPECT_NEAR(e.pose.x_m, 1.0 + 0.25 * std::cos(0.3), 0.05);
  EXPECT_NEAR(e.pose.y_m, -0.5 + 0.25 * std::sin(0.3), 0.05);
  EXPECT_NEAR(e.pose.theta_rad, 0.3, 0.05);
}

TEST(LocalizationThread, TheRunConfigAndTheFlagsDecideWhetherItRuns) {
  control::LocalizationRunConfig run;
  run.in_simulation = true;
  run.on_robot = false;
  EXPECT_TRUE(localization_wanted(run, true, false, false));
  EXPECT_FALSE(localization_wanted(run, false, false, false));
  EXPECT_TRUE(localization_wanted(run, false, true, false));
  EXPECT_FALSE(localization_wanted(run, true, false, true));
}

}  // namespace
}  // namespace capstep::tools
