#include "control/estimation/attitude_estimator.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace capstep::control {
namespace {

// The bias integrators run only while the error is below this (rad, ~6 deg): far from the truth
// (start-up, after a fall) the proportional terms converge and the integrators do not wind up.
constexpr double kBiasWindow = 0.1;
// Longest time one fresh sample's corrections are integrated over (s): 20 samples of a 400 Hz IMU.
constexpr double kMaxCorrectionDt = 0.05;
// Consecutive resting accelerometer samples averaged for the initial tilt (50 ms at 400 Hz).
constexpr int kInitSamples = 20;

Eigen::Matrix3d rigid_rotation_to_trunk(const RobotModel& model, const SensorMount& mount,
                                        const char* what) {
  Eigen::Matrix3d R = mount.R_link_sensor;
  for (int l = mount.link; l > 0; l = model.link(static_cast<std::size_t>(l)).parent) {
    const Joint& j = model.joint(static_cast<std::size_t>(model.link(static_cast<std::size_t>(l)).parent_joint));
    if (j.type != JointType::fixed) {
      throw std::runtime_error(std::string(what) + " link '" +
                               model.link(static_cast<std::size_t>(mount.link)).name +
                               "' moves with joint '" + j.name +
                               "'; mount the sensor on the trunk or on links fixed to it");
    }
    R = j.X_parent_child_zero.R * R;
  }
  return R;
}

// Yaw of the trunk implied by a horizontal field direction h (world frame, estimated yaw psi_est)
// and magnetic north at -declination: the angle from h to magnetic north.
inline double angle_to_north(double hx, double hy, double declination) noexcept {
  const double nx = std::cos(declination), ny = -std::sin(declination);
  return std::atan2(hx * ny - hy * nx, hx * nx + hy * ny);
}

inline double yaw_of(const Eigen::Matrix3d& R) noexcept { return std::atan2(R(1, 0), R(0, 0)); }

Eigen::Quaterniond from_acc_mag(const Eigen::Vector3d& acc, const Eigen::Vector3d& mag, bool use_mag,
                                double declination) {
  // Tilt: the rotation taking the measured "up" (trunk frame) to world z.
  const Eigen::Vector3d up = acc.normalized();
  Eigen::Quaterniond q = Eigen::Quaterniond::FromTwoVectors(up, Eigen::Vector3d::UnitZ());
  if (use_mag && mag.squaredNorm() > 0.0) {
    const Eigen::Vector3d m_w = q * mag;
    const double e = angle_to_north(m_w.x(), m_w.y(), declination);
    if (std::isfinite(e)) q = Eigen::AngleAxisd(e, Eigen::Vector3d::UnitZ()) * q;
  }
  return q.normalized();
}

}  // namespace

AttitudeEstimatorModel make_attitude_estimator_model(const RobotModel& model) {
  AttitudeEstimatorModel m;
  m.params = model.config().estimator;
  m.R_trunk_imu = rigid_rotation_to_trunk(model, model.imu(), "imu");
  m.R_trunk_compass = rigid_rotation_to_trunk(model, model.compass(), "compass");
  m.use_magnetometer = m.params.kp_mag > 0.0;
  return m;
}

void reset_attitude(AttitudeEstimatorData& data) noexcept {
  data.initialised = false;
  data.init_acc_sum.setZero();
  data.init_samples = 0;
}

void reset_attitude(AttitudeEstimatorData& data, const Eigen::Matrix3d& R_world_trunk) noexcept {
  data.q_world_trunk = Eigen::Quaterniond(R_world_trunk).normalized();
  data.R_world_trunk = data.q_world_trunk.toRotationMatrix();
  data.heading_rad = yaw_of(data.R_world_trunk);
  data.initialised = true;
  data.since_init_s = 1e9;  // an attitude given exactly has no initial error to wait out
}

double tilt_compensated_heading(const Eigen::Matrix3d& R_world_trunk,
                                const Eigen::Vector3d& mag_in_trunk, double declination_rad) noexcept {
  const Eigen::Vector3d m_w = R_world_trunk * mag_in_trunk;
  const double psi = yaw_of(R_world_trunk) + angle_to_north(m_w.x(), m_w.y(), declination_rad);
  return std::remainder(psi, 2.0 * std::numbers::pi);
}

