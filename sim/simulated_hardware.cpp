#include "sim/simulated_hardware.hpp"

#include "rt/clock.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace capstep::sim {

SimulatedHardware::SimulatedHardware(Simulation& sim, const SimulatedHardwareOptions& options)
    : sim_(sim), options_(options) {}

void SimulatedHardware::configure() {
  const double ratio = options_.control_period_s / sim_.step_s();
  const long steps = std::lround(ratio);
  if (steps < 1 || std::abs(ratio - static_cast<double>(steps)) > 1e-6) {
    throw std::invalid_argument(
        "simulated hardware: control period " + std::to_string(options_.control_period_s) +
        " s is not a whole number of physics steps of " + std::to_string(sim_.step_s()) +
        " s; change physics.step_s in the sim config or the servo rate");
  }
  steps_per_period_ = static_cast<int>(steps);
  configured_ = true;
}

void SimulatedHardware::activate() {
  if (!configured_) configure();
  // Lockstep stamps are simulated time alone, so a run does not depend on when it started
  // (bit-identical experiments); real time stamps follow CLOCK_MONOTONIC.
  start_ns_ = options_.pacing == Pacing::lockstep
                  ? 0
                  : rt::monotonic_now_ns() - std::llround(sim_.time_s() * 1e9);
  last_imu_count_ = sim_.imu().latest().sample_count;
  imu_age_cycles_ = 0;
  active_ = true;
}

void SimulatedHardware::deactivate() noexcept {
  ActuatorCommand limp{};
  limp.joint_count = static_cast<std::uint32_t>(sim_.joint_count());
  limp.torque_enable = false;
  sim_.set_command(limp);
  active_ = false;
}

void SimulatedHardware::step_until(double sim_time_s, std::int64_t deadline_ns) noexcept {
  const double half = 0.5 * sim_.step_s();
  int since_check = 0;
  while (sim_.time_s() + half < sim_time_s) {
    sim_.step();
    // Checking the clock every few steps keeps its cost out of the step budget.
    if (++since_check == 4) {
      since_check = 0;
      if (rt::monotonic_now_ns() >= deadline_ns) {
        ++lag_events_;
        return;
      }
    }
  }
}

bool SimulatedHardware::read(SensorFrame& frame, std::int64_t deadline_ns) noexcept {
  if (options_.pacing == Pacing::real_time && active_) {
    step_until(static_cast<double>(rt::monotonic_now_ns() - start_ns_) * 1e-9, deadline_ns);
  }
  sim_.read_sensors(frame);
  frame.stamp_ns += start_ns_;
  frame.imu.sample_time_ns += start_ns_;
  const std::uint64_t count = sim_.imu().latest().sample_count;
  frame.imu.stale = count == last_imu_count_;
  imu_age_cycles_ = frame.imu.stale ? imu_age_cycles_ + 1 : 0;
  frame.imu.age_cycles = imu_age_cycles_;
  last_imu_count_ = count;
  ++cycles_;
  return true;
}

bool SimulatedHardware::write(const ActuatorCommand& command, std::int64_t deadline_ns) noexcept {
  sim_.set_command(command);
  if (options_.pacing == Pacing::lockstep && active_) {
    for (int i = 0; i < steps_per_period_; ++i) sim_.step();
  }
  (void)deadline_ns;  // lockstep ignores wall time by design; real_time steps in read()
  return true;
}

}  // namespace capstep::sim
