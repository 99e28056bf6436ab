#pragma once
/// What a Dynamixel bus emulator asks of the world behind its servos. Servo `i` is the i-th
/// servo of the emulator's configuration. Angles are the servo's own (0 rad = centre tick 2048),
/// SI units. Called from the emulator's thread (not real time); implementations synchronise
/// with their own world (the ODE world steps on another thread).
#include <cstddef>
#include <cstdint>
#include <mutex>
#include <vector>

namespace capstep::sim {

class ServoBackend {
 public:
  virtual ~ServoBackend() = default;
  virtual double present_position_rad(std::size_t i) = 0;
  virtual double present_velocity_rad_s(std::size_t i) = 0;
  virtual double present_current_a(std::size_t i) = 0;
  virtual double present_voltage_v(std::size_t i) = 0;
  virtual double present_temperature_c(std::size_t i) = 0;
  virtual void set_goal_position_rad(std::size_t i, double goal_rad) = 0;
  virtual void set_torque_enable(std::size_t i, bool enabled) = 0;
  /// Position P Gain (addr 84) written by the master; a world without servo physics ignores it.
  virtual void set_position_p_gain(std::size_t /*i*/, std::uint16_t /*p*/) {}
};

/// A world without physics for tests and `capstep dxl emulate`: with torque on, a servo is at its
/// goal at once; with torque off it stays where it is (or where a test puts it).
class SimpleServoBackend final : public ServoBackend {
 public:
  explicit SimpleServoBackend(std::size_t count) : servos_(count) {}
  double present_position_rad(std::size_t i) override;
  double present_velocity_rad_s(std::size_t i) override;
  double present_current_a(std::size_t i) override;
  double present_voltage_v(std::size_t i) override;
  double present_temperature_c(std::size_t i) override;
  void set_goal_position_rad(std::size_t i, double goal_rad) override;
  void set_torque_enable(std::size_t i, bool enabled) override;

  /// Test hooks.
  void set_position(std::size_t i, double rad);
  void set_velocity(std::size_t i, double rad_s);
  void set_current(std::size_t i, double a);
  void set_temperature(std::size_t i, double c);
  double goal(std::size_t i);
  bool torque(std::size_t i);

 private:
  struct Servo {
    double position_rad = 0.0;
    double velocity_rad_s = 0.0;
    double current_a = 0.0;
    double voltage_v = 12.0;
    double temperature_c = 35.0;
    double goal_rad = 0.0;
    bool torque = false;
  };
  std::mutex mutex_;
  std::vector<Servo> servos_;
};

}  // namespace capstep::sim
