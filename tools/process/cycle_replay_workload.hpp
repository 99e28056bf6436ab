#pragma once
/// The robot's control cycle as a `capstep latency` workload: RobotCycle::update (attitude
/// estimation, kinematics, CoM in the support frame, capture-step controller, learner, gait, leg
/// IK) on sensor frames recorded beforehand from the simulated robot stepping on the spot under
/// pushes, so the loop times the cycle's real compute without a simulation in it.
///
/// Construction records (allocates, runs the simulation); run_cycle() replays the frames in a
/// ring and is allocation-free. At each wrap the cycle restarts (reset, walking again), so the
/// replayed stamps never run backwards inside one pass.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "control/balance/balance_config.hpp"
#include "control/cycle/robot_cycle.hpp"
#include "control/model/robot_model.hpp"
#include "drivers/hardware_interface.hpp"
#include "rt/latency_probe.hpp"
#include "tools/data_files.hpp"

namespace capstep::tools {

struct CycleReplayOptions {
  RobotFiles files;
  double record_s = 5.0;       ///< simulated seconds recorded (one frame per control period)
  double push_every_s = 1.5;   ///< a lateral push this often while recording
  double push_n_s = 3.0;       ///< its impulse, alternating in sign
  std::uint64_t seed = 1;
};

class CycleReplayWorkload final : public rt::LatencyWorkload {
 public:
  /// Loads the model and configs (errors name the file) and records the frames.
  explicit CycleReplayWorkload(const CycleReplayOptions& options);
  void run_cycle(std::uint64_t cycle) noexcept override;

  std::size_t frames() const noexcept { return frames_.size(); }
  std::uint64_t falls_while_recording() const noexcept { return falls_; }
  std::uint64_t steps_replayed() const noexcept { return steps_; }

 private:
  control::RobotModel model_;
  control::BalanceConfig balance_;
  std::vector<SensorFrame> frames_;
  control::RobotCycle cycle_;
  ActuatorCommand command_;
  std::uint64_t falls_ = 0;
  std::uint64_t steps_ = 0;
};

}  // namespace capstep::tools
