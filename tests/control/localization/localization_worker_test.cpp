// The localization under the threading it runs with: a producer thread (standing in for the
// loop's odometry and the perception) feeds inputs through the SPSC ring, the worker thread
// updates the filter and publishes to the mailbox, a reader thread polls the mailbox like a
// behaviour. The estimate converges, every input is processed in order, and the worker does not
// allocate after its first update.
#include "control/localization/localization_worker.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <numbers>
#include <thread>

#include "control/localization/motion_model.hpp"
#include "tests/control/localization/test_scene.hpp"

namespace capstep::control {
namespace {

TEST(LocalizationWorker, ConvergesThroughTheChannelsWithoutAllocating) {
  LocalizationConfig cfg = test::shipped_localization();
  cfg.particles = 500;
  const LocalizationModel model{test::shipped_field(), cfg};
  LocalizationWorker worker(model, 9, 8, std::chrono::microseconds(200));
  worker.start();

  // The robot walks forward slowly towards the opponent goal; odometry is exact.
  const int frames = 60;
  std::atomic<bool> producer_done{false};
  std::thread producer([&] {
    FieldPose truth{1.0, 0.3, 0.05};
    OdometryIncrement pending{};
    for (int f = 0; f < frames; ++f) {
      const OdometryIncrement step{0.01, 0.0, 0.0};
      truth = compose(truth, step);
      pending = chain(pending, step);
      LocalizationInput in;
      in.t_s = 0.1 * (f + 1);
      in.odometry = pending;
      in.detections = test::visible_scene(truth);
      in.compass = {true, truth.theta_rad};
      // A full ring: keep the odometry for the next try, as the contract says.
      while (!worker.try_submit(in)) std::this_thread::yield();
      pending = {};
    }
    producer_done.store(true);
  });
  std::uint64_t last_version = 0, versions_seen = 0;
  std::thread reader([&] {
    LocalizationEstimate e;
    while (!producer_done.load() || worker.updates() < static_cast<std::uint64_t>(frames)) {
      const std::uint64_t v = worker.estimates().read(e);
      if (v != last_version) {
        EXPECT_GE(v, last_version);
        last_version = v;
        ++versions_seen;
      }
      std::this_thread::sleep_for(std::chrono::microseconds(300));
    }
  });
  producer.join();
  reader.join();
  worker.stop();

  EXPECT_EQ(worker.updates(), static_cast<std::uint64_t>(frames));
  EXPECT_GT(versions_seen, 0u);
  LocalizationEstimate e;
  ASSERT_EQ(worker.estimates().read(e), static_cast<std::uint64_t>(frames));
  EXPECT_EQ(e.updates, static_cast<std::uint64_t>(frames));
  const FieldPose truth{1.0 + 0.01 * frames, 0.3, 0.05};
  EXPECT_NEAR(e.pose.x_m, truth.x_m, 0.15);
  EXPECT_NEAR(e.pose.y_m, truth.y_m, 0.15);
  EXPECT_NEAR(std::remainder(e.pose.theta_rad - truth.theta_rad, 2 * std::numbers::pi), 0.0, 0.08);
  EXPECT_EQ(worker.allocations_since_warmup(), 0u);
}

}  // namespace
}  // namespace capstep::control
