#pragma once
/// Trunk attitude from gyroscope and accelerometer, heading from the magnetometer: a Mahony
/// complementary filter on SO(3) (Mahony, Hamel, Pflimlin, "Nonlinear complementary filters on the
/// special orthogonal group", IEEE TAC 2008, the explicit filter with bias estimation).
///
/// World frame: z up, x true north (after declination), y west; heading = yaw of the trunk's x axis
/// about world z, counterclockwise seen from above (0 = facing true north, +pi/2 = facing west).
///
/// Per sample, in the trunk frame (the sensors' mounting rotations applied first):
///   v    = R^T e_z                     estimated "up";   a_hat = acc / |acc| (reads +g at rest)
///   e    = a_hat x v                   tilt error, used only while | |acc| - g | < acc_gate
///                                      (impacts and kicks produce multi-g spikes: then the gyro
///                                      alone carries the attitude)
///   b   <- clamp(b - (ki e + ki_mag R^T e_z psi_e) dt, +-bias_limit)   gyro bias, integrated
///                                      only while |e|, |psi_e| < 0.1 rad (no wind-up from far)
///   psi_e = angle from the measured horizontal field to magnetic north (tilt-compensated, about
///           world z only, so magnetic disturbances never tilt the estimate); used only while |m|
///           is within mag_gate of its running mean
///   w    = gyro - b + kp e + R^T e_z kp_mag psi_e
///   R   <- R Exp(w dt)                 (unit quaternion, exact exponential, renormalised)
/// The mean of the first 20 consecutive fresh samples that read like a robot at rest
/// (| |acc| - g | < acc_gate) initialises R from the accelerometer (tilt), the magnetometer gives yaw: a robot set down or dropped onto its feet
/// reads near 0 g for a few milliseconds, and a tilt taken from that is wrong by up to 0.2 rad.
/// The IMU may run slower than the loop (400 Hz against 1 kHz): stale cycles propagate the gyro
/// rate only, and a fresh sample's corrections (kp e, bias) are integrated over the time since the
/// previous fresh sample, so the gains are per second whatever the two rates are.
/// All update functions are loop functions: noexcept, allocation-free.
#include "control/physical_constants.hpp"
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>

#include "control/model/robot_model.hpp"
#include "drivers/hardware_interface.hpp"

namespace capstep::control {


/// The estimator's fixed parameters, resolved from a RobotModel at configure time.
struct AttitudeEstimatorModel {
  EstimatorParams params;
  Eigen::Matrix3d R_trunk_imu = Eigen::Matrix3d::Identity();      ///< gyro/accelerometer axes
  Eigen::Matrix3d R_trunk_compass = Eigen::Matrix3d::Identity();  ///< magnetometer axes
  bool use_magnetometer = true;
};

/// Builds the estimator model; throws std::runtime_error if a sensor link is not rigidly attached
/// to the trunk (only fixed joints between them).
AttitudeEstimatorModel make_attitude_estimator_model(const RobotModel& model);

/// Estimator state and outputs.
struct AttitudeEstimatorData {
  bool initialised = false;
  Eigen::Quaterniond q_world_trunk = Eigen::Quaterniond::Identity();
  Eigen::Matrix3d R_world_trunk = Eigen::Matrix3d::Identity();
  Eigen::Vector3d gyro_bias_in_trunk = Eigen::Vector3d::Zero();
  Eigen::Vector3d omega_trunk_in_trunk = Eigen::Vector3d::Zero();  ///< bias-corrected rate
  double heading_rad = 0.0;      ///< yaw of the estimate (see top)
  double mag_heading_rad = 0.0;  ///< this sample's tilt-compensated magnetometer heading
  double mag_norm_mean = 0.0;
  bool acc_used = false;         ///< the last update applied the accelerometer correction
  bool mag_used = false;
  std::uint64_t updates = 0;
  std::uint64_t acc_rejected = 0;  ///< samples whose accelerometer failed the gate
  std::uint64_t mag_rejected = 0;
  double since_fresh_s = 0.0;      ///< time since the last fresh sample (corrections' dt)
  double since_init_s = 0.0;       ///< time since the estimate was (re)initialised
  Eigen::Vector3d init_acc_sum = Eigen::Vector3d::Zero();  ///< resting samples before init
  int init_samples = 0;
};

/// Restarts the estimator: the next valid sample initialises it.
void reset_attitude(AttitudeEstimatorData& data) noexcept;

/// Sets the attitude explicitly (e.g. from the simulator's ground truth), keeping the bias.
void reset_attitude(AttitudeEstimatorData& data, const Eigen::Matrix3d& R_world_trunk) noexcept;

/// One filter step over dt_s with a sample in the IMU's own axes. Invalid samples are ignored;
/// stale samples and samples with a non-finite gyro propagate the last rate without corrections;
/// non-finite accelerometer or magnetometer readings fail their gates. `stepping`: the robot is
/// walking, and the accelerometer's tilt and bias gains are kp_acc_stepping and ki_acc_stepping
/// (its sideways acceleration is not a tilt). Loop function.
void update_attitude(const AttitudeEstimatorModel& model, AttitudeEstimatorData& data,
                     const ImuSample& sample, double dt_s, bool stepping = false) noexcept;

/// Tilt-compensated magnetometer heading (see top for the convention) for an attitude whose tilt
/// is taken from R_world_trunk (its yaw is ignored) and a field measured in the trunk frame.
double tilt_compensated_heading(const Eigen::Matrix3d& R_world_trunk,
                                const Eigen::Vector3d& mag_in_trunk, double declination_rad) noexcept;

}  // namespace capstep::control
