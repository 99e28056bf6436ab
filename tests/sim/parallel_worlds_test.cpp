// Several worlds in several threads: each world has its own ODE threading implementation, each
// thread its own ODE thread data and each world its own stream of ODE's random generator
// (QuickStep's constraint reordering, sim/ode_random.hpp), so they step concurrently without
// crashing (the shared default implementation crashes ODE 0.16.2) and both solvers' runs stay
// bit-identical to serial ones.
#include "sim/simulation.hpp"

#include "tests/sim/robot_fixture.hpp"

#include <gtest/gtest.h>

#include <cmath>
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

bool same(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

TEST(ParallelWorlds, TwoWorldsStepInTwoThreads) {
  for (const Solver solver : {Solver::dworldstep, Solver::quickstep}) {
    const auto serial_a = final_state(11, solver);
    const auto serial_b = final_state(12, solver);
    ASSERT_FALSE(same(serial_a, serial_b));  // the seeds differ, so must the runs
    std::vector<double> par_a, par_b;
    std::thread ta([&] { par_a = final_state(11, solver); });
    std::thread tb([&] { par_b = final_state(12, solver); });
    ta.join();
    tb.join();
    EXPECT_TRUE(same(par_a, serial_a)) << to_string(solver);
    EXPECT_TRUE(same(par_b, serial_b)) << to_string(solver);
  }
}

TEST(ParallelWorlds, QuickStepWorldsInterleavedInOneThreadStayReproducible) {
  // Each world draws QuickStep's reordering from its own stream, so stepping another world in
  // between (here: in the same thread, step for step) changes nothing.
  const auto alone = final_state(21, Solver::quickstep);
  SimConfig c = testing::shipped_sim_config();
  Simulation a(testing::shipped_robot(), c);
  Simulation b(testing::shipped_robot(), c);
  a.reset(21);
  b.reset(22);
  a.push_impulse(Eigen::Vector3d(2.0, 1.0, 0.0));
  b.push_impulse(Eigen::Vector3d(2.0, 1.0, 0.0));
  const auto steps = std::lround(0.4 / a.step_s());
  for (long k = 0; k < steps; ++k) {
    a.step();
    b.step();
  }
  std::vector<double> out;
  for (std::size_t i = 0; i < a.world().body_count(); ++i) {
    const dReal* p = dBodyGetPosition(a.world().ode_body(i));
    const dReal* v = dBodyGetLinearVel(a.world().ode_body(i));
    out.insert(out.end(), {p[0], p[1], p[2], v[0], v[1], v[2]});
  }
  SensorFrame f{};
  a.read_sensors(f);
  out.insert(out.end(), f.imu.gyro_in_imu_rad_s.begin(), f.imu.gyro_in_imu_rad_s.end());
  EXPECT_TRUE(same(out, alone));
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
