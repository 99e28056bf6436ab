#include "tools/process/status_text.hpp"

#include "control/cycle/robot_cycle.hpp"

namespace capstep::tools {

const char *activity_text(RobotState state, std::uint16_t flags) noexcept {
  if (state != RobotState::running)
    return to_string(state);
  if ((flags & control::kCycleWalking) != 0)
    return "stepping";
  if ((flags & control::kCycleDeviceHold) != 0)
    return "device hold";
  if ((flags & control::kCycleThermalHold) != 0)
    return "cooling";
  return "standing";
}

std::string fault_text(std::uint16_t flags) {
  struct Word {
    std::uint16_t flag;
    const char *text;
  };
  static constexpr Word kWords[] = {
      {control::kCycleDeviceHold, "device hold"},
      {control::kCycleSupplyWarning, "supply low"},
      {control::kCycleTemperatureWarning, "servo hot"},
  };
  std::string out;
  for (const Word &w : kWords) {
    if ((flags & w.flag) == 0)
      continue;
    if (!out.empty())
      out += ", ";
    out += w.text;
  }
  return out.empty() ? "none" : out;
}

} // namespace capstep::tools
