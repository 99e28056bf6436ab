// Several worlds in several threads: each world has its own ODE threading implementation and
// each thread its own ODE thread data, so they step concurrently without crashing (the shared
// default implementation crashes ODE 0.16.2), and dWorldStep runs stay bit-identical to serial
// ones. (QuickStep's constraint reordering shares one process-wide generator: concurrent
// QuickStep worlds are not reproducible; use worker processes for that.)
#include "sim/simulation.hpp"

#include "tests/sim/robot_fixture.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <thread>
#include <vector>

namespace capstep::sim {
namespace {

std::vector<double> final_state(std::uint64_t seed, Solver solver) {
  SimConfig c = testing::shipped_sim_config();
  c.physics.solver = solver;
  Simulation sim(testing::shipped_robot(), c);
  sim.reset(seed);
  sim.push_impulse(Eigen::Vector3d(2.0, 1.0, 0.0));
  sim.advance(0.4);
  std::vector<double> out;
  for (std::size_t b = 0; b < sim.world().body_count(); ++b) {
    const dReal* p = dBodyGetPosition(sim.world().ode_body(b));
    const dReal* v = dBodyGetLinearVel(sim.world().ode_body(b));
    out.insert(out.end(), {p[0], p[1], p[2], v[0], v[1], v[2]});
  }
  SensorFrame f{};
  sim.read_sensors(f);
  out.insert(out.end(), f.imu.gyro_in_imu_rad_s.begin(), f.imu.gyro_in_imu_rad_s.end());
  return out;
}

TEST(ParallelWorlds, TwoWorldsStepInTwoThreads) {
  const auto serial_a = final_state(11, Solver::dworldstep);
  const auto serial_b = final_state(12, Solver::dworldstep);
  std::vector<double> par_a, par_b, qs_a, qs_b;
  std::thread ta([&] {
    par_a = final_state(11, Solver::dworldstep);
    qs_a = final_state(11, Solver::quickstep);
  });
  std::thread tb([&] {
    par_b = final_state(12, Solver::dworldstep);
    qs_b = final_state(12, Solver::quickstep);
  });
  ta.join();
  tb.join();
  ASSERT_EQ(par_a.size(), serial_a.size());
  EXPECT_EQ(std::memcmp(par_a.data(), serial_a.data(), par_a.size() * sizeof(double)), 0);
  EXPECT_EQ(std::memcmp(par_b.data(), serial_b.data(), par_b.size() * sizeof(double)), 0);
  EXPECT_EQ(qs_a.size(), serial_a.size());  // QuickStep worlds ran concurrently too
  EXPECT_EQ(qs_b.size(), serial_b.size());
}

}  // namespace
}  // namespace capstep::sim

namespace capstep::sim {
namespace {

TEST(ParallelWorlds, WorldBuiltInOneThreadStepsInAnother) {
  // The loop thread is rarely the thread that configured the hardware: stepping there must
  // allocate ODE's thread data on first use instead of crashing.
  Simulation sim(testing::shipped_robot(), testing::shipped_sim_config());
  std::thread loop([&] { sim.advance(0.2); });
  loop.join();
  EXPECT_NEAR(sim.time_s(), 0.2, 1e-9);
  EXPECT_EQ(sim.fall(), FallReason::none);
}

}  // namespace
}  // namespace capstep::sim
