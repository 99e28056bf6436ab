#pragma once
/// The robot's control cycle closed over the simulated robot in lockstep, as `capstep identify`,
/// the push experiment and the recorded latency workload run it. Builds the simulation from the
/// control model and the simulator config, sim::SimulatedHardware over it (one control period,
/// 1 / the servo rate, per write) and control::RobotCycle; each step() is one period of
///
///   read (the state at the end of the last period) -> RobotCycle::update -> write (physics
///   advances one period)
///
/// so a run is deterministic for a given seed. sense() and actuate() are the two halves, for a
/// caller that reads ground truth at the frame's time. The rig starts standing (the gait
/// stopped): cycle().set_walking(true) steps. Ground truth, for experiments and never for the
/// controller, through simulation() and true_lateral_state().
///
/// Construction allocates and throws on a bad model or config; step(), run_for(), sense(),
/// actuate(), true_lateral_state() and reset_after_fall() are loop functions: noexcept and
/// allocation-free.
#include <array>
#include <cstddef>
#include <cstdint>

#include <Eigen/Geometry>

#include "control/balance/balance_config.hpp"
#include "control/cycle/robot_cycle.hpp"
#include "control/model/robot_model.hpp"
#include "drivers/hardware_interface.hpp"
#include "sim/simulated_hardware.hpp"
#include "sim/simulation.hpp"

namespace capstep::sim {

/// The lateral CoM state in the frame of a support sole (not mirrored): y_m along the sole frame's
/// y axis turned horizontal, +y to the left of the sole.
struct LateralState {
  double y_m = 0.0;
  double ydot_m_s = 0.0;
};

/// Ground truth of the lateral CoM state relative to the gait's support sole, from the simulated
/// bodies (what the controller estimates from the IMU and the joint encoders). Works on any
/// Simulation of the model, lockstep or paced in real time.
class SupportSoleTruth {
 public:
  /// Resolves the simulated foot body and the sole frame of each foot of `model`; throws
  /// std::runtime_error when `sim` has no body for a foot link.
  SupportSoleTruth(const control::RobotModel& model, const Simulation& sim);

  /// The true CoM state in the frame of the sole under `support_sign` (+1 the right foot, -1 the
  /// left, as CycleRecord::support_sign): origin at the sole, z up, x the sole's x axis projected
  /// on the ground, y = z cross x (docs/push_experiment.md). Reads the state `sim` is in now.
  LateralState operator()(const Simulation& sim, int support_sign) const noexcept;

 private:
  std::array<std::size_t, 2> foot_body_{};          // simulated body of each foot, Foot order
  std::array<Eigen::Isometry3d, 2> X_foot_sole_{};  // sole frame in the foot body
};

class LockstepRig {
 public:
  /// `model` must outlive the rig; `balance` and `sim_config` are copied. The simulation is reset
  /// with `seed` (sensor noise and ODE's QuickStep reordering, sim/simulation.hpp). Throws
  /// std::runtime_error / std::invalid_argument on a model or config that does not fit.
  LockstepRig(const control::RobotModel& model, const control::BalanceConfig& balance,
              const SimConfig& sim_config, std::uint64_t seed);
  /// With the compliant actuation of `actuation` (control/actuation) in the cycle; its P gains
  /// must be the simulated servos' (sim/actuation_check.hpp).
  LockstepRig(const control::RobotModel& model, const control::BalanceConfig& balance,
              const control::ActuationConfig& actuation, const SimConfig& sim_config,
              std::uint64_t seed);
  LockstepRig(const LockstepRig&) = delete;
  LockstepRig& operator=(const LockstepRig&) = delete;

  /// One control period: sense() then actuate(); returns the cycle's record (valid until the next
  /// period).
  const control::CycleRecord& step() noexcept {
    const control::CycleRecord& r = sense();
    actuate();
    return r;
  }
  /// The first half of a period: reads the sensors and runs the cycle; the simulation is still at
  /// the frame's time (for ground truth aligned with the record's t_s).
  const control::CycleRecord& sense() noexcept;
  /// The second half: writes the command, physics advances one period.
  void actuate() noexcept { hardware_.write(command_, 0); }
  /// Steps round(duration_s / period) periods; false as soon as the robot falls (the rig then
  /// stands still in the fallen state until reset_after_fall()).
  bool run_for(double duration_s) noexcept;
  /// Whole control periods in `duration_s` (rounded to the nearest).
  long periods(double duration_s) const noexcept {
    return static_cast<long>(duration_s / cycle_.period_s() + 0.5);
  }

  /// True once the simulation detected a fall (sim/simulation.hpp), until a reset.
  bool fell() const noexcept { return simulation_.fall() != FallReason::none; }
  /// After a fall: the robot back in the standing pose (simulated time and noise streams continue)
  /// and the cycle back to standing (the learned table kept).
  void reset_after_fall() noexcept;
  /// Back to t = 0 standing with the streams reseeded with `seed`, and the cycle to standing.
  void reset(std::uint64_t seed) noexcept;

  /// Ground truth of the lateral CoM state in the frame of the gait's support sole of the last
  /// cycle (its CycleRecord::support_sign), read now: after step(), at the end of the period.
  LateralState true_lateral_state() const noexcept {
    return truth_(simulation_, cycle_.record().support_sign);
  }

  control::RobotCycle& cycle() noexcept { return cycle_; }
  const control::RobotCycle& cycle() const noexcept { return cycle_; }
  Simulation& simulation() noexcept { return simulation_; }
  const Simulation& simulation() const noexcept { return simulation_; }
  const SimulatedHardware& hardware() const noexcept { return hardware_; }
  /// The sensor frame of the last step() (what the cycle saw).
  const SensorFrame& frame() const noexcept { return frame_; }
  const ActuatorCommand& command() const noexcept { return command_; }
  double period_s() const noexcept { return cycle_.period_s(); }

 private:
  RobotDescription description_;
  Simulation simulation_;
  SimulatedHardware hardware_;
  control::RobotCycle cycle_;
  SupportSoleTruth truth_;
  SensorFrame frame_;
  ActuatorCommand command_;
};

}  // namespace capstep::sim
