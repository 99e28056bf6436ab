#pragma once
/// The real robot's hardware: the Dynamixel buses plus the CAN IMU behind one HardwareInterface.
/// Also what `hil` runs, with the bus on an emulator's pty and the IMU on an emulator's socket.
/// Several buses (one adapter per limb) are read at once by the loop thread: every bus's
/// present read is sent, then one ppoll over all ports takes the replies as they come, each bus
/// until its own transaction timeout and none past the cycle's read deadline (the slow items
/// follow, bus after bus, while the time allows); each bus fills the joints of its servos.
#include <cstdint>
#include <vector>

#include "drivers/can/imu_can.hpp"
#include "drivers/dxl/bus_master.hpp"
#include "drivers/hardware_interface.hpp"

namespace capstep::drivers {

class RobotHardware final : public HardwareInterface {
 public:
  /// `imu` may be null (a bench setup with servos only). Both must outlive this object.
  RobotHardware(dxl::BusMaster& bus, can::ImuCan* imu) : buses_{&bus}, imu_(imu) {}
  /// Several buses, each with its own servos (no joint on two). None may be null.
  RobotHardware(std::vector<dxl::BusMaster*> buses, can::ImuCan* imu);

  static constexpr std::size_t kMaxBuses = 8;

  void configure() override;
  /// Torque on, holding the present positions (no jump to a stale goal).
  void activate() override;
  void deactivate() noexcept override;
  bool read(SensorFrame& frame, std::int64_t deadline_ns) noexcept override;
  bool write(const ActuatorCommand& command, std::int64_t deadline_ns) noexcept override;
  std::int64_t read_wait_lateness_ns() const noexcept override;

  dxl::BusMaster& bus() noexcept { return *buses_.front(); }
  const std::vector<dxl::BusMaster*>& buses() const noexcept { return buses_; }
  can::ImuCan* imu() noexcept { return imu_; }

 private:
  /// The present reads of every bus, at once; returns true when any servo answered.
  bool read_buses(std::int64_t deadline_ns) noexcept;

  std::vector<dxl::BusMaster*> buses_;
  can::ImuCan* imu_;
  std::int64_t wait_lateness_ns_ = 0;
  SensorFrame last_{};
};

}  // namespace capstep::drivers
