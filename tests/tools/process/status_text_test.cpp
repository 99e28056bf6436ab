// The status line's words: what the robot does and the device guard's faults
// and warnings.
#include "tools/process/status_text.hpp"

#include <gtest/gtest.h>

#include "control/cycle/robot_cycle.hpp"

namespace capstep::tools {
namespace {

using namespace capstep::control;

TEST(StatusText, NamesEveryFaultAndWarningFlagAndNoneWithout) {
  EXPECT_EQ(fault_text(0), "none");
  EXPECT_EQ(fault_text(kCycleWalking | kCycleExchanged | kCyclePushed), "none");
  EXPECT_EQ(fault_text(kCycleDeviceHold), "device hold");
  EXPECT_EQ(fault_text(kCycleSupplyWarning), "supply low");
  EXPECT_EQ(fault_text(kCycleTemperatureWarning), "servo hot");
  EXPECT_EQ(fault_text(kCycleDeviceHold | kCycleSupplyWarning |
                       kCycleTemperatureWarning),
            "device hold, supply low, servo hot");
  EXPECT_EQ(fault_text(kCycleImuStale | kCycleJointStale), "none")
      << "one missed reading is no fault (the guard holds on a lasting one)";
}

TEST(StatusText, ActivityIsTheLifecycleStateOrWhatTheControllerDoes) {
  EXPECT_STREQ(activity_text(RobotState::running, kCycleWalking), "stepping");
  EXPECT_STREQ(activity_text(RobotState::running, kCycleDeviceHold),
               "device hold");
  EXPECT_STREQ(activity_text(RobotState::running, kCycleThermalHold),
               "cooling");
  EXPECT_STREQ(activity_text(RobotState::running, 0), "standing");
  // A walking gait wins over a warning that does not stop it.
  EXPECT_STREQ(
      activity_text(RobotState::running, kCycleWalking | kCycleSupplyWarning),
      "stepping");
  EXPECT_STREQ(activity_text(RobotState::sitting_down, kCycleWalking),
               to_string(RobotState::sitting_down));
}

} // namespace
} // namespace capstep::tools
