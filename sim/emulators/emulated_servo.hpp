#pragma once
/// One emulated Protocol 2.0 servo: its control table (EEPROM below 64, RAM above), the
/// torque-enable rule (EEPROM writable only with torque off: Access error otherwise), read-only
/// items, range checks, and the present values refreshed from a ServoBackend.
#include <array>
#include <cstdint>

#include "sim/emulators/servo_backend.hpp"

namespace capstep::sim {

struct EmulatedServoConfig {
  std::uint8_t id = 1;
  std::uint16_t model_number = 1030;  ///< XM430-W210
  std::uint8_t firmware = 48;
  std::uint8_t return_delay_2us = 0;  ///< addr 9 (the real default is 250 = 500 us)
  std::uint8_t status_return_level = 2;  ///< addr 68
  std::uint8_t baud_code = 3;  ///< addr 8 (1 Mbit/s)
};

class EmulatedServo {
 public:
  EmulatedServo(const EmulatedServoConfig& config, ServoBackend& backend, std::size_t index);

  std::uint8_t id() const noexcept { return table_[7]; }
  std::uint8_t status_return_level() const noexcept { return table_[68]; }
  std::uint8_t return_delay_2us() const noexcept { return table_[9]; }
  bool fast_read() const noexcept;
  /// ERR byte for a status: error number plus the alert bit when Hardware Error Status != 0.
  std::uint8_t status_error(std::uint8_t error_number) const noexcept;

  /// Copies `length` bytes at `address` (refreshing present values first); returns the error
  /// number (0 on success).
  std::uint8_t read(std::uint16_t address, std::uint16_t length, std::uint8_t* out);
  /// Writes `length` bytes at `address`; returns the error number (nothing is written on error).
  std::uint8_t write(std::uint16_t address, std::uint16_t length, const std::uint8_t* data);
  std::uint8_t reg_write(std::uint16_t address, std::uint16_t length, const std::uint8_t* data);
  std::uint8_t action();
  void reboot();
  void factory_reset(std::uint8_t option);

  /// Fault injection: Hardware Error Status bits (addr 70), raising the alert bit.
  void set_hardware_error(std::uint8_t bits) noexcept { table_[70] = bits; }

 private:
  void defaults();
  void refresh();
  bool writable(std::uint16_t address) const noexcept;
  void apply_write(std::uint16_t address, std::uint16_t length);

  EmulatedServoConfig config_;
  ServoBackend& backend_;
  std::size_t index_;
  std::array<std::uint8_t, 256> table_{};
  std::array<std::uint8_t, 256> registered_{};
  std::uint16_t reg_address_ = 0;
  std::uint16_t reg_length_ = 0;
  bool reg_pending_ = false;
};

}  // namespace capstep::sim
