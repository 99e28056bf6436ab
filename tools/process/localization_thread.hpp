#pragma once
/// The robot process's localization: one thread at behaviour priority (the default SCHED_OTHER
/// policy, under the loop's SCHED_FIFO) that reads the loop's state mailbox at the localization
/// rate and feeds control::LocalizationWorker (its own thread, same priority):
///   loop -> state mailbox: the attitude estimator's heading, the gait's leg odometry and, on the
///           embedded simulation, the trunk's true pose
///   this -> worker ring (try_submit; a full ring drops the input, counted, and its odometry is
///           chained into the next): the odometry since the last input, the compass reading, and
///           in simulation the simulated camera's detections from the true pose (sim/field)
///   worker -> estimate mailbox: pose, covariance, modes, for the behaviours and the status line.
/// On the robot there is no vision yet: odometry and compass only. Nothing here touches the loop
/// beyond reading its mailbox; the worker allocates nothing after its first update.
#include <atomic>
#include <cstdint>
#include <optional>
#include <thread>

#include "control/localization/localization_run_config.hpp"
#include "control/localization/localization_worker.hpp"
#include "rt/mailbox.hpp"
#include "sim/field/field_placement.hpp"
#include "sim/field/perception_config.hpp"
#include "tools/process/loop_channels.hpp"

namespace capstep::tools {

/// The simulated camera: the perception's parameters and where the field lies in the world.
struct SimulatedCamera {
  const sim::PerceptionConfig* perception = nullptr;
  sim::FieldPlacement placement;
};

/// What the thread last fed and saw (read after stop()).
struct LocalizationFeedReport {
  std::uint64_t inputs = 0;              ///< inputs queued for the worker
  std::uint64_t dropped = 0;             ///< inputs the full ring refused
  std::uint64_t updates = 0;             ///< worker updates
  std::uint64_t worker_allocations = 0;  ///< after the worker's first update
  std::uint64_t detections = 0;          ///< simulated detections fed in all
  bool vision = false;  ///< detections fed (simulation); false: odometry and compass
  /// The last input's compass reading and the estimator heading of the snapshot it came from.
  bool compass_valid = false;
  double compass_heading_rad = 0.0, estimator_heading_rad = 0.0;
  bool has_truth = false;
  control::FieldPose truth_in_field;  ///< at the last input (simulation)
};

class LocalizationThread {
 public:
  /// Allocates the filter and its ring; the particles start around run.start_pose. `camera`
  /// null: no detections (the robot). `model` must outlive the thread.
  LocalizationThread(const control::LocalizationModel& model,
                     const control::LocalizationRunConfig& run, rt::Mailbox<StateSnapshot>& state,
                     const SimulatedCamera* camera);
  ~LocalizationThread();
  LocalizationThread(const LocalizationThread&) = delete;
  LocalizationThread& operator=(const LocalizationThread&) = delete;

  void start();
  /// Stops feeding, lets the worker finish what is queued, joins both.
  void stop();
  /// The latest estimate (any thread).
  const rt::Mailbox<control::LocalizationEstimate>& estimates() const noexcept {
    return worker_.estimates();
  }
  /// After stop().
  LocalizationFeedReport report() const;

 private:
  void run() noexcept;
  /// One input from `snap` into input_.
  void fill_input(const StateSnapshot& snap) noexcept;

  const control::LocalizationModel& model_;
  control::LocalizationRunConfig run_;
  rt::Mailbox<StateSnapshot>& state_;
  std::optional<SimulatedCamera> camera_;
  control::LocalizationWorker worker_;
  control::LocalizationInput input_{};
  control::OdometryIncrement pending_{};  // odometry not yet delivered
  control::FieldPose last_odometry_;
  std::uint32_t last_epoch_ = 0;
  bool have_odometry_ = false;
  control::FilterRng rng_;
  LocalizationFeedReport report_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace capstep::tools
