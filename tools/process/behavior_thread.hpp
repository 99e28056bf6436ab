#pragma once
/// The behaviour thread of the robot process: runs control::DemoBehavior at 50
/// Hz below the loop's priority (the default SCHED_OTHER policy, under the
/// loop's SCHED_FIFO), reading the loop's latest state from the state mailbox
/// and sending the robot's mode (commands mailbox) and demo pushes (push ring;
/// it is the ring's only producer) to the loop. Nothing here blocks the loop: a
/// mailbox write is wait-free, a full ring drops the push.
#include <atomic>
#include <thread>

#include "control/behavior/demo_behavior.hpp"
#include "rt/mailbox.hpp"
#include "rt/spsc_ring.hpp"
#include "tools/process/loop_channels.hpp"

namespace capstep::tools {

class BehaviorThread {
public:
  BehaviorThread(const control::DemoBehaviorConfig &config,
                 rt::Mailbox<StateSnapshot> &state,
                 rt::Mailbox<OperatorCommand> &commands,
                 rt::SpscRing<PushRequest> &pushes);
  ~BehaviorThread();
  BehaviorThread(const BehaviorThread &) = delete;
  BehaviorThread &operator=(const BehaviorThread &) = delete;

  void start();
  /// Stops and joins (also done by the destructor).
  void stop();
  /// Pushes sent so far (read after stop(), or as a rough figure while
  /// running).
  int pushes_sent() const noexcept {
    return pushes_sent_.load(std::memory_order_relaxed);
  }

private:
  void run();

  control::DemoBehavior behavior_;
  rt::Mailbox<StateSnapshot> &state_;
  rt::Mailbox<OperatorCommand> &commands_;
  rt::SpscRing<PushRequest> &pushes_;
  std::atomic<bool> stop_{false};
  std::atomic<int> pushes_sent_{0};
  std::thread thread_;
};

} // namespace capstep::tools