void update_attitude(const AttitudeEstimatorModel& model, AttitudeEstimatorData& d,
                     const ImuSample& s, double dt_s, bool stepping) noexcept {
  if (!s.valid) return;
  const EstimatorParams& p = model.params;
  ++d.updates;
  d.acc_used = d.mag_used = false;
  const bool gyro_ok = std::isfinite(s.gyro_in_imu_rad_s[0]) && std::isfinite(s.gyro_in_imu_rad_s[1]) &&
                       std::isfinite(s.gyro_in_imu_rad_s[2]) && dt_s > 0.0 && dt_s < 1.0;
  if (s.stale || !gyro_ok) {  // hold the last rate, no corrections (a NaN must not poison R)
    if (!(dt_s > 0.0 && dt_s < 1.0)) return;
    d.since_fresh_s += dt_s;
    if (d.initialised) {
      const Eigen::Vector3d wdt = d.omega_trunk_in_trunk * dt_s;
      const double angle = wdt.norm();
      if (angle > 0.0) d.q_world_trunk = (d.q_world_trunk * Eigen::Quaterniond(Eigen::AngleAxisd(angle, wdt / angle))).normalized();
      d.R_world_trunk = d.q_world_trunk.toRotationMatrix();
      d.heading_rad = yaw_of(d.R_world_trunk);
    }
    return;
  }
  const Eigen::Vector3d gyro = model.R_trunk_imu * Eigen::Vector3d(s.gyro_in_imu_rad_s.data());
  const Eigen::Vector3d acc = model.R_trunk_imu * Eigen::Vector3d(s.acc_in_imu_m_s2.data());
  const Eigen::Vector3d mag =
      model.R_trunk_compass * (Eigen::Vector3d(s.mag_in_imu.data()) - p.hard_iron);
  const double acc_norm = acc.norm();
  const double mag_norm = mag.norm();
  // Corrections cover the time since the previous fresh sample (capped: after a long gap the
  // gyro alone carried the attitude and one sample must not jump it).
  const double dt_corr = std::min(d.since_fresh_s + dt_s, kMaxCorrectionDt);
  d.since_fresh_s = 0.0;
  if (!d.initialised) {
    // Only from a robot at rest: in free fall or at an impact the accelerometer's direction is
    // not "up".
    if (!(std::abs(acc_norm - kStandardGravity) < p.acc_gate_m_s2) || !std::isfinite(acc_norm)) {
      d.init_acc_sum.setZero();
      d.init_samples = 0;
      return;
    }
    // The mean of a few resting samples: a landing robot still bounces for tens of ms.
    d.init_acc_sum += acc;
    if (++d.init_samples < kInitSamples) return;
    d.q_world_trunk = from_acc_mag(d.init_acc_sum / d.init_samples, mag, model.use_magnetometer,
                                   p.declination_rad);
    d.init_acc_sum.setZero();
    d.init_samples = 0;
    d.mag_norm_mean = mag_norm;
    d.initialised = true;
    d.since_init_s = 0.0;
  }
  d.since_init_s += dt_s;
  // The gyro bias learns only once the attitude has converged from its initialisation (three
  // time constants of the correction): before that the error is the initial one, not a bias.
  // Without this hold each reset (a robot set down after a fall) added its settling error to
  // the bias: 0.0015 rad/s per reset, 0.07 rad/s after 40 (docs/capture_steps.md).
  const bool acc_bias_learns = d.since_init_s >= 3.0 / std::max(p.kp_acc, 1e-3);
  const bool mag_bias_learns = d.since_init_s >= 3.0 / std::max(p.kp_mag, 1e-3);
  const Eigen::Matrix3d R = d.q_world_trunk.toRotationMatrix();
  Eigen::Vector3d correction = Eigen::Vector3d::Zero();
  // Accelerometer: tilt correction and bias, only near 1 g.
  if (std::abs(acc_norm - kStandardGravity) < p.acc_gate_m_s2 && std::isfinite(acc_norm)) {
    const Eigen::Vector3d v = R.row(2).transpose();  // R^T e_z
    const Eigen::Vector3d e = (acc / acc_norm).cross(v);
    if (acc_bias_learns && e.squaredNorm() < kBiasWindow * kBiasWindow) {  // no wind-up from far
      d.gyro_bias_in_trunk -= (stepping ? p.ki_acc_stepping : p.ki_acc) * e * dt_corr;
      d.gyro_bias_in_trunk =
          d.gyro_bias_in_trunk.cwiseMax(-p.bias_limit_rad_s).cwiseMin(p.bias_limit_rad_s);
    }
    correction += (stepping ? p.kp_acc_stepping : p.kp_acc) * e;
    d.acc_used = true;
  } else {
    ++d.acc_rejected;
  }
  // Magnetometer: heading only, about world z.
  if (model.use_magnetometer && mag_norm > 0.0 && std::isfinite(mag_norm)) {
    const Eigen::Vector3d m_w = R * mag;
    const double horizontal = std::hypot(m_w.x(), m_w.y());
    const bool norm_ok = std::abs(mag_norm - d.mag_norm_mean) < p.mag_gate * d.mag_norm_mean;
    d.mag_norm_mean += std::min(1.0, dt_s / 10.0) * (mag_norm - d.mag_norm_mean);  // ~10 s mean
    if (norm_ok && horizontal > 0.05 * mag_norm) {
      const double e_psi = angle_to_north(m_w.x(), m_w.y(), p.declination_rad);
      d.mag_heading_rad = std::remainder(yaw_of(R) + e_psi, 2.0 * std::numbers::pi);
      const Eigen::Vector3d e_mag = R.row(2).transpose() * e_psi;  // about world z, trunk frame
      if (mag_bias_learns && std::abs(e_psi) < kBiasWindow) {
        d.gyro_bias_in_trunk -= p.ki_mag * e_mag * dt_corr;
        d.gyro_bias_in_trunk =
            d.gyro_bias_in_trunk.cwiseMax(-p.bias_limit_rad_s).cwiseMin(p.bias_limit_rad_s);
      }
      correction += p.kp_mag * e_mag;
      d.mag_used = true;
    } else {
      ++d.mag_rejected;
    }
  }
  d.omega_trunk_in_trunk = gyro - d.gyro_bias_in_trunk;
  const Eigen::Vector3d wdt = d.omega_trunk_in_trunk * dt_s + correction * dt_corr;
  const double angle = wdt.norm();
  if (angle > 0.0) {
    d.q_world_trunk = d.q_world_trunk * Eigen::Quaterniond(Eigen::AngleAxisd(angle, wdt / angle));
  }
  d.q_world_trunk.normalize();
  d.R_world_trunk = d.q_world_trunk.toRotationMatrix();
  d.heading_rad = yaw_of(d.R_world_trunk);
}

}  // namespace capstep::control
