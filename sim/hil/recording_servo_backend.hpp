#pragma once
/// A ServoBackend in front of another (the ODE world) that records what a bus master did to the
/// servos, for end-to-end tests of start-up and shutdown: every torque switch with the goal in
/// force at that moment, and the goal writes in between. It can also make the servos report
/// another supply voltage or temperature (a flat battery, a hot servo). Called from the
/// emulator's thread; the record is read from any thread.
#include <cmath>
#include <cstdint>
#include <limits>
#include <mutex>
#include <vector>

#include "sim/emulators/servo_backend.hpp"

namespace capstep::sim {

class RecordingServoBackend final : public ServoBackend {
 public:
  struct TorqueEvent {
    std::size_t servo = 0;
    bool on = false;
    double goal_rad = 0.0;          ///< the servo's goal when torque switched (servo angle)
    std::uint64_t goal_writes = 0;  ///< goal writes to this servo before the switch
    std::int64_t t_ns = 0;          ///< when it arrived (CLOCK_MONOTONIC)
  };

  RecordingServoBackend(ServoBackend& inner, std::size_t servos);

  double present_position_rad(std::size_t i) override { return inner_.present_position_rad(i); }
  double present_velocity_rad_s(std::size_t i) override { return inner_.present_velocity_rad_s(i); }
  double present_current_a(std::size_t i) override { return inner_.present_current_a(i); }
  double present_voltage_v(std::size_t i) override;
  double present_temperature_c(std::size_t i) override;
  void set_goal_position_rad(std::size_t i, double goal_rad) override;
  void set_torque_enable(std::size_t i, bool enabled) override;
  void set_position_p_gain(std::size_t i, std::uint16_t p) override {
    inner_.set_position_p_gain(i, p);
  }

  /// One goal write as the servo received it (CLOCK_MONOTONIC).
  struct GoalSample {
    std::int64_t t_ns = 0;
    double goal_rad = 0.0;
  };
  /// Keeps every goal written to servo `i` from now on (up to `capacity`, reserved here), with
  /// the time it arrived: the trajectory the servo was commanded.
  void trace(std::size_t i, std::size_t capacity = 1u << 17);
  std::vector<GoalSample> traced_goals();

  /// What every servo reports instead of the world's value (NaN: the world's).
  void set_voltage_override(double v);
  void set_temperature_override(double c);

  std::vector<TorqueEvent> torque_events();
  /// Goal writes to servo i since the start.
  std::uint64_t goal_writes(std::size_t i);
  double last_goal_rad(std::size_t i);

 private:
  ServoBackend& inner_;
  std::mutex mutex_;
  std::vector<TorqueEvent> events_;
  std::vector<double> goal_rad_;
  std::vector<std::uint64_t> goal_writes_;
  std::size_t traced_ = static_cast<std::size_t>(-1);
  std::vector<GoalSample> trace_;
  double voltage_v_ = std::numeric_limits<double>::quiet_NaN();
  double temperature_c_ = std::numeric_limits<double>::quiet_NaN();
};

}  // namespace capstep::sim
