#include "drivers/can/imu_can.hpp"

#include <cstdint>
#include <utility>
#include <vector>

namespace capstep::can {

ImuCan::ImuCan(CanSocket socket, const ImuCanConfig& config)
    : socket_(std::move(socket)), config_(config), decoder_(config.ids, config.required_fields) {}

void ImuCan::configure() {
  const XsensIds& i = config_.ids;
  const std::uint32_t ids[] = {i.error,        i.warning,         i.sample_time,
                               i.group_counter, i.status_word,     i.quaternion,
                               i.euler,         i.delta_v,         i.rate_of_turn,
                               i.delta_q,       i.acceleration,    i.free_acceleration,
                               i.magnetic_field, i.temperature,    i.rate_of_turn_hr,
                               i.acceleration_hr};
  std::vector<Filter> filters;
  for (std::uint32_t id : ids) filters.push_back(Filter{id, kExactSffMask});
  socket_.set_filters(filters);
  socket_.set_error_mask(config_.error_mask);
}

bool ImuCan::poll() noexcept {
  fresh_ = false;
  for (;;) {
    const std::size_t n = socket_.drain(frames_);
    for (std::size_t k = 0; k < n; ++k) {
      if (decoder_.on_frame(frames_[k])) {
        latest_ = decoder_.sample();
        has_sample_ = true;
        fresh_ = true;
      }
    }
    if (n < frames_.size()) break;  // a full batch may mean more are waiting
  }
  if (fresh_)
    age_cycles_ = 0;
  else if (age_cycles_ < UINT32_MAX)
    ++age_cycles_;
  return fresh_;
}

void ImuCan::fill(ImuSample& imu) const noexcept {
  imu.valid = has_sample_;
  imu.stale = !fresh_;
  imu.age_cycles = age_cycles_;
  if (!has_sample_) return;
  imu.gyro_in_imu_rad_s = latest_.rate_of_turn_rad_s;
  imu.acc_in_imu_m_s2 = latest_.acceleration_m_s2;
  imu.mag_in_imu = latest_.magnetic_field_au;
  imu.temperature_c = latest_.temperature_c;
  imu.sample_time_ns = latest_.rx_monotonic_ns;
  imu.orientation_wxyz = latest_.quaternion_wxyz;
  imu.has_orientation = (latest_.fields & field::kQuaternion) != 0;
  imu.status_word = latest_.status_word;
}

}  // namespace capstep::can
