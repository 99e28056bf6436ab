#pragma once
/// A CAN IMU emulator: streams the Xsens MTi-600 messages of an ImuBackend into a socket (one end
/// of socketpair(AF_UNIX, SOCK_SEQPACKET), or a CAN_RAW socket on vcan where the kernel has it),
/// one burst per sample: SampleTime, [GroupCounter], Quaternion, RateOfTurn, Acceleration,
/// MagneticField, [Temperature], [StatusWord]. Fault injection: silence the IMU, drop frames,
/// inject controller errors (error passive, RX overflow) and bus-off (the stream stops until a
/// restart, as a bus-off controller would). Runs on its own (non-real-time) thread.
#include <array>
#include <atomic>
#include <cstdint>
#include <mutex>
#include <random>
#include <thread>

#include "drivers/can/xsens.hpp"

namespace capstep::sim {

/// The truth an IMU backend reports (the IMU's own frame, SI).
struct EmulatedImuSample {
  std::array<double, 4> q_wxyz{1.0, 0.0, 0.0, 0.0};
  std::array<double, 3> gyro_rad_s{};
  std::array<double, 3> acc_m_s2{0.0, 0.0, 9.81};
  std::array<double, 3> mag_au{0.3, 0.0, -0.4};
  double temperature_c = 30.0;
  std::uint32_t status_word = 0x3;  ///< self test ok, filter valid
};

class ImuBackend {
 public:
  virtual ~ImuBackend() = default;
  /// The sample at CLOCK_MONOTONIC time `t_ns` (called from the emulator's thread).
  virtual EmulatedImuSample imu_sample(std::int64_t t_ns) = 0;
};

/// Returns whatever was last set (tests, `capstep dxl emulate`).
class ConstantImuBackend final : public ImuBackend {
 public:
  EmulatedImuSample imu_sample(std::int64_t) override {
    std::lock_guard lock(mutex_);
    return truth_;
  }
  void set(const EmulatedImuSample& t) {
    std::lock_guard lock(mutex_);
    truth_ = t;
  }

 private:
  std::mutex mutex_;
  EmulatedImuSample truth_{};
};

struct CanImuEmulatorOptions {
  double rate_hz = 400.0;
  can::XsensIds ids{};
  bool send_group_counter = false;
  bool send_temperature = true;
  bool send_status_word = true;
  double drop_frame = 0.0;  ///< fraction of data frames not sent
  std::uint64_t seed = 1;
  /// SCHED_FIFO priority of the streaming thread (0 = normal); below the control loop's, so the
  /// device keeps its rate on a busy machine without starving the loop. Ignored if not permitted.
  int rt_priority = 0;
};

struct CanImuEmulatorCounters {
  std::uint64_t samples = 0;
  std::uint64_t frames = 0;
  std::uint64_t frames_dropped = 0;
  std::uint64_t samples_damaged = 0;  ///< samples with at least one dropped frame
  std::uint64_t samples_missing_data = 0;  ///< samples that lost a data (non-marker) frame
  std::uint64_t error_frames = 0;
  std::uint64_t send_failures = 0;
};

class CanImuEmulator {
 public:
  /// `fd` is not owned; it must stay open while the emulator runs.
  CanImuEmulator(ImuBackend& backend, int fd, const CanImuEmulatorOptions& options = {});
  ~CanImuEmulator();
  CanImuEmulator(const CanImuEmulator&) = delete;
  CanImuEmulator& operator=(const CanImuEmulator&) = delete;

  void start();
  void stop();
  /// Sends one sample burst now (deterministic tests; also used by the thread).
  void send_sample();

  void set_silent(bool silent) { silent_.store(silent); }
  /// Error frame BUSOFF, then silence until inject_restart().
  void inject_bus_off();
  /// Error frame RESTARTED, and the stream resumes.
  void inject_restart();
  void inject_error_passive();
  void inject_rx_overflow();
  void set_drop_frame(double fraction);
  CanImuEmulatorCounters counters();

 private:
  void run();
  bool send_frame(std::uint32_t id, const std::uint8_t* data, std::uint8_t len, bool data_frame,
                  bool marker = false);

  ImuBackend& backend_;
  int fd_;
  CanImuEmulatorOptions options_;
  std::mutex mutex_;
  std::mt19937_64 rng_;
  CanImuEmulatorCounters counters_{};
  std::atomic<bool> silent_{false};
  std::atomic<bool> bus_off_{false};
  std::atomic<bool> running_{false};
  std::thread thread_;
  std::uint16_t group_counter_ = 0;
  bool damaged_ = false;
  bool missing_data_ = false;
};

}  // namespace capstep::sim
