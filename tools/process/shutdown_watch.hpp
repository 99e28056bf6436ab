#pragma once
/// The main thread's side of the loop's lifecycle (--hw real, lifecycle.hpp): asks for the
/// shutdown on the first SIGINT/SIGTERM or at the end of the run, for torque off at a second
/// signal or when the shutdown takes longer than its timeout, prints every state the loop
/// entered (from the snapshot's bit set, so a short state is not missed between two reads), and
/// says when the loop may stop (the lifecycle is done). Not a loop function: prints.
#include <cstdint>

#include "tools/process/lifecycle.hpp"
#include "tools/process/startup_state.hpp"

namespace capstep::tools {

class ShutdownWatch {
 public:
  ShutdownWatch(Lifecycle* lifecycle, double timeout_s) : life_(lifecycle), timeout_s_(timeout_s) {}

  /// The loop's latest state and every state it has entered (bit s for state s).
  void observe(RobotState state, std::uint32_t states_seen, double now_s);
  /// Sends the requests `stop_wanted` and the signal count call for; true once the loop is done.
  bool done(bool stop_wanted, double now_s);

 private:
  Lifecycle* life_;
  double timeout_s_;
  bool asked_ = false, torque_off_asked_ = false;
  double asked_at_s_ = 0.0;
  std::uint32_t printed_ = 0;                     // states already printed
  RobotState state_ = RobotState::enable_torque;  // the last state before the loop
};

}  // namespace capstep::tools
