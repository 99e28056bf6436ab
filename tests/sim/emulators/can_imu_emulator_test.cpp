// End to end: the CAN IMU driver against the CAN IMU emulator over socketpair(AF_UNIX,
// SOCK_SEQPACKET), with dropped frames, silence and bus-off injected.
#include <gtest/gtest.h>

#include <sys/socket.h>
#include <unistd.h>

#include <cmath>
#include <thread>

#include "drivers/can/imu_can.hpp"
#include "rt/clock.hpp"
#include "sim/emulators/can_imu_emulator.hpp"

using namespace capstep;

namespace {
struct Rig {
  int fds[2] = {-1, -1};
  sim::ConstantImuBackend backend;
  std::unique_ptr<sim::CanImuEmulator> emu;
  std::unique_ptr<can::ImuCan> imu;
  explicit Rig(const sim::CanImuEmulatorOptions& o = {}) {
    EXPECT_EQ(socketpair(AF_UNIX, SOCK_SEQPACKET | SOCK_NONBLOCK, 0, fds), 0);
    emu = std::make_unique<sim::CanImuEmulator>(backend, fds[1], o);
    imu = std::make_unique<can::ImuCan>(can::CanSocket::adopt(fds[0]));
    imu->configure();
  }
  ~Rig() {
    emu->stop();
    ::close(fds[1]);
  }
};
}  // namespace

TEST(CanImuEmulator, SamplesArriveCompleteWithTheBackendValues) {
  Rig r;
  sim::EmulatedImuSample t;
  t.q_wxyz = {std::cos(0.3), 0.0, 0.0, std::sin(0.3)};
  t.gyro_rad_s = {0.1, -0.2, 0.3};
  t.acc_m_s2 = {0.5, 0.0, 9.81};
  t.mag_au = {0.25, -0.5, 0.75};
  t.temperature_c = 41.25;
  r.backend.set(t);
  for (int i = 0; i < 10; ++i) r.emu->send_sample();
  EXPECT_TRUE(r.imu->poll());
  ImuSample s;
  r.imu->fill(s);
  EXPECT_TRUE(s.valid);
  EXPECT_EQ(r.imu->decoder().counters().samples, 10u);
  EXPECT_EQ(r.imu->decoder().counters().incomplete_samples, 0u);
  EXPECT_NEAR(s.orientation_wxyz[3], std::sin(0.3), 1.0 / 32767);
  EXPECT_NEAR(s.gyro_in_imu_rad_s[2], 0.3, can::kRateScale / 2);
  EXPECT_NEAR(s.acc_in_imu_m_s2[2], 9.81, can::kAccScale / 2);
  EXPECT_NEAR(s.mag_in_imu[1], -0.5, can::kMagScale / 2);
  EXPECT_NEAR(s.temperature_c, 41.25, 1e-9);
  EXPECT_EQ(s.status_word, 3u);
}

TEST(CanImuEmulator, DroppedFramesNeverYieldAPartialSample) {
  sim::CanImuEmulatorOptions o;
  o.drop_frame = 0.05;
  o.seed = 7;
  o.send_temperature = false;  // every frame sent is then required (or the SampleTime marker)
  o.send_status_word = false;
  Rig r(o);
  for (int i = 0; i < 400; ++i) {
    r.emu->send_sample();
    if (i % 8 == 7) r.imu->poll();
  }
  r.imu->poll();
  const auto ec = r.emu->counters();
  const auto& dc = r.imu->decoder().counters();
  // A sample that lost a data frame is lost whole; one that lost only its SampleTime marker
  // is still delivered (its own fields, never mixed with the neighbour's).
  EXPECT_GT(ec.samples_missing_data, 20u);
  EXPECT_GT(ec.samples_damaged, ec.samples_missing_data);
  EXPECT_EQ(dc.samples, ec.samples - ec.samples_missing_data);
}

TEST(CanImuEmulator, StreamSilenceAndBusOff) {
  sim::CanImuEmulatorOptions o;
  o.rate_hz = 500;
  Rig r(o);
  r.emu->start();
  ImuSample s;
  auto run_cycles = [&](int n) {
    for (int i = 0; i < n; ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
      r.imu->poll();
    }
    r.imu->fill(s);
  };
  // Until fresh samples flow (bounded: a loaded machine may start the thread late).
  auto run_until_fresh = [&] {
    for (int i = 0; i < 1000; ++i) {
      run_cycles(1);
      if (s.valid && s.age_cycles == 0) return true;
    }
    return false;
  };
  ASSERT_TRUE(run_until_fresh());
  run_cycles(20);
  EXPECT_TRUE(s.valid);
  EXPECT_GT(r.imu->decoder().counters().samples, 5u);
  r.emu->set_silent(true);
  run_cycles(30);
  EXPECT_TRUE(s.stale);
  EXPECT_GE(s.age_cycles, 25u);  // the IMU went quiet: flagged with its age
  r.emu->set_silent(false);
  EXPECT_TRUE(run_until_fresh());
  r.emu->inject_error_passive();
  r.emu->inject_rx_overflow();
  r.emu->inject_bus_off();
  run_cycles(30);
  const auto& sock = r.imu->socket();
  EXPECT_TRUE(sock.state().bus_off);
  EXPECT_EQ(sock.counters().bus_off, 1u);
  EXPECT_EQ(sock.counters().error_passive, 1u);
  EXPECT_EQ(sock.counters().rx_overflow, 1u);
  EXPECT_GE(s.age_cycles, 20u);  // no data while bus-off
  r.emu->inject_restart();
  EXPECT_TRUE(run_until_fresh());
  EXPECT_FALSE(r.imu->socket().state().bus_off);
  EXPECT_EQ(r.imu->socket().counters().restarted, 1u);
}
