#pragma once
/// The start-up checks and settings of one servo bus, before the bus master takes it over: ping
/// every servo and check its model number, read its voltage and temperature against the
/// hardware file's limits, write the control-table items the loop relies on. Single-servo
/// transactions (dxl::Client) with the hardware file's probe timeout; configure-time only.
/// Every refusal is a StartupError of one line naming the bus, the joint, the servo ID and the fix.
#include <cstdint>
#include <string>
#include <vector>

#include "drivers/dxl/bus_master.hpp"
#include "drivers/serial_port.hpp"
#include "tools/process/hardware_config.hpp"

namespace capstep::tools {

/// One servo of a bus: what the bus master is given, plus the joint's name for messages.
struct BusServo {
  dxl::ServoConfig config;
  std::string joint;
};

/// What a bus is, for messages: "bus <name> (/dev/ttyUSB0, 4000000 baud)".
struct BusLabel {
  std::string text;
  std::string device;
  std::string hardware_file;
};

/// Every servo answers a ping with the model number its joint's servo model has. Missing
/// servos are listed together in one line.
void probe_servos(drivers::SerialPort& port, const BusLabel& bus,
                  const std::vector<BusServo>& servos, std::int64_t timeout_ns);

/// Every servo's supply voltage >= hw.supply_minimum_v and temperature <= hw.temperature_limit_c.
void check_supply(drivers::SerialPort& port, const BusLabel& bus,
                  const std::vector<BusServo>& servos, const HardwareConfig& hw);

/// Writes, where a servo holds another value: Return Delay Time, Operating Mode (3 position,
/// 5 current-based position), Position I/D gains, then Status Return Level (last: at level 1 a
/// write gets no status). Each write is read back. An EEPROM item that must change on a servo
/// with torque on is refused with the fix.
void configure_servos(drivers::SerialPort& port, const BusLabel& bus,
                      const std::vector<BusServo>& servos, const ServoSetup& setup,
                      std::uint8_t operating_mode);

}  // namespace capstep::tools
