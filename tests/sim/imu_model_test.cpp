// IMU and compass: noiseless readings equal the ground truth and the closed forms (at rest, in
// free fall, spinning), noise statistics match the configured density, sample rate, range.
#include "sim/imu_model.hpp"

#include "sim/simulated_hardware.hpp"
#include "sim/simulation.hpp"
#include "tests/sim/test_robots.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace capstep::sim {
namespace {

SimConfig noiseless() {
  SimConfig c;
  c.noise = false;
  c.imu.quantize = false;
  c.imu.rate_hz = 1000.0;
  return c;
}

RobotDescription tilted_imu_box() {
  RobotDescription r = testing::single_box(2.0, {0.2, 0.15, 0.1}, true);
  r.bodies[0].is_foot = true;
  r.X_imu_link_imu.linear() =
      Eigen::AngleAxisd(0.3, Eigen::Vector3d(1.0, -2.0, 0.5).normalized()).toRotationMatrix();
  r.X_imu_link_imu.translation() = Eigen::Vector3d(0.05, 0.02, 0.03);
  return r;
}

Eigen::Vector3d v3(const std::array<double, 3>& a) { return {a[0], a[1], a[2]}; }

TEST(ImuModel, NoiselessReadingsEqualGroundTruthAtRest) {
  const RobotDescription r = tilted_imu_box();
  Simulation sim(r, noiseless());
  sim.advance(1.0);
  SensorFrame f{};
  sim.read_sensors(f);
  const GroundTruth g = sim.ground_truth();
  const ImuModel& imu = sim.imu();
  EXPECT_TRUE(f.imu.valid);
  EXPECT_LT((v3(f.imu.acc_in_imu_m_s2) - imu.ideal_acc(g.imu)).norm(), 1e-12);
  EXPECT_LT((v3(f.imu.gyro_in_imu_rad_s) - imu.ideal_gyro(g.imu)).norm(), 1e-12);
  EXPECT_LT((v3(f.imu.mag_in_imu) - imu.ideal_mag(g.imu)).norm(), 1e-12);
  // Closed form at rest: the accelerometer reads +g along world up, seen in the IMU frame.
  const Eigen::Matrix3d R_world_imu = g.X_world_trunk.linear() * r.X_imu_link_imu.linear();
  const Eigen::Vector3d up_in_imu = R_world_imu.transpose() * Eigen::Vector3d(0, 0, 9.81);
  EXPECT_LT((v3(f.imu.acc_in_imu_m_s2) - up_in_imu).norm(), 1e-3);
  EXPECT_LT(v3(f.imu.gyro_in_imu_rad_s).norm(), 1e-3);
}

TEST(ImuModel, FreeFallReadsZeroAndSpinReadsTheRateInTheImuFrame) {
  RobotDescription r = tilted_imu_box();
  r.bodies[0].shapes.clear();
  SimConfig c = noiseless();
  Simulation sim(r, c);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation().z() = 5.0;
  sim.world().place(nullptr, X);
  // Spin about a principal axis (z): steady, torque-free, so omega stays constant.
  const Eigen::Vector3d omega(0.0, 0.0, 2.0);
  dBodySetAngularVel(sim.world().ode_body(0), omega.x(), omega.y(), omega.z());
  for (int k = 0; k < 200; ++k) sim.step();
  SensorFrame f{};
  sim.read_sensors(f);
  const GroundTruth g = sim.ground_truth();
  const Eigen::Matrix3d R_world_imu = g.X_world_trunk.linear() * r.X_imu_link_imu.linear();
  EXPECT_LT((v3(f.imu.gyro_in_imu_rad_s) - R_world_imu.transpose() * omega).norm(), 1e-9);
  // The mount is off the spin axis: it reads the centripetal acceleration -w^2 r, nothing else.
  const Eigen::Vector3d r_in_world = g.X_world_trunk.linear() * r.X_imu_link_imu.translation();
  Eigen::Vector3d centripetal = -omega.squaredNorm() * r_in_world;
  centripetal.z() = 0.0;
  EXPECT_LT((v3(f.imu.acc_in_imu_m_s2) - R_world_imu.transpose() * centripetal).norm(), 0.02);
}

TEST(ImuModel, MagnetometerGivesHeadingInclinationAndStrength) {
  SimConfig c = noiseless();
  c.magnetometer.north_heading_rad = 0.7;
  c.magnetometer.inclination_rad = 1.1;
  c.magnetometer.strength_au = 0.8;
  ImuModel imu(c.imu, c.magnetometer, 9.81, false);
  ImuTruth t;  // IMU aligned with the world
  const Eigen::Vector3d m = imu.ideal_mag(t);
  EXPECT_NEAR(std::atan2(m.y(), m.x()), 0.7, 1e-12);
  EXPECT_NEAR(std::atan2(-m.z(), m.head<2>().norm()), 1.1, 1e-12);
  EXPECT_NEAR(m.norm(), 0.8, 1e-12);
  // Yawing the IMU by psi rotates the horizontal field by -psi in the IMU frame.
  t.R_world_imu = Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Vector3d m2 = imu.ideal_mag(t);
  EXPECT_NEAR(std::atan2(m2.y(), m2.x()), 0.2, 1e-12);
}

TEST(ImuModel, NoiseStatisticsMatchTheConfiguredDensity) {
  ImuConfig ic;
  ic.rate_hz = 400.0;
  ic.gyro_noise_density_rad_s_rthz = 2e-3;
  ic.acc_noise_density_m_s2_rthz = 4e-3;
  ic.gyro_bias_rad_s = {0.01, -0.02, 0.0};
  ic.quantize = false;
  MagnetometerConfig mc;
  ImuModel imu(ic, mc, 9.81, true);
  imu.reset(42);
  ImuTruth truth;
  const int n = 400 * 200;  // 200 s of samples
  std::array<double, 3> sum{}, sum2{};
  double block = 0.0, block_sum2 = 0.0, acc_sum = 0.0, acc_sum2 = 0.0;
  int blocks = 0;
  for (int k = 0; k < n; ++k) {
    ASSERT_TRUE(imu.update(k / 400.0, truth));
    const ImuReading& r = imu.latest();
    for (int a = 0; a < 3; ++a) {
      const double e = r.gyro_in_imu_rad_s(a) - ic.gyro_bias_rad_s[static_cast<std::size_t>(a)];
      sum[static_cast<std::size_t>(a)] += e;
      sum2[static_cast<std::size_t>(a)] += e * e;
    }
    const double ea = r.acc_in_imu_m_s2.z() - 9.81;
    acc_sum += ea;
    acc_sum2 += ea * ea;
    block += r.gyro_in_imu_rad_s.x() - 0.01;
    if ((k + 1) % 400 == 0) {  // 1 s averages: their deviation is the density itself
      block_sum2 += (block / 400.0) * (block / 400.0);
      block = 0.0;
      ++blocks;
    }
  }
  const double sigma = 2e-3 * std::sqrt(400.0);
  for (std::size_t a = 0; a < 3; ++a) {
    EXPECT_NEAR(std::sqrt(sum2[a] / n), sigma, 0.02 * sigma) << a;
    EXPECT_NEAR(sum[a] / n, 0.0, 4.0 * sigma / std::sqrt(n)) << a;
  }
  EXPECT_NEAR(std::sqrt(acc_sum2 / n), 4e-3 * 20.0, 0.02 * 4e-3 * 20.0);
  EXPECT_NEAR(acc_sum / n, 0.0, 4.0 * 0.08 / std::sqrt(n));
  EXPECT_NEAR(std::sqrt(block_sum2 / blocks), 2e-3, 0.15 * 2e-3);  // 200 blocks: ~5 % spread
}

TEST(ImuModel, SamplesAtItsRateAndFlagsStaleFrames) {
  SimConfig c = noiseless();
  c.imu.rate_hz = 400.0;
  RobotDescription r = tilted_imu_box();
  Simulation sim(r, c);
  SimulatedHardware hw(sim, SimulatedHardwareOptions{});
  hw.configure();
  hw.activate();
  SensorFrame f{};
  ActuatorCommand cmd{};
  int fresh = 0;
  std::uint32_t max_age = 0;
  for (int k = 0; k < 1000; ++k) {
    hw.write(cmd, 0);
    hw.read(f, 0);
    if (!f.imu.stale) ++fresh;
    max_age = std::max(max_age, f.imu.age_cycles);
  }
  EXPECT_EQ(fresh, 401);   // the first step's sample, then one every 2.5 ms up to t = 1 s
  EXPECT_EQ(max_age, 2U);  // 2.5 ms between samples at 1 ms cycles
}

TEST(ImuModel, ReadingsAreClampedToRangeAndQuantised) {
  ImuConfig ic;
  ic.gyro_range_rad_s = 10.0;
  ImuModel imu(ic, MagnetometerConfig{}, 9.81, false);
  ImuTruth t;
  t.omega_in_world = Eigen::Vector3d(50.0, -0.3001, 0.0);
  ASSERT_TRUE(imu.update(0.0, t));
  EXPECT_EQ(imu.latest().gyro_in_imu_rad_s.x(), 10.0);
  EXPECT_EQ(imu.latest().gyro_in_imu_rad_s.y(), std::round(-0.3001 * 512.0) / 512.0);
  EXPECT_EQ(imu.latest().acc_in_imu_m_s2.z(), 2511.0 / 256.0);  // 9.81 rounds to 2511 counts
}

}  // namespace
}  // namespace capstep::sim
