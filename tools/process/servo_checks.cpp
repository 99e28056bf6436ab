#include "tools/process/servo_checks.hpp"

#include <cstdio>
#include <string>

#include "drivers/dxl/client.hpp"
#include "drivers/dxl/control_table.hpp"
#include "drivers/dxl/packet.hpp"
#include "tools/process/startup_state.hpp"

namespace capstep::tools {
namespace {

std::string model_text(std::uint16_t number) {
  const dxl::ModelInfo* m = dxl::find_model(number);
  return std::to_string(number) + " (" + (m ? std::string(m->name) : "unknown model") + ")";
}

std::string servo_text(const BusServo& s) {
  return "joint " + s.joint + " servo ID " + std::to_string(s.config.id);
}

std::string fixed(double v, int digits) {
  char b[32];
  std::snprintf(b, sizeof b, "%.*f", digits, v);
  return b;
}

/// Reads `length` bytes; a servo that stops answering here is as missing as one that never did.
std::vector<std::uint8_t> read_item(dxl::Client& client, const BusLabel& bus, const BusServo& s,
                                    std::uint16_t address, std::uint16_t length, RobotState state) {
  std::vector<std::uint8_t> out;
  const dxl::TxResult r = client.read(s.config.id, address, length, out);
  if (r != dxl::TxResult::ok)
    throw StartupError(state, bus.text + ": " + servo_text(s) + " did not answer a read of address " +
                                  std::to_string(address) + "; check its cable and power and start again");
  return out;
}

/// Writes `value` (1 or 2 bytes) unless the servo holds it already, then reads it back.
void set_item(dxl::Client& client, const BusLabel& bus, const BusServo& s, const char* name,
              std::uint16_t address, std::uint8_t size, std::uint32_t value, bool torque_on) {
  const auto now = read_item(client, bus, s, address, size, RobotState::configure_servos);
  const std::uint32_t held = size == 1 ? now[0] : dxl::get_u16(now.data());
  if (held == value) return;
  if (torque_on && address < dxl::addr::kEepromEnd)
    throw StartupError(RobotState::configure_servos,
                       bus.text + ": " + servo_text(s) + " has torque on, so its EEPROM item " + name +
                           " cannot change from " + std::to_string(held) + " to " +
                           std::to_string(value) + "; support the robot, switch torque off (`capstep dxl --port " +
                           bus.device + " torque " + std::to_string(s.config.id) +
                           " off`) and start again");
  std::uint8_t data[2];
  if (size == 1)
    data[0] = static_cast<std::uint8_t>(value);
  else
    dxl::put_u16(data, static_cast<std::uint16_t>(value));
  // At Status Return Level 1 a write has no status: the read-back decides.
  const dxl::TxResult r = client.write(s.config.id, address, std::span<const std::uint8_t>(data, size));
  const auto back = read_item(client, bus, s, address, size, RobotState::configure_servos);
  const std::uint32_t got = size == 1 ? back[0] : dxl::get_u16(back.data());
  if (got != value)
    throw StartupError(RobotState::configure_servos,
                       bus.text + ": " + servo_text(s) + " did not take " + name + " = " +
                           std::to_string(value) + " (reads " + std::to_string(got) +
                           (r == dxl::TxResult::status_error
                                ? ", status error " + std::to_string(client.last_error())
                                : std::string()) +
                           "); check the servo with `capstep dxl --port " + bus.device + " read " +
                           std::to_string(s.config.id) + " " + name + "`");
}

}  // namespace

void probe_servos(drivers::SerialPort& port, const BusLabel& bus,
                  const std::vector<BusServo>& servos, std::int64_t timeout_ns) {
  dxl::Client client(port, timeout_ns);
  std::string missing;
  for (const auto& s : servos) {
    dxl::PingInfo info;
    const dxl::TxResult r = client.ping(s.config.id, info);
    if (r == dxl::TxResult::no_reply || r == dxl::TxResult::write_failed) {
      missing += (missing.empty() ? "" : ", ") + servo_text(s);
      continue;
    }
    if (s.config.model_number != 0 && info.model_number != s.config.model_number)
      throw StartupError(RobotState::probe_servos,
                         bus.text + ": " + servo_text(s) + " is model " + model_text(info.model_number) +
                             ", config/robot.yaml gives the joint model " +
                             model_text(s.config.model_number) +
                             "; fix the joint's `model:` in config/robot.yaml or fit the right servo "
                             "with ID " + std::to_string(s.config.id));
  }
  if (!missing.empty())
    throw StartupError(RobotState::probe_servos,
                       bus.text + ": " + missing + " did not answer a ping; check the servo's power "
                       "and cable, its ID and baud rate (`capstep dxl --port " + bus.device +
                       " scan`), and that the joint is on the right bus in " + bus.hardware_file);
}

void check_supply(drivers::SerialPort& port, const BusLabel& bus,
                  const std::vector<BusServo>& servos, const HardwareConfig& hw) {
  dxl::Client client(port, hw.setup.probe_timeout_ns);
  for (const auto& s : servos) {
    // Present Input Voltage (0.1 V) and Present Temperature (degC) are adjacent: one read.
    const auto d = read_item(client, bus, s, dxl::addr::kPresentInputVoltage, 3, RobotState::check_supply);
    const double voltage_v = 0.1 * dxl::get_u16(d.data());
    const double temperature_c = d[2];
    if (voltage_v < hw.supply_minimum_v)
      throw StartupError(RobotState::check_supply,
                         bus.text + ": " + servo_text(s) + " reads a supply of " + fixed(voltage_v, 1) +
                             " V, below supply.minimum_v " + fixed(hw.supply_minimum_v, 1) + " V of " +
                             hw.file + "; charge or change the battery (or check the supply cable) "
                             "and start again");
    if (temperature_c > hw.temperature_limit_c)
      throw StartupError(RobotState::check_supply,
                         bus.text + ": " + servo_text(s) + " is at " + fixed(temperature_c, 0) +
                             " C, above temperature_limit_c " + fixed(hw.temperature_limit_c, 0) +
                             " C of " + hw.file + "; let the servos cool with torque off and start again");
  }
}

void configure_servos(drivers::SerialPort& port, const BusLabel& bus,
                      const std::vector<BusServo>& servos, const ServoSetup& setup,
                      std::uint8_t operating_mode) {
  dxl::Client client(port, setup.probe_timeout_ns);
  for (const auto& s : servos) {
    const bool torque_on =
        read_item(client, bus, s, dxl::addr::kTorqueEnable, 1, RobotState::configure_servos)[0] != 0;
    set_item(client, bus, s, "return_delay_time", dxl::addr::kReturnDelayTime, 1,
             setup.return_delay_2us, torque_on);
    set_item(client, bus, s, "operating_mode", dxl::addr::kOperatingMode, 1, operating_mode,
             torque_on);
    set_item(client, bus, s, "position_i_gain", dxl::addr::kPositionIGain, 2,
             setup.position_i_gain, torque_on);
    set_item(client, bus, s, "position_d_gain", dxl::addr::kPositionDGain, 2,
             setup.position_d_gain, torque_on);
    set_item(client, bus, s, "status_return_level", dxl::addr::kStatusReturnLevel, 1,
             setup.status_return_level, torque_on);
  }
}

}  // namespace capstep::tools
