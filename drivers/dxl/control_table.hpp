#pragma once
/// Protocol 2.0 control table of the MX(2.0) and X series (MX-64/106(2.0), XM430-W210/W350,
/// XH540-W270 share the addresses; protocols.md section 2). Items are looked up by name at
/// configure time or in the tool, never in the loop.
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace capstep::dxl {

/// Well-known addresses used by the drivers.
namespace addr {
inline constexpr std::uint16_t kModelNumber = 0;
inline constexpr std::uint16_t kFirmwareVersion = 6;
inline constexpr std::uint16_t kId = 7;
inline constexpr std::uint16_t kBaudRate = 8;
inline constexpr std::uint16_t kReturnDelayTime = 9;
inline constexpr std::uint16_t kOperatingMode = 11;
inline constexpr std::uint16_t kTorqueEnable = 64;
inline constexpr std::uint16_t kStatusReturnLevel = 68;
inline constexpr std::uint16_t kHardwareErrorStatus = 70;
inline constexpr std::uint16_t kPositionDGain = 80;
inline constexpr std::uint16_t kPositionIGain = 82;
inline constexpr std::uint16_t kPositionPGain = 84;
inline constexpr std::uint16_t kGoalCurrent = 102;
inline constexpr std::uint16_t kGoalPosition = 116;
inline constexpr std::uint16_t kPresentCurrent = 126;
inline constexpr std::uint16_t kPresentVelocity = 128;
inline constexpr std::uint16_t kPresentPosition = 132;
inline constexpr std::uint16_t kPresentInputVoltage = 144;
inline constexpr std::uint16_t kPresentTemperature = 146;
inline constexpr std::uint16_t kEepromEnd = 64;  ///< addresses below are EEPROM
inline constexpr std::uint16_t kTableSize = 256;
}  // namespace addr

/// One named control-table item.
struct ControlItem {
  std::string_view name;  ///< snake_case, e.g. "goal_position"
  std::uint16_t address;
  std::uint8_t size;  ///< bytes: 1, 2 or 4
  bool read_only;
  bool is_signed;  ///< two's complement (currents, velocities, positions)
  double unit_scale;  ///< SI-ish value per raw count in `unit` (0 = no unit)
  std::string_view unit;  ///< e.g. "deg", "rpm", "V", "degC", "mA", "ms"
};

/// All items, in address order.
std::span<const ControlItem> control_table() noexcept;
/// The item with exactly this name, or nullptr.
const ControlItem* find_control_item(std::string_view name) noexcept;
/// Up to `max` names closest to `name` (edit distance / substring), for "did you mean".
std::vector<std::string> close_control_item_names(std::string_view name, std::size_t max = 3);

/// Model numbers and what the drivers need to know about them.
struct ModelInfo {
  std::uint16_t number;
  std::string_view name;
  double current_unit_a;  ///< Present/Goal Current per count
  bool fast_read;  ///< supports Fast Sync/Bulk Read (X430/540 firmware >= 45)
};

/// Info for a model number, or nullptr for an unknown model.
const ModelInfo* find_model(std::uint16_t number) noexcept;

/// Baud Rate register (addr 8) values to bit/s: 0=9600 ... 7=4.5M; returns 0 for an unknown code.
std::uint32_t baud_from_code(std::uint8_t code) noexcept;
/// Inverse of baud_from_code; returns -1 for a rate the servos do not support.
int baud_code(std::uint32_t baud) noexcept;

/// Unit conversions at the driver edge (one place each).
inline constexpr double kTicksPerRev = 4096.0;
inline constexpr double kCenterTicks = 2048.0;
inline constexpr double kVelocityUnitRpm = 0.229;
inline constexpr double kPi = 3.14159265358979323846;
constexpr double ticks_to_rad(double ticks) { return (ticks - kCenterTicks) * (2.0 * kPi / kTicksPerRev); }
constexpr double rad_to_ticks(double rad) { return rad * (kTicksPerRev / (2.0 * kPi)) + kCenterTicks; }
constexpr double velocity_to_rad_s(double raw) { return raw * kVelocityUnitRpm * 2.0 * kPi / 60.0; }

}  // namespace capstep::dxl
