#include "drivers/dxl/control_table.hpp"

#include <algorithm>
#include <array>

namespace capstep::dxl {

namespace {
// Units: "pulse" positions are 0.088 deg; velocities 0.229 rpm; voltages 0.1 V.
constexpr std::array<ControlItem, 52> kItems{{
    {"model_number", 0, 2, true, false, 0, ""},
    {"model_information", 2, 4, true, false, 0, ""},
    {"firmware_version", 6, 1, true, false, 0, ""},
    {"id", 7, 1, false, false, 0, ""},
    {"baud_rate", 8, 1, false, false, 0, ""},
    {"return_delay_time", 9, 1, false, false, 2.0, "us"},
    {"drive_mode", 10, 1, false, false, 0, ""},
    {"operating_mode", 11, 1, false, false, 0, ""},
    {"secondary_id", 12, 1, false, false, 0, ""},
    {"protocol_type", 13, 1, false, false, 0, ""},
    {"homing_offset", 20, 4, false, true, 0.088, "deg"},
    {"moving_threshold", 24, 4, false, false, 0.229, "rpm"},
    {"temperature_limit", 31, 1, false, false, 1.0, "degC"},
    {"max_voltage_limit", 32, 2, false, false, 0.1, "V"},
    {"min_voltage_limit", 34, 2, false, false, 0.1, "V"},
    {"pwm_limit", 36, 2, false, false, 0.113, "%"},
    {"current_limit", 38, 2, false, false, 0, ""},
    {"acceleration_limit", 40, 4, false, false, 214.577, "rev/min^2"},
    {"velocity_limit", 44, 4, false, false, 0.229, "rpm"},
    {"max_position_limit", 48, 4, false, false, 0.088, "deg"},
    {"min_position_limit", 52, 4, false, false, 0.088, "deg"},
    {"shutdown", 63, 1, false, false, 0, ""},
    {"torque_enable", 64, 1, false, false, 0, ""},
    {"led", 65, 1, false, false, 0, ""},
    {"status_return_level", 68, 1, false, false, 0, ""},
    {"registered_instruction", 69, 1, true, false, 0, ""},
    {"hardware_error_status", 70, 1, true, false, 0, ""},
    {"velocity_i_gain", 76, 2, false, false, 0, ""},
    {"velocity_p_gain", 78, 2, false, false, 0, ""},
    {"position_d_gain", 80, 2, false, false, 0, ""},
    {"position_i_gain", 82, 2, false, false, 0, ""},
    {"position_p_gain", 84, 2, false, false, 0, ""},
    {"feedforward_2nd_gain", 88, 2, false, false, 0, ""},
    {"feedforward_1st_gain", 90, 2, false, false, 0, ""},
    {"bus_watchdog", 98, 1, false, false, 20.0, "ms"},
    {"goal_pwm", 100, 2, false, true, 0.113, "%"},
    {"goal_current", 102, 2, false, true, 0, ""},
    {"goal_velocity", 104, 4, false, true, 0.229, "rpm"},
    {"profile_acceleration", 108, 4, false, false, 214.577, "rev/min^2"},
    {"profile_velocity", 112, 4, false, false, 0.229, "rpm"},
    {"goal_position", 116, 4, false, true, 0.088, "deg"},
    {"realtime_tick", 120, 2, true, false, 1.0, "ms"},
    {"moving", 122, 1, true, false, 0, ""},
    {"moving_status", 123, 1, true, false, 0, ""},
    {"present_pwm", 124, 2, true, true, 0.113, "%"},
    {"present_current", 126, 2, true, true, 0, ""},
    {"present_velocity", 128, 4, true, true, 0.229, "rpm"},
    {"present_position", 132, 4, true, true, 0.088, "deg"},
    {"velocity_trajectory", 136, 4, true, true, 0.229, "rpm"},
    {"position_trajectory", 140, 4, true, true, 0.088, "deg"},
    {"present_input_voltage", 144, 2, true, false, 0.1, "V"},
    {"present_temperature", 146, 1, true, false, 1.0, "degC"},
}};

constexpr std::array<ModelInfo, 6> kModels{{
    {311, "MX-64(2.0)", 3.36e-3, false},
    {321, "MX-106(2.0)", 3.36e-3, false},
    {1020, "XM430-W350", 2.69e-3, true},
    {1030, "XM430-W210", 2.69e-3, true},
    {1100, "XH540-W270", 2.69e-3, true},
    {1120, "XM540-W270", 2.69e-3, true},
}};

constexpr std::array<std::uint32_t, 8> kBauds{9600,    57600,   115200,  1000000,
                                              2000000, 3000000, 4000000, 4500000};

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}
}  // namespace

std::span<const ControlItem> control_table() noexcept { return kItems; }

const ControlItem* find_control_item(std::string_view name) noexcept {
  for (const auto& it : kItems)
    if (it.name == name) return &it;
  return nullptr;
}

std::vector<std::string> close_control_item_names(std::string_view name, std::size_t max) {
  std::vector<std::pair<std::size_t, std::string_view>> scored;
  for (const auto& it : kItems) {
    std::size_t d = edit_distance(name, it.name);
    if (!name.empty() && it.name.find(name) != std::string_view::npos) d = std::min<std::size_t>(d, 1);
    scored.emplace_back(d, it.name);
  }
  std::stable_sort(scored.begin(), scored.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<std::string> out;
  for (const auto& [d, n] : scored) {
    if (out.size() >= max || d > std::max<std::size_t>(3, name.size() / 2)) break;
    out.emplace_back(n);
  }
  return out;
}

const ModelInfo* find_model(std::uint16_t number) noexcept {
  for (const auto& m : kModels)
    if (m.number == number) return &m;
  return nullptr;
}

std::uint32_t baud_from_code(std::uint8_t code) noexcept {
  return code < kBauds.size() ? kBauds[code] : 0;
}

int baud_code(std::uint32_t baud) noexcept {
  for (std::size_t i = 0; i < kBauds.size(); ++i)
    if (kBauds[i] == baud) return static_cast<int>(i);
  return -1;
}

}  // namespace capstep::dxl
