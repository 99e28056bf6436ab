#pragma once
/// The real robot's hardware: the Dynamixel bus plus the CAN IMU behind one HardwareInterface.
/// Also what `hil` runs, with the bus on an emulator's pty and the IMU on an emulator's socket.
#include <cstdint>

#include "drivers/can/imu_can.hpp"
#include "drivers/dxl/bus_master.hpp"
#include "drivers/hardware_interface.hpp"

namespace capstep::drivers {

class RobotHardware final : public HardwareInterface {
 public:
  /// `imu` may be null (a bench setup with servos only). Both must outlive this object.
  RobotHardware(dxl::BusMaster& bus, can::ImuCan* imu) noexcept : bus_(bus), imu_(imu) {}

  void configure() override;
  /// Torque on, holding the present positions (no jump to a stale goal).
  void activate() override;
  void deactivate() noexcept override;
  bool read(SensorFrame& frame, std::int64_t deadline_ns) noexcept override;
  bool write(const ActuatorCommand& command, std::int64_t deadline_ns) noexcept override;
  std::int64_t read_wait_lateness_ns() const noexcept override {
    return bus_.read_wait_lateness_ns();
  }

  dxl::BusMaster& bus() noexcept { return bus_; }
  can::ImuCan* imu() noexcept { return imu_; }

 private:
  dxl::BusMaster& bus_;
  can::ImuCan* imu_;
  SensorFrame last_{};
};

}  // namespace capstep::drivers
