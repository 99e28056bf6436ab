#pragma once
/// The simulation behind the hardware interface the real drivers implement: the loop reads
/// servo angles in whole encoder ticks, velocities in 0.229 rpm steps, currents in 3.36 mA
/// steps, noisy IMU samples at the IMU's own rate, and cannot tell it is not on a robot.
/// Ground truth stays on Simulation; nothing here passes it on.
///
/// Pacing:
/// - lockstep: each write() advances physics by exactly one control period, as fast as the CPU
///   allows; read() returns the state at the end of it. Deterministic.
/// - real_time: physics follows CLOCK_MONOTONIC since activate(); read() steps physics up to the
///   present, stopping early at the deadline (the lag is counted and caught up later).
/// Frame stamps: lockstep, the simulated time (so runs are bit-identical whenever they start);
/// real time, activate time + simulated time, so they advance with CLOCK_MONOTONIC.
#include "drivers/hardware_interface.hpp"
#include "sim/simulation.hpp"

#include <cstdint>

namespace capstep::sim {

enum class Pacing { lockstep, real_time };

struct SimulatedHardwareOptions {
  Pacing pacing = Pacing::lockstep;
  double control_period_s = 0.001;  ///< must be a whole number of physics steps
};

class SimulatedHardware final : public HardwareInterface {
 public:
  /// `sim` must outlive this object; it is stepped only through this object while active.
  SimulatedHardware(Simulation& sim, const SimulatedHardwareOptions& options);

  void configure() override;
  void activate() override;
  void deactivate() noexcept override;
  bool read(SensorFrame& frame, std::int64_t deadline_ns) noexcept override;
  bool write(const ActuatorCommand& command, std::int64_t deadline_ns) noexcept override;

  int steps_per_period() const noexcept { return steps_per_period_; }
  /// real_time mode: physics steps that could not be run before a deadline (caught up later).
  std::uint64_t lag_events() const noexcept { return lag_events_; }
  std::uint64_t cycles() const noexcept { return cycles_; }

 private:
  void step_until(double sim_time_s, std::int64_t deadline_ns) noexcept;

  Simulation& sim_;
  SimulatedHardwareOptions options_;
  int steps_per_period_ = 1;
  bool configured_ = false;
  bool active_ = false;
  std::int64_t start_ns_ = 0;
  std::uint64_t last_imu_count_ = 0;
  std::uint32_t imu_age_cycles_ = 0;
  std::uint64_t lag_events_ = 0;
  std::uint64_t cycles_ = 0;
};

}  // namespace capstep::sim
