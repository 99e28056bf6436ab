#include "tools/process/behavior_thread.hpp"

#include <chrono>

namespace capstep::tools {

BehaviorThread::BehaviorThread(const control::DemoBehaviorConfig &config,
                               rt::Mailbox<StateSnapshot> &state,
                               rt::Mailbox<OperatorCommand> &commands,
                               rt::SpscRing<PushRequest> &pushes)
    : behavior_(config), state_(state), commands_(commands), pushes_(pushes) {}

BehaviorThread::~BehaviorThread() { stop(); }

void BehaviorThread::start() {
  thread_ = std::thread([this] { run(); });
}

void BehaviorThread::stop() {
  stop_.store(true, std::memory_order_relaxed);
  if (thread_.joinable())
    thread_.join();
}

void BehaviorThread::run() {
  using clock = std::chrono::steady_clock;
  constexpr auto kPeriod = std::chrono::milliseconds(20);
  const auto t0 = clock::now();
  auto next = t0;
  bool have_state = false;
  control::RobotMode sent = control::RobotMode::stand;
  bool sent_once = false;
  while (!stop_.load(std::memory_order_relaxed)) {
    next += kPeriod;
    std::this_thread::sleep_until(next);
    StateSnapshot snap;
    if (state_.read(snap) != 0)
      have_state = true;
    control::DemoBehaviorInput in;
    in.now_s = std::chrono::duration<double>(clock::now() - t0).count();
    in.controller_running = have_state && snap.state == RobotState::running;
    const control::DemoBehaviorOutput out = behavior_.update(in);
    if (!sent_once || out.mode != sent) {
      commands_.write({out.mode == control::RobotMode::walk});
      sent = out.mode;
      sent_once = true;
    }
    if (out.push && pushes_.try_push({out.impulse_n_s}))
      pushes_sent_.fetch_add(1, std::memory_order_relaxed);
  }
}

} // namespace capstep::tools
