#include "sim/emulators/can_imu_emulator.hpp"

#include <linux/can.h>
#include <linux/can/error.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstring>

#include "rt/clock.hpp"
#include "rt/realtime_setup.hpp"

namespace capstep::sim {

CanImuEmulator::CanImuEmulator(ImuBackend& backend, int fd, const CanImuEmulatorOptions& options)
    : backend_(backend), fd_(fd), options_(options), rng_(options.seed) {}

CanImuEmulator::~CanImuEmulator() { stop(); }

void CanImuEmulator::start() {
  if (running_.exchange(true)) return;
  thread_ = std::thread([this] {
    // Best effort: without the right the emulator runs at normal priority (rt reports it).
    rt::RealtimeReport report;
    rt::apply_thread_settings(rt::RealtimeOptions{options_.rt_priority}, report);
    run();
  });
}

void CanImuEmulator::stop() {
  if (!running_.exchange(false)) return;
  if (thread_.joinable()) thread_.join();
}

void CanImuEmulator::run() {
  const std::int64_t period = static_cast<std::int64_t>(1e9 / options_.rate_hz);
  std::int64_t next = rt::monotonic_now_ns();
  while (running_.load(std::memory_order_relaxed)) {
    next += period;
    const timespec ts = rt::to_timespec(next);
    clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr);
    if (!silent_.load() && !bus_off_.load()) send_sample();
  }
}

bool CanImuEmulator::send_frame(std::uint32_t id, const std::uint8_t* data, std::uint8_t len,
                                bool data_frame, bool marker) {
  if (data_frame && options_.drop_frame > 0 &&
      std::uniform_real_distribution<double>(0.0, 1.0)(rng_) < options_.drop_frame) {
    ++counters_.frames_dropped;
    damaged_ = true;
    missing_data_ = missing_data_ || !marker;
    return false;
  }
  can_frame f{};
  f.can_id = id;
  f.len = len;
  std::memcpy(f.data, data, len);
  if (::send(fd_, &f, sizeof f, MSG_DONTWAIT | MSG_NOSIGNAL) != static_cast<ssize_t>(sizeof f)) {
    ++counters_.send_failures;
    return false;
  }
  if (data_frame) ++counters_.frames;
  return true;
}

void CanImuEmulator::send_sample() {
  const std::int64_t now = rt::monotonic_now_ns();
  const EmulatedImuSample t = backend_.imu_sample(now);
  std::lock_guard lock(mutex_);
  const can::XsensIds& id = options_.ids;
  std::uint8_t b[8];
  damaged_ = false;
  missing_data_ = false;
  send_frame(id.sample_time, b, can::encode_u32(static_cast<std::uint32_t>(now / 1000), b), true,
             true);
  if (options_.send_group_counter)
    send_frame(id.group_counter, b, can::encode_u16(group_counter_++, b), true, true);
  send_frame(id.quaternion, b, can::encode_quaternion(t.q_wxyz, b), true);
  send_frame(id.rate_of_turn, b, can::encode_vector3(t.gyro_rad_s, can::kRateScale, b), true);
  send_frame(id.acceleration, b, can::encode_vector3(t.acc_m_s2, can::kAccScale, b), true);
  send_frame(id.magnetic_field, b, can::encode_vector3(t.mag_au, can::kMagScale, b), true);
  if (options_.send_temperature)
    send_frame(id.temperature, b, can::encode_temperature(t.temperature_c, b), true);
  if (options_.send_status_word) send_frame(id.status_word, b, can::encode_u32(t.status_word, b), true);
  ++counters_.samples;
  if (damaged_) ++counters_.samples_damaged;
  if (missing_data_) ++counters_.samples_missing_data;
}

void CanImuEmulator::inject_bus_off() {
  bus_off_.store(true);
  const std::uint8_t d[8] = {};
  std::lock_guard lock(mutex_);
  ++counters_.error_frames;
  send_frame(CAN_ERR_FLAG | CAN_ERR_BUSOFF, d, 8, false);
}

void CanImuEmulator::inject_restart() {
  const std::uint8_t d[8] = {};
  {
    std::lock_guard lock(mutex_);
    ++counters_.error_frames;
    send_frame(CAN_ERR_FLAG | CAN_ERR_RESTARTED, d, 8, false);
  }
  bus_off_.store(false);
}

void CanImuEmulator::inject_error_passive() {
  const std::uint8_t d[8] = {0, CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_PASSIVE, 0, 0, 0, 0, 128, 130};
  std::lock_guard lock(mutex_);
  ++counters_.error_frames;
  send_frame(CAN_ERR_FLAG | CAN_ERR_CRTL | CAN_ERR_CNT, d, 8, false);
}

void CanImuEmulator::inject_rx_overflow() {
  const std::uint8_t d[8] = {0, CAN_ERR_CRTL_RX_OVERFLOW, 0, 0, 0, 0, 0, 0};
  std::lock_guard lock(mutex_);
  ++counters_.error_frames;
  send_frame(CAN_ERR_FLAG | CAN_ERR_CRTL, d, 8, false);
}

void CanImuEmulator::set_drop_frame(double fraction) {
  std::lock_guard lock(mutex_);
  options_.drop_frame = fraction;
}

CanImuEmulatorCounters CanImuEmulator::counters() {
  std::lock_guard lock(mutex_);
  return counters_;
}

}  // namespace capstep::sim
