#pragma once
/// IMU (gyroscope, accelerometer) and magnetometer at the trunk mount, sampled at their own rate.
///
/// Ideal readings in the IMU frame, from the true motion of the mount point:
///   gyro = R_world_imu^T * omega_world,  acc = R_world_imu^T * (a_world - g_world)  (reads +g up
///   at rest), mag = R_world_imu^T * m_world, m_world = B*(cos I cos psi, cos I sin psi, -sin I)
/// for north heading psi (from world +x) and inclination I (down positive).
/// Measured = clamp(ideal + bias + white noise, +-range), optionally rounded to the Xsens CAN
/// resolutions. White noise of density N (unit/sqrt(Hz)) at sample rate f has a per-sample
/// standard deviation N*sqrt(f) (discrete samples of continuous white noise, as in the usual
/// IMU noise model), so averaging over 1 s leaves N: the Allan deviation at tau = 1 s.
/// Noise comes from a seeded std::mt19937_64: the same seed gives the same noise.
#include "sim/sim_config.hpp"

#include <Eigen/Geometry>

#include <cstdint>
#include <random>

namespace capstep::sim {

/// True motion of the IMU mount (ground truth, world frame).
struct ImuTruth {
  Eigen::Matrix3d R_world_imu = Eigen::Matrix3d::Identity();
  Eigen::Vector3d omega_in_world = Eigen::Vector3d::Zero();
  Eigen::Vector3d acc_in_world = Eigen::Vector3d::Zero();  ///< inertial acceleration of the point
};

struct ImuReading {
  Eigen::Vector3d gyro_in_imu_rad_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d acc_in_imu_m_s2 = Eigen::Vector3d::Zero();
  Eigen::Vector3d mag_in_imu_au = Eigen::Vector3d::Zero();
  double sample_time_s = 0.0;
  std::uint64_t sample_count = 0;
};

class ImuModel {
 public:
  ImuModel(const ImuConfig& imu, const MagnetometerConfig& mag, double gravity_m_s2, bool noise);

  /// Restarts the sample clock and the noise generator.
  void reset(std::uint64_t seed) noexcept;
  /// Call at the end of every physics step at time `t_s`; takes a sample when one is due and
  /// returns true then. Loop function.
  bool update(double t_s, const ImuTruth& truth) noexcept;
  const ImuReading& latest() const noexcept { return latest_; }

  /// Noiseless, unbiased, unquantised readings (the ground truth the tests compare against).
  Eigen::Vector3d ideal_gyro(const ImuTruth& t) const noexcept;
  Eigen::Vector3d ideal_acc(const ImuTruth& t) const noexcept;
  Eigen::Vector3d ideal_mag(const ImuTruth& t) const noexcept;
  const Eigen::Vector3d& field_in_world() const noexcept { return field_in_world_; }
  double gyro_sample_std() const noexcept;  ///< per-sample noise standard deviation
  double acc_sample_std() const noexcept;
  const ImuConfig& config() const noexcept { return imu_; }

 private:
  Eigen::Vector3d noise3(double sigma) noexcept;

  ImuConfig imu_;
  MagnetometerConfig mag_;
  Eigen::Vector3d gravity_in_world_;
  Eigen::Vector3d field_in_world_;
  bool noise_;
  double period_s_;
  double next_sample_s_ = 0.0;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  ImuReading latest_;
};

}  // namespace capstep::sim
