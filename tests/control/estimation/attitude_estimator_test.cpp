// Mahony attitude and heading estimator on synthetic IMU/compass data.
#include "control/estimation/attitude_estimator.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>

namespace capstep::control {
namespace {

constexpr double kDeg = M_PI / 180.0;

const std::string kUrdf = std::string(CAPSTEP_SOURCE_DIR) + "/models/teensize.urdf";
const std::string kConfig = std::string(CAPSTEP_SOURCE_DIR) + "/config/robot.yaml";

Eigen::Matrix3d rpy(double r, double p, double y) {
  return (Eigen::AngleAxisd(y, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(p, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(r, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

// Earth field: north = world +x, y west; inclination 60 deg down; magnetic north `decl` east of true.
Eigen::Vector3d field_in_world(double decl) {
  const double incl = 60.0 * kDeg;
  return Eigen::AngleAxisd(-decl, Eigen::Vector3d::UnitZ()) *
         Eigen::Vector3d(std::cos(incl), 0.0, -std::sin(incl));
}

// The angle between two attitudes' z axes (tilt error) and their yaw difference.
double tilt_error(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return std::acos(std::clamp(a.row(2).dot(b.row(2)), -1.0, 1.0));
}
double yaw_error(double a, double b) { return std::abs(std::remainder(a - b, 2 * M_PI)); }

struct Sim {
  RobotModel m = RobotModel::load(kUrdf, kConfig);
  AttitudeEstimatorModel em = make_attitude_estimator_model(m);
  AttitudeEstimatorData d;
  std::mt19937_64 rng{9};
  std::normal_distribution<double> noise{0.0, 1.0};
  double decl = em.params.declination_rad;

  // A static robot at attitude R (trunk); IMU and compass in the configured mounting.
  ImuSample sample(const Eigen::Matrix3d& R, const Eigen::Vector3d& gyro_bias, double acc_noise = 0.02,
                   const Eigen::Vector3d& extra_acc_world = Eigen::Vector3d::Zero()) {
    ImuSample s;
    s.valid = true;
    s.stale = false;
    const Eigen::Vector3d acc_t = R.transpose() * (Eigen::Vector3d(0, 0, kStandardGravity) + extra_acc_world);
    const Eigen::Vector3d mag_t = R.transpose() * field_in_world(decl);
    const Eigen::Vector3d gyro_t = gyro_bias;
    const Eigen::Vector3d acc_i = em.R_trunk_imu.transpose() * acc_t;
    const Eigen::Vector3d gyro_i = em.R_trunk_imu.transpose() * gyro_t;
    const Eigen::Vector3d mag_i = em.R_trunk_compass.transpose() * mag_t + em.params.hard_iron;
    for (int k = 0; k < 3; ++k) {
      s.acc_in_imu_m_s2[static_cast<std::size_t>(k)] = acc_i[k] + acc_noise * noise(rng);
      s.gyro_in_imu_rad_s[static_cast<std::size_t>(k)] = gyro_i[k] + 0.002 * noise(rng);
      s.mag_in_imu[static_cast<std::size_t>(k)] = mag_i[k] + 0.005 * noise(rng);
    }
    return s;
  }
};

TEST(AttitudeEstimator, ConvergesToStaticTiltAndTiltedCompassHeading) {
  Sim sim;
  const Eigen::Matrix3d truth = rpy(15 * kDeg, -20 * kDeg, 130 * kDeg);
  reset_attitude(sim.d, Eigen::Matrix3d::Identity());  // start wrong on purpose
  const Eigen::Vector3d bias(0.01, -0.015, 0.02);
  for (int i = 0; i < 60000; ++i) update_attitude(sim.em, sim.d, sim.sample(truth, bias), 0.001);
  EXPECT_LT(tilt_error(sim.d.R_world_trunk, truth), 0.5 * kDeg);
  EXPECT_LT(yaw_error(sim.d.heading_rad, 130 * kDeg), 2.0 * kDeg);
  EXPECT_LT((sim.d.gyro_bias_in_trunk - bias).norm(), 0.003);  // of 0.027 rad/s
  // The instantaneous tilt-compensated compass heading agrees too.
  EXPECT_LT(yaw_error(sim.d.mag_heading_rad, 130 * kDeg), 2.0 * kDeg);
}

TEST(AttitudeEstimator, HeadingWithTiltedCompassMount) {
  // Compass board mounted turned and tilted relative to the trunk, IMU upside down; robot tilted.
  Sim sim;
  sim.em.R_trunk_compass = rpy(30 * kDeg, -40 * kDeg, 100 * kDeg);
  sim.em.R_trunk_imu = rpy(M_PI, 0.0, 0.5);
  const Eigen::Matrix3d truth = rpy(-12 * kDeg, 18 * kDeg, -100 * kDeg);
  reset_attitude(sim.d, Eigen::Matrix3d::Identity());
  for (int i = 0; i < 60000; ++i) update_attitude(sim.em, sim.d, sim.sample(truth, Eigen::Vector3d::Zero()), 0.001);
  EXPECT_LT(tilt_error(sim.d.R_world_trunk, truth), 0.5 * kDeg);
  EXPECT_LT(yaw_error(sim.d.heading_rad, -100 * kDeg), 2.0 * kDeg);
}

TEST(AttitudeEstimator, RestingSamplesInitialiseFromAccelerometerAndCompass) {
  Sim sim;
  const Eigen::Matrix3d truth = rpy(-10 * kDeg, 25 * kDeg, -70 * kDeg);
  for (int i = 0; i < 20; ++i) {
    update_attitude(sim.em, sim.d, sim.sample(truth, Eigen::Vector3d::Zero(), 0.0), 0.001);
  }
  EXPECT_TRUE(sim.d.initialised);
  EXPECT_LT(tilt_error(sim.d.R_world_trunk, truth), 0.5 * kDeg);
  EXPECT_LT(yaw_error(sim.d.heading_rad, -70 * kDeg), 2.0 * kDeg);
}

TEST(AttitudeEstimator, InitialisesOnlyFromARestingSample) {
  // A robot dropped onto its feet: free fall (0 g), then the landing's specific force ramps up
  // with a sideways component. None of it is "up"; the first sample near 1 g is.
  Sim sim;
  const Eigen::Matrix3d truth = rpy(4 * kDeg, -3 * kDeg, 20 * kDeg);
  for (const double g_fraction : {0.0, 0.1, 0.18, 0.5, 0.8}) {
    ImuSample s = sim.sample(truth, Eigen::Vector3d::Zero(), 0.0,
                             Eigen::Vector3d(0.4, 0.0, (g_fraction - 1.0) * kStandardGravity));
    update_attitude(sim.em, sim.d, s, 0.001);
    EXPECT_FALSE(sim.d.initialised) << "initialised from a " << g_fraction << " g sample";
  }
  // Then resting samples: initialised from their mean once there are 20 in a row.
  for (int i = 0; i < 19; ++i) {
    update_attitude(sim.em, sim.d, sim.sample(truth, Eigen::Vector3d::Zero()), 0.001);
  }
  EXPECT_FALSE(sim.d.initialised);
  update_attitude(sim.em, sim.d, sim.sample(truth, Eigen::Vector3d::Zero()), 0.001);
  ASSERT_TRUE(sim.d.initialised);
  EXPECT_LT(tilt_error(sim.d.R_world_trunk, truth), 0.5 * kDeg);
}

// A robot set down again and again (the push experiment resets it after every fall): each time
// it initialises from samples taken while it still settles (here 0.03 rad off), then stands
// 0.5 s. The initial error is not a gyro bias: the bias must not grow from reset to reset.
TEST(AttitudeEstimator, ResetsDoNotWindUpTheGyroBias) {
  Sim sim;
  const Eigen::Matrix3d level = Eigen::Matrix3d::Identity();
  for (int reset = 0; reset < 40; ++reset) {
    reset_attitude(sim.d);
    for (int i = 0; i < 20; ++i)
      update_attitude(sim.em, sim.d,
                      sim.sample(level, Eigen::Vector3d::Zero(), 0.0,
                                 Eigen::Vector3d(0.3, 0.0, 0.0)),
                      0.001);
    ASSERT_TRUE(sim.d.initialised);
    for (int i = 0; i < 500; ++i)
      update_attitude(sim.em, sim.d, sim.sample(level, Eigen::Vector3d::Zero(), 0.0), 0.001);
  }
  EXPECT_LT(sim.d.gyro_bias_in_trunk.norm(), 1e-3) << sim.d.gyro_bias_in_trunk.transpose();
  // A long stand still learns a real bias once the attitude has converged.
  const Eigen::Vector3d bias(0.01, -0.02, 0.0);
  for (int i = 0; i < 120000; ++i)
    update_attitude(sim.em, sim.d, sim.sample(level, bias, 0.0), 0.001);
  EXPECT_LT((sim.d.gyro_bias_in_trunk - bias).head<2>().norm(), 2e-3)
      << sim.d.gyro_bias_in_trunk.transpose();
}

TEST(AttitudeEstimator, TiltConvergenceRateDoesNotDependOnTheImuRate) {
  // Loop at 1 kHz, IMU fresh every cycle or every 2.5 cycles (400 Hz): from the same 10 deg
  // error, the tilt error after 1 s must be the same (the gains are per second). Before the
  // corrections were integrated over the time since the previous fresh sample, a 400 Hz IMU
  // converged 2.5 times slower (time constant 2.5 s for kp = 1).
  const Eigen::Matrix3d truth = rpy(0.0, 0.0, 0.0);
  const double kp = Sim{}.em.params.kp_acc;
  double err[2] = {0.0, 0.0};
  for (int k = 0; k < 2; ++k) {
    Sim sim;
    sim.em.params.ki_acc = 0.0;
    sim.em.use_magnetometer = false;
    reset_attitude(sim.d, rpy(10 * kDeg, 0.0, 0.0));
    double next_fresh = 0.0;
    for (int i = 0; i < 1000; ++i) {
      const double t = i * 0.001;
      ImuSample s = sim.sample(truth, Eigen::Vector3d::Zero(), 0.0);
      s.stale = k == 1 && t + 1e-9 < next_fresh;
      if (!s.stale) next_fresh += k == 1 ? 0.0025 : 0.001;
      update_attitude(sim.em, sim.d, s, 0.001);
    }
    err[k] = tilt_error(sim.d.R_world_trunk, truth);
  }
  // 10 deg * exp(-kp * 1 s) after 1 s (small-angle, first order).
  EXPECT_NEAR(err[0], 10 * kDeg * std::exp(-kp), 0.3 * kDeg);
  EXPECT_NEAR(err[1], err[0], 0.1 * kDeg);
}

// Stepping: an upright trunk accelerating sideways at +-a for each step of T (the pendulum's
// omega^2 y, ~1 m/s^2 on the teen-size robot). The accelerometer then points a / g off the
// vertical. With the stepping gains (a tilt gain kp, the bias held) the filter is a first-order
// loop and follows that false tilt by at most (a / g) tanh(kp T / 2), the periodic steady state
// of a square wave. With the standing gains the error is much larger: kp is ten times higher, and
// the bias integrator winds up (a / g = 0.10 rad is the size of the bias window, so one half of
// each step is integrated and the other not).
double stepping_tilt_error(bool stepping, double* kp_used) {
  Sim sim;
  sim.em.use_magnetometer = false;
  const Eigen::Matrix3d truth = rpy(0.0, 0.0, 0.0);
  reset_attitude(sim.d, truth);
  constexpr double kA = 1.0, kT = 0.43;
  double worst = 0.0;
  for (int i = 0; i < 40000; ++i) {
    const double t = i * 0.001;
    const double side = std::fmod(t, 2 * kT) < kT ? 1.0 : -1.0;
    update_attitude(sim.em, sim.d,
                    sim.sample(truth, Eigen::Vector3d::Zero(), 0.0, Eigen::Vector3d(0, side * kA, 0)),
                    0.001, stepping);
    if (t > 30.0) worst = std::max(worst, tilt_error(sim.d.R_world_trunk, truth));  // settled
  }
  *kp_used = stepping ? sim.em.params.kp_acc_stepping : sim.em.params.kp_acc;
  return worst;
}

TEST(AttitudeEstimator, SidewaysAccelerationWhileSteppingIsNotTakenForATilt) {
  double kp_stand = 0.0, kp_step = 0.0;
  const double standing = stepping_tilt_error(false, &kp_stand);
  const double stepping = stepping_tilt_error(true, &kp_step);
  ASSERT_LT(kp_step, kp_stand);
  const double bound = std::tanh(kp_step * 0.43 / 2) / kStandardGravity;
  EXPECT_NEAR(stepping, bound, 0.15 * bound);
  EXPECT_GT(standing, 5.0 * stepping) << "the standing gains take the steps' acceleration for tilt";
}

TEST(AttitudeEstimator, TiltCompensatedHeadingClosedForm) {
  const double decl = 3.0 * kDeg;
  for (double yaw : {-170.0, -45.0, 0.0, 60.0, 179.0}) {
    const Eigen::Matrix3d R = rpy(25 * kDeg, -30 * kDeg, yaw * kDeg);
    const Eigen::Vector3d m_t = R.transpose() * field_in_world(decl);
    // Any yaw in the attitude passed in: only its tilt is used.
    const Eigen::Matrix3d wrong_yaw = rpy(25 * kDeg, -30 * kDeg, 0.0);
    EXPECT_NEAR(yaw_error(tilt_compensated_heading(wrong_yaw, m_t, decl), yaw * kDeg), 0.0, 1e-9);
  }
}

// Converge, then hit the accelerometer with 5 g spikes lasting 20 ms; returns the worst tilt error.
double spike_run(double gate) {
  Sim sim;
  sim.em.params.acc_gate_m_s2 = gate;
  const Eigen::Matrix3d truth = rpy(5 * kDeg, 8 * kDeg, 30 * kDeg);
  reset_attitude(sim.d, truth);
  for (int i = 0; i < 2000; ++i) update_attitude(sim.em, sim.d, sim.sample(truth, Eigen::Vector3d::Zero()), 0.001);
  double worst = 0.0;
  const Eigen::Vector3d spike_dirs[] = {{1, 0, 0}, {0, -1, 0}, {0.6, 0.8, 0}, {0, 0, -1}};
  for (const auto& dir : spike_dirs) {
    for (int i = 0; i < 20; ++i) {
      update_attitude(sim.em, sim.d, sim.sample(truth, Eigen::Vector3d::Zero(), 0.02,
                                                5.0 * kStandardGravity * dir.normalized()), 0.001);
      worst = std::max(worst, tilt_error(sim.d.R_world_trunk, truth));
    }
    for (int i = 0; i < 500; ++i) {
      update_attitude(sim.em, sim.d, sim.sample(truth, Eigen::Vector3d::Zero()), 0.001);
      worst = std::max(worst, tilt_error(sim.d.R_world_trunk, truth));
    }
  }
  return worst;
}

TEST(AttitudeEstimator, KeepsAttitudeThroughFiveGSpikes) {
  EXPECT_LT(spike_run(1.5), 0.5 * kDeg);
  // The same run without the gate loses more than 0.5 deg: the test can fail.
  EXPECT_GT(spike_run(1e3), 0.5 * kDeg);
}

TEST(AttitudeEstimator, TracksRotationFromGyro) {
  Sim sim;
  Eigen::Matrix3d truth = rpy(0, 0, 0.3);
  reset_attitude(sim.d, truth);
  const Eigen::Vector3d w(0.4, -0.3, 0.8);  // body rate
  double worst = 0.0;
  for (int i = 0; i < 2000; ++i) {
    truth = truth * Eigen::AngleAxisd(w.norm() * 0.001, w.normalized()).toRotationMatrix();
    ImuSample s = sim.sample(truth, w, 0.0);
    update_attitude(sim.em, sim.d, s, 0.001);
    worst = std::max(worst, tilt_error(sim.d.R_world_trunk, truth));
  }
  EXPECT_LT(worst, 0.5 * kDeg);
}

TEST(AttitudeEstimator, InvalidAndStaleSamples) {
  Sim sim;
  ImuSample s;
  s.valid = false;
  update_attitude(sim.em, sim.d, s, 0.001);
  EXPECT_FALSE(sim.d.initialised);
  reset_attitude(sim.d, Eigen::Matrix3d::Identity());
  s = sim.sample(Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero());
  s.stale = true;
  update_attitude(sim.em, sim.d, s, 0.001);
  EXPECT_FALSE(sim.d.acc_used);
}

TEST(AttitudeEstimator, NonFiniteReadingsDoNotPoisonTheAttitude) {
  Sim sim;
  const Eigen::Matrix3d truth = rpy(0.1, -0.05, 0.4);
  reset_attitude(sim.d, truth);
  for (int i = 0; i < 100; ++i) {
    ImuSample s = sim.sample(truth, Eigen::Vector3d::Zero());
    if (i % 3 == 0) s.gyro_in_imu_rad_s[1] = std::nan("");
    if (i % 3 == 1) s.acc_in_imu_m_s2[0] = std::numeric_limits<double>::infinity();
    if (i % 3 == 2) s.mag_in_imu[2] = std::nan("");
    update_attitude(sim.em, sim.d, s, 0.001);
  }
  EXPECT_TRUE(sim.d.R_world_trunk.allFinite());
  EXPECT_LT(tilt_error(sim.d.R_world_trunk, truth), 0.5 * kDeg);
}

TEST(AttitudeEstimator, SensorOnMovingLinkIsRejected) {
  std::ifstream in(kConfig);
  std::stringstream yaml;
  yaml << in.rdbuf();
  std::string text = yaml.str();
  const auto pos = text.find("  link: imu_link");
  text.replace(pos, std::string("  link: imu_link").size(), "  link: head");
  std::ifstream u(kUrdf);
  std::stringstream urdf;
  urdf << u.rdbuf();
  const RobotModel m = RobotModel::from_strings(urdf.str(), text, "teensize.urdf", "robot.yaml");
  EXPECT_THROW(make_attitude_estimator_model(m), std::runtime_error);
}

}  // namespace
}  // namespace capstep::control
