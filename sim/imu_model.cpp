#include "sim/imu_model.hpp"

#include <algorithm>
#include <cmath>

namespace capstep::sim {
namespace {

constexpr double kGyroLsb = 1.0 / 512.0;  // rad/s, Xsens CAN RateOfTurn 2^-9
constexpr double kAccLsb = 1.0 / 256.0;   // m/s^2, Acceleration 2^-8
constexpr double kMagLsb = 1.0 / 1024.0;  // a.u., MagneticField 2^-10
constexpr double kMagRange = 32.0;        // a.u.

Eigen::Vector3d finish(Eigen::Vector3d v, double range, double lsb, bool quantize) {
  for (int i = 0; i < 3; ++i) {
    v(i) = std::clamp(v(i), -range, range);
    if (quantize) v(i) = std::round(v(i) / lsb) * lsb;
  }
  return v;
}

}  // namespace

ImuModel::ImuModel(const ImuConfig& imu, const MagnetometerConfig& mag, double gravity_m_s2,
                   bool noise)
    : imu_(imu),
      mag_(mag),
      gravity_in_world_(0.0, 0.0, -gravity_m_s2),
      noise_(noise),
      period_s_(1.0 / imu.rate_hz) {
  const double ci = std::cos(mag.inclination_rad);
  field_in_world_ = mag.strength_au * Eigen::Vector3d(ci * std::cos(mag.north_heading_rad),
                                                      ci * std::sin(mag.north_heading_rad),
                                                      -std::sin(mag.inclination_rad));
  reset(1);
}

void ImuModel::reset(std::uint64_t seed) noexcept {
  rng_.seed(seed);
  normal_.reset();
  next_sample_s_ = 0.0;
  latest_ = ImuReading{};
}

double ImuModel::gyro_sample_std() const noexcept {
  return imu_.gyro_noise_density_rad_s_rthz * std::sqrt(imu_.rate_hz);
}

double ImuModel::acc_sample_std() const noexcept {
  return imu_.acc_noise_density_m_s2_rthz * std::sqrt(imu_.rate_hz);
}

Eigen::Vector3d ImuModel::noise3(double sigma) noexcept {
  if (!noise_ || sigma <= 0.0) return Eigen::Vector3d::Zero();
  const double x = normal_(rng_);
  const double y = normal_(rng_);
  const double z = normal_(rng_);
  return sigma * Eigen::Vector3d(x, y, z);
}

Eigen::Vector3d ImuModel::ideal_gyro(const ImuTruth& t) const noexcept {
  return t.R_world_imu.transpose() * t.omega_in_world;
}

Eigen::Vector3d ImuModel::ideal_acc(const ImuTruth& t) const noexcept {
  return t.R_world_imu.transpose() * (t.acc_in_world - gravity_in_world_);
}

Eigen::Vector3d ImuModel::ideal_mag(const ImuTruth& t) const noexcept {
  return t.R_world_imu.transpose() * field_in_world_;
}

bool ImuModel::update(double t_s, const ImuTruth& truth) noexcept {
  // Half a physics step of slack so float round-off in t never skips a sample.
  if (t_s + 1e-9 < next_sample_s_) return false;
  while (next_sample_s_ <= t_s + 1e-9) next_sample_s_ += period_s_;
  const Eigen::Vector3d gb(imu_.gyro_bias_rad_s[0], imu_.gyro_bias_rad_s[1],
                           imu_.gyro_bias_rad_s[2]);
  const Eigen::Vector3d ab(imu_.acc_bias_m_s2[0], imu_.acc_bias_m_s2[1], imu_.acc_bias_m_s2[2]);
  latest_.gyro_in_imu_rad_s = finish(ideal_gyro(truth) + gb + noise3(gyro_sample_std()),
                                     imu_.gyro_range_rad_s, kGyroLsb, imu_.quantize);
  latest_.acc_in_imu_m_s2 = finish(ideal_acc(truth) + ab + noise3(acc_sample_std()),
                                   imu_.acc_range_m_s2, kAccLsb, imu_.quantize);
  latest_.mag_in_imu_au =
      finish(ideal_mag(truth) + noise3(mag_.noise_std_au), kMagRange, kMagLsb, imu_.quantize);
  latest_.sample_time_s = t_s;
  ++latest_.sample_count;
  return true;
}

}  // namespace capstep::sim
