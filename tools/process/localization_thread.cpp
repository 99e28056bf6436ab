#include "tools/process/localization_thread.hpp"

#include <chrono>

#include "control/localization/motion_model.hpp"
#include "sim/field/simulated_perception.hpp"

namespace capstep::tools {
namespace {

control::FieldPose as_field_pose(const control::Pose2d& p) noexcept { return {p.x, p.y, p.yaw}; }

}  // namespace

LocalizationThread::LocalizationThread(const control::LocalizationModel& model,
                                       const control::LocalizationRunConfig& run,
                                       rt::Mailbox<StateSnapshot>& state,
                                       const SimulatedCamera* camera)
    : model_(model),
      run_(run),
      state_(state),
      worker_(model, run.seed, run.ring_capacity),
      rng_(run.seed + 1) {
  if (camera != nullptr) camera_ = *camera;
  report_.vision = camera_.has_value();
  worker_.init_around(run.start_pose, run.start_sigma_xy_m, run.start_sigma_theta_rad);
}

LocalizationThread::~LocalizationThread() { stop(); }

void LocalizationThread::start() {
  if (thread_.joinable()) return;
  worker_.start();
  thread_ = std::thread([this] { run(); });
}

void LocalizationThread::stop() {
  stop_.store(true, std::memory_order_release);
  if (thread_.joinable()) thread_.join();
  worker_.stop();
}

LocalizationFeedReport LocalizationThread::report() const {
  LocalizationFeedReport r = report_;
  r.dropped = worker_.dropped();
  r.updates = worker_.updates();
  r.worker_allocations = worker_.allocations_since_warmup();
  return r;
}

void LocalizationThread::fill_input(const StateSnapshot& snap) noexcept {
  // Odometry: the motion since the last read; a new epoch restarted it from zero where the robot
  // stood (the motion between the last read and the restart is lost, a few millimetres).
  const control::FieldPose odom = as_field_pose(snap.odometry);
  if (!have_odometry_ || snap.odometry_epoch != last_epoch_) {
    const control::FieldPose from = have_odometry_ ? control::FieldPose{} : odom;
    pending_ = control::chain(pending_, control::increment_between(from, odom));
    have_odometry_ = true;
  } else {
    pending_ = control::chain(pending_, control::increment_between(last_odometry_, odom));
  }
  last_odometry_ = odom;
  last_epoch_ = snap.odometry_epoch;

  input_.t_s = snap.record.t_s;
  input_.odometry = pending_;
  input_.compass = {snap.heading_valid, snap.heading_rad};
  input_.detections.count = 0;
  input_.detections.t_s = snap.record.t_s;
  report_.compass_valid = snap.heading_valid;
  report_.compass_heading_rad = input_.compass.heading_rad;
  report_.estimator_heading_rad = snap.heading_rad;
  if (camera_ && snap.has_truth) {
    const control::FieldPose truth =
        sim::world_to_field(camera_->placement, as_field_pose(snap.truth_in_world));
    const sim::PerceptionConfig& pc = *camera_->perception;
    sim::simulate_detections(model_.field, pc, truth, sim::camera_yaw(pc.camera, snap.record.t_s),
                             snap.record.t_s, rng_, input_.detections);
    report_.has_truth = true;
    report_.truth_in_field = truth;
    report_.detections += input_.detections.count;
  }
}

void LocalizationThread::run() noexcept {
  using clock = std::chrono::steady_clock;
  const auto period = std::chrono::duration_cast<clock::duration>(
      std::chrono::duration<double>(1.0 / run_.rate_hz));
  auto next = clock::now();
  std::uint64_t seen_version = 0;
  while (!stop_.load(std::memory_order_acquire)) {
    next += period;
    std::this_thread::sleep_until(next);
    StateSnapshot snap;
    const std::uint64_t v = state_.read(snap);
    if (v == 0 || v == seen_version) continue;  // the loop has not published (again) yet
    seen_version = v;
    fill_input(snap);
    ++report_.inputs;
    if (worker_.try_submit(input_)) pending_ = {};  // else: chained into the next input
  }
}

}  // namespace capstep::tools
