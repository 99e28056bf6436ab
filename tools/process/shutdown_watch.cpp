#include "tools/process/shutdown_watch.hpp"

#include <cstdio>

#include "rt/stop_signal.hpp"

namespace capstep::tools {

void ShutdownWatch::observe(RobotState state, std::uint32_t states_seen, double now_s) {
  if (states_seen != printed_) {
    for (unsigned k = 0; k <= static_cast<unsigned>(RobotState::done); ++k) {
      const std::uint32_t bit = 1U << k;
      if ((states_seen & bit) == 0 || (printed_ & bit) != 0) continue;
      std::printf("state: %s at t %.2f s\n", to_string(static_cast<RobotState>(k)), now_s);
    }
    std::fflush(stdout);
    printed_ = states_seen;
  }
  state_ = state;
}

bool ShutdownWatch::done(bool stop_wanted, double now_s) {
  if (stop_wanted && !asked_) {
    asked_ = true;
    asked_at_s_ = now_s;
    std::printf("shutdown: %s: finish the step, stand, sit down, then torque off (a second "
                "signal: torque off now)\n",
                rt::stop_signals_received() > 0 ? "signal" : "end of the run");
    std::fflush(stdout);
    life_->request_shutdown();
  }
  if (asked_ && !torque_off_asked_) {
    const bool second = rt::stop_signals_received() >= 2;
    if (second || now_s - asked_at_s_ > timeout_s_) {
      torque_off_asked_ = true;
      std::printf("shutdown: %s: torque off now\n",
                  second ? "second signal" : "took longer than the shutdown timeout");
      std::fflush(stdout);
      life_->request_torque_off();
    }
  }
  return state_ == RobotState::done;
}

}  // namespace capstep::tools
