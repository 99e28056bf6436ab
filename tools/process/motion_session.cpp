#include "tools/process/motion_session.hpp"

#include <atomic>
#include <chrono>
#include <cmath>
#include <memory>
#include <thread>

#include "control/motion/motion_player.hpp"
#include "rt/stop_signal.hpp"

namespace capstep::tools {
namespace {

/// Everything the loop thread touches, allocated before it starts.
struct SessionBody {
  HardwareInterface &hw;
  const control::Motion &motion;
  double period_s;
  long settle_cycles;
  std::int64_t period_ns;
  control::MotionPlayer player;
  SensorFrame frame;
  ActuatorCommand command;
  bool started = false;
  bool playing = true;
  long settled = 0;
  MotionSessionResult result;
  std::atomic<bool> done{false};

  SessionBody(HardwareInterface &h, const control::Motion &m,
              std::int64_t period, double settle_s)
      : hw(h), motion(m), period_s(static_cast<double>(period) * 1e-9),
        settle_cycles(
            std::lround(settle_s / (static_cast<double>(period) * 1e-9))),
        period_ns(period) {}

  void operator()(const rt::CycleInfo &info) noexcept {
    if (done.load(std::memory_order_relaxed))
      return;
    const std::int64_t deadline_ns = info.deadline_ns + period_ns;
    hw.read(frame, deadline_ns - period_ns / 4);
    if (!started) {
      control::MotionPlayer::Pose q{}, s{};
      for (std::size_t j = 0; j < frame.joint_count && j < kMaxJoints; ++j)
        q[j] = frame.q_rad[j], s[j] = 1.0;
      player.start(motion, q, s);
      started = true;
    }
    playing = player.step(period_s, command) && playing;
    command.torque_enable = true;
    if (playing)
      result.played_s = player.elapsed_s();
    else
      ++settled;
    for (std::size_t j = 0; j < frame.joint_count && j < kMaxJoints; ++j) {
      const double i = std::abs(frame.current_a[j]);
      if (i > result.peak_current_a)
        result.peak_current_a = i, result.peak_current_joint = int(j);
      if (frame.status[j] != JointStatus::ok)
        ++result.stale_reads;
    }
    hw.write(command, deadline_ns);
    if (settled >= settle_cycles) {
      for (std::size_t j = 0; j < frame.joint_count && j < kMaxJoints; ++j) {
        const double e = std::abs(command.q_goal_rad[j] - frame.q_rad[j]);
        if (e > result.final_error_rad)
          result.final_error_rad = e, result.final_error_joint = int(j);
      }
      result.completed = true;
      done.store(true, std::memory_order_release);
    }
  }
};

} // namespace

MotionSessionResult play_motion_on_hardware(HardwareInterface &hw,
                                            const control::Motion &motion,
                                            const rt::LoopOptions &loop,
                                            double settle_s) {
  rt::validate_loop_options(loop);
  auto body =
      std::make_unique<SessionBody>(hw, motion, loop.period_ns, settle_s);
  rt::PeriodicLoop periodic(loop);
  periodic.start(*body);
  // The loop thread marks the end; a stop signal ends the session early (not
  // completed).
  while (!body->done.load(std::memory_order_acquire) &&
         !(loop.stop_on_signal && rt::stop_signal_received()))
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  periodic.request_stop();
  periodic.join();
  MotionSessionResult r = body->result;
  const rt::LoopStats st = periodic.stats();
  r.cycles = st.cycles;
  r.overruns = st.overrun_cycles;
  r.allocations_after_warmup = st.allocations_after_warmup;
  return r;
}

} // namespace capstep::tools
