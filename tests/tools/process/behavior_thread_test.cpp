// The behaviour thread against a stand-in loop thread: the loop publishes its
// state, the thread answers with the mode (walk once the controller has run
// stand_s) and the demo pushes, through the same mailboxes and ring the robot
// process uses (run under TSan in the thread-sanitizer build: every channel is
// used across threads here).
#include "tools/process/behavior_thread.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <thread>

namespace capstep::tools {
namespace {

TEST(BehaviorThread,
     SendsWalkAfterStandingAndPushesToTheLoopThroughTheChannels) {
  rt::Mailbox<StateSnapshot> state;
  rt::Mailbox<OperatorCommand> commands;
  rt::SpscRing<PushRequest> pushes(64);
  control::DemoBehaviorConfig c;
  c.stand_s = 0.2;
  c.pushes = true;
  c.first_push_delay_s = 0.0;
  c.push_interval_min_s = 0.05;
  c.push_interval_max_s = 0.1;
  c.max_impulse_n_s = 5.0;
  BehaviorThread behavior(c, state, commands, pushes);

  // The stand-in loop: publishes a running state each millisecond, takes
  // commands and pushes.
  std::atomic<bool> stop{false};
  std::atomic<bool> saw_stand{false}, saw_walk{false};
  std::atomic<int> pushes_taken{0};
  std::atomic<bool> push_in_bound{true};
  std::thread loop([&] {
    StateSnapshot snap;
    snap.state = RobotState::running;
    while (!stop.load()) {
      ++snap.record.cycle;
      state.write(snap);
      OperatorCommand op;
      if (commands.try_read(op, 4) != 0) {
        if (op.walk)
          saw_walk = true;
        else if (!saw_walk)
          saw_stand = true;
      }
      PushRequest p;
      while (pushes.try_pop(p)) {
        ++pushes_taken;
        if (std::abs(p.impulse_n_s) > 5.0)
          push_in_bound = false;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  });
  behavior.start();
  const auto deadline =
      std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while ((!saw_walk.load() || pushes_taken.load() < 3) &&
         std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  behavior.stop();
  stop = true;
  loop.join();
  EXPECT_TRUE(saw_stand.load()) << "stands first";
  EXPECT_TRUE(saw_walk.load()) << "then walks";
  EXPECT_GE(pushes_taken.load(), 3);
  EXPECT_TRUE(push_in_bound.load());
  EXPECT_EQ(behavior.pushes_sent(), pushes_taken.load())
      << "every push sent arrived";
}

TEST(BehaviorThread, KeepsStandingWhileTheControllerDoesNotRun) {
  rt::Mailbox<StateSnapshot> state;
  rt::Mailbox<OperatorCommand> commands;
  rt::SpscRing<PushRequest> pushes(64);
  control::DemoBehaviorConfig c;
  c.stand_s = 0.0;
  StateSnapshot snap;
  snap.state = RobotState::standing_up;
  state.write(snap);
  BehaviorThread behavior(c, state, commands, pushes);
  behavior.start();
  OperatorCommand op;
  const auto until =
      std::chrono::steady_clock::now() + std::chrono::milliseconds(300);
  bool walked = false, answered = false;
  while (std::chrono::steady_clock::now() < until) {
    if (commands.read(op) != 0) {
      answered = true;
      walked = walked || op.walk;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  behavior.stop();
  EXPECT_TRUE(answered);
  EXPECT_FALSE(walked)
      << "no walk before the lifecycle hands the joints to the controller";
}

} // namespace
} // namespace capstep::tools
