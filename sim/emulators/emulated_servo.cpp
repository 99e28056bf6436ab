#include "sim/emulators/emulated_servo.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "drivers/dxl/control_table.hpp"
#include "drivers/dxl/packet.hpp"
#include "drivers/dxl/protocol.hpp"

namespace capstep::sim {

namespace dxl = capstep::dxl;

EmulatedServo::EmulatedServo(const EmulatedServoConfig& config, ServoBackend& backend,
                             std::size_t index)
    : config_(config), backend_(backend), index_(index) {
  defaults();
}

void EmulatedServo::defaults() {
  table_.fill(0);
  dxl::put_u16(&table_[0], config_.model_number);
  table_[6] = config_.firmware;
  table_[7] = config_.id;
  table_[8] = config_.baud_code;
  table_[9] = config_.return_delay_2us;
  table_[11] = 3;  // position mode
  table_[31] = 80;
  dxl::put_u16(&table_[32], 160);
  dxl::put_u16(&table_[34], 95);
  dxl::put_u16(&table_[36], 885);
  dxl::put_u16(&table_[38], 1193);
  dxl::put_u32(&table_[44], 200);
  dxl::put_u32(&table_[48], 4095);
  table_[63] = 52;
  table_[68] = config_.status_return_level;
  dxl::put_u16(&table_[76], 1920);
  dxl::put_u16(&table_[78], 100);
  dxl::put_u16(&table_[84], 800);
  table_[98] = 0;
  dxl::put_u32(&table_[116], 2048);
}

bool EmulatedServo::fast_read() const noexcept {
  const auto* m = dxl::find_model(dxl::get_u16(&table_[0]));
  return m != nullptr && m->fast_read;
}

std::uint8_t EmulatedServo::status_error(std::uint8_t error_number) const noexcept {
  return static_cast<std::uint8_t>(error_number | (table_[70] != 0 ? dxl::kAlertBit : 0));
}

void EmulatedServo::refresh() {
  const auto* m = dxl::find_model(dxl::get_u16(&table_[0]));
  const double unit = m ? m->current_unit_a : 2.69e-3;
  const double cur = std::clamp(backend_.present_current_a(index_) / unit, -32767.0, 32767.0);
  dxl::put_u16(&table_[126], static_cast<std::uint16_t>(static_cast<std::int16_t>(std::lround(cur))));
  const double vel = backend_.present_velocity_rad_s(index_) * 60.0 / (2.0 * dxl::kPi) /
                     dxl::kVelocityUnitRpm;
  dxl::put_u32(&table_[128], static_cast<std::uint32_t>(static_cast<std::int32_t>(std::lround(vel))));
  const double pos = dxl::rad_to_ticks(backend_.present_position_rad(index_));
  dxl::put_u32(&table_[132], static_cast<std::uint32_t>(static_cast<std::int32_t>(std::lround(pos))));
  dxl::put_u16(&table_[144], static_cast<std::uint16_t>(std::lround(backend_.present_voltage_v(index_) * 10.0)));
  table_[146] = static_cast<std::uint8_t>(std::clamp(std::lround(backend_.present_temperature_c(index_)), 0L, 255L));
}

std::uint8_t EmulatedServo::read(std::uint16_t address, std::uint16_t length, std::uint8_t* out) {
  if (length == 0 || address + length > table_.size())
    return static_cast<std::uint8_t>(dxl::StatusError::data_range);
  if (address + length > 124 && address < 148) refresh();
  std::memcpy(out, &table_[address], length);
  return 0;
}

bool EmulatedServo::writable(std::uint16_t address) const noexcept {
  for (const auto& it : dxl::control_table())
    if (address >= it.address && address < it.address + it.size) return !it.read_only;
  return address >= 168;  // indirect area; unmapped gaps are not writable
}

std::uint8_t EmulatedServo::write(std::uint16_t address, std::uint16_t length,
                                  const std::uint8_t* data) {
  if (length == 0 || address + length > table_.size())
    return static_cast<std::uint8_t>(dxl::StatusError::data_range);
  for (std::uint16_t a = address; a < address + length; ++a) {
    if (!writable(a)) return static_cast<std::uint8_t>(dxl::StatusError::access);
    if (a < dxl::addr::kEepromEnd && table_[dxl::addr::kTorqueEnable] != 0)
      return static_cast<std::uint8_t>(dxl::StatusError::access);
  }
  if (address <= dxl::addr::kId && address + length > dxl::addr::kId &&
      data[dxl::addr::kId - address] > dxl::kMaxId)
    return static_cast<std::uint8_t>(dxl::StatusError::data_range);
  if (address <= dxl::addr::kBaudRate && address + length > dxl::addr::kBaudRate &&
      dxl::baud_from_code(data[dxl::addr::kBaudRate - address]) == 0)
    return static_cast<std::uint8_t>(dxl::StatusError::data_range);
  std::memcpy(&table_[address], data, length);
  apply_write(address, length);
  return 0;
}

void EmulatedServo::apply_write(std::uint16_t address, std::uint16_t length) {
  auto covers = [&](std::uint16_t a) { return address <= a && a < address + length; };
  if (covers(dxl::addr::kTorqueEnable)) {
    table_[64] = table_[64] ? 1 : 0;
    backend_.set_torque_enable(index_, table_[64] != 0);
  }
  if (covers(dxl::addr::kGoalPosition)) {
    const auto ticks = static_cast<std::int32_t>(dxl::get_u32(&table_[116]));
    backend_.set_goal_position_rad(index_, dxl::ticks_to_rad(ticks));
  }
  if (covers(dxl::addr::kPositionPGain)) {
    backend_.set_position_p_gain(index_, dxl::get_u16(&table_[dxl::addr::kPositionPGain]));
  }
}

std::uint8_t EmulatedServo::reg_write(std::uint16_t address, std::uint16_t length,
                                      const std::uint8_t* data) {
  if (length == 0 || address + length > table_.size())
    return static_cast<std::uint8_t>(dxl::StatusError::data_range);
  std::memcpy(&registered_[0], data, length);
  reg_address_ = address;
  reg_length_ = length;
  reg_pending_ = true;
  table_[69] = 1;
  return 0;
}

std::uint8_t EmulatedServo::action() {
  if (!reg_pending_) return static_cast<std::uint8_t>(dxl::StatusError::instruction);
  reg_pending_ = false;
  table_[69] = 0;
  return write(reg_address_, reg_length_, registered_.data());
}

void EmulatedServo::reboot() {
  table_[64] = 0;
  table_[70] = 0;
  backend_.set_torque_enable(index_, false);
}

void EmulatedServo::factory_reset(std::uint8_t option) {
  const std::uint8_t id = table_[7];
  const std::uint8_t baud = table_[8];
  defaults();
  table_[7] = 1;
  table_[8] = 1;  // 57600
  if (option == 0x01 || option == 0x02) table_[7] = id;
  if (option == 0x02) table_[8] = baud;
  backend_.set_torque_enable(index_, false);
}

}  // namespace capstep::sim
