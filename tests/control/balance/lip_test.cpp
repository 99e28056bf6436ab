// LIP closed forms against an independent RK4 integration of ydd = omega^2 y.
#include "control/balance/lip.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace capstep::control {
namespace {

constexpr double kOmega = 4.0;

LipState rk4(LipState s, double omega, double t, double dt = 1e-5) {
  const int n = static_cast<int>(std::round(std::abs(t) / dt));
  const double h = (t >= 0 ? 1.0 : -1.0) * std::abs(t) / n;
  const double w2 = omega * omega;
  for (int i = 0; i < n; ++i) {
    const double k1y = s.ydot, k1v = w2 * s.y;
    const double k2y = s.ydot + 0.5 * h * k1v, k2v = w2 * (s.y + 0.5 * h * k1y);
    const double k3y = s.ydot + 0.5 * h * k2v, k3v = w2 * (s.y + 0.5 * h * k2y);
    const double k4y = s.ydot + h * k3v, k4v = w2 * (s.y + h * k3y);
    s.y += h / 6.0 * (k1y + 2 * k2y + 2 * k3y + k4y);
    s.ydot += h / 6.0 * (k1v + 2 * k2v + 2 * k3v + k4v);
  }
  return s;
}

// Crossing times of x found by integrating and bracketing sign changes (independent of the
// closed-form root formula).
std::vector<double> crossings_by_integration(LipState s, double omega, double x, double t_end) {
  std::vector<double> out;
  const double dt = 1e-4;
  for (double t = 0.0; t < t_end; t += dt) {
    const LipState n = rk4(s, omega, dt, dt / 10);
    if ((s.y - x) * (n.y - x) <= 0.0 && s.y != n.y) {
      out.push_back(t + dt * (x - s.y) / (n.y - s.y));
    }
    s = n;
  }
  return out;
}

TEST(Lip, OmegaFromHeight) {
  EXPECT_NEAR(lip_omega(0.5, 9.81), 4.4294469, 1e-6);
  EXPECT_TRUE(std::isnan(lip_omega(0.0)));
  EXPECT_TRUE(std::isnan(lip_omega(-1.0)));
}

TEST(Lip, PropagateMatchesRk4ForwardAndBackward) {
  for (const LipState s0 : {LipState{0.05, -0.2}, LipState{0.1, 0.3}, LipState{-0.02, 0.7}}) {
    for (const double t : {0.05, 0.3, 0.8, -0.4}) {
      const LipState a = lip_propagate(s0, kOmega, t);
      const LipState b = rk4(s0, kOmega, t);
      EXPECT_NEAR(a.y, b.y, 1e-9 * (1 + std::abs(b.y)));
      EXPECT_NEAR(a.ydot, b.ydot, 1e-9 * (1 + std::abs(b.ydot)));
    }
  }
}

TEST(Lip, EnergyIsConservedAlongIntegratedTrajectory) {
  const LipState s0{0.07, -0.25};
  const double e0 = lip_orbital_energy(s0, kOmega);
  EXPECT_NEAR(e0, 0.5 * 0.0625 - 0.5 * 16 * 0.0049, 1e-15);
  EXPECT_NEAR(lip_orbital_energy(rk4(s0, kOmega, 0.7), kOmega), e0, 1e-10);
  EXPECT_DOUBLE_EQ(lip_energy_of_apex(0.05, kOmega), -0.5 * 16 * 0.0025);
}

TEST(Lip, TimeToLocationIsTheLaterCrossing) {
  // Moving toward the pivot with E < 0: crosses x = 0.06 on the way in and on the way out.
  const LipState s0{0.08, -0.3};
  const auto c = crossings_by_integration(s0, kOmega, 0.06, 1.5);
  ASSERT_EQ(c.size(), 2u);
  EXPECT_NEAR(lip_time_to_location(s0, kOmega, 0.06), c[1], 2e-6);
  // After the later crossing it lies in the past: negative.
  const double t_exit = lip_time_to_location(s0, kOmega, 0.06);
  const LipState later = lip_propagate(s0, kOmega, t_exit + 0.1);
  EXPECT_NEAR(lip_time_to_location(later, kOmega, 0.06), -0.1, 1e-9);
  // Beyond the apex: never reached.
  const double apex = lip_apex_location(s0, kOmega);
  EXPECT_TRUE(std::isnan(lip_time_to_location(s0, kOmega, 0.5 * apex)));
}

TEST(Lip, TimeToLocationSingleCrossingWhenEnergyPositive) {
  const LipState s0{0.05, 0.4};  // E > 0 moving away
  const auto c = crossings_by_integration(s0, kOmega, 0.12, 1.0);
  ASSERT_EQ(c.size(), 1u);
  EXPECT_NEAR(lip_time_to_location(s0, kOmega, 0.12), c[0], 2e-6);
  // c1 == 0 (on the zero-energy line toward the pivot): y = y0 e^{-omega t}.
  const LipState z{0.1, -0.4};
  EXPECT_NEAR(lip_time_to_location(z, kOmega, 0.05), std::log(2.0) / kOmega, 1e-12);
}

TEST(Lip, TimeToApexAndApexLocation) {
  const LipState s0{0.09, -0.3};
  const double ta = lip_time_to_apex(s0, kOmega);
  const LipState at_apex = rk4(s0, kOmega, ta);
  EXPECT_NEAR(at_apex.ydot, 0.0, 1e-9);
  EXPECT_NEAR(at_apex.y, lip_apex_location(s0, kOmega), 1e-9);
  EXPECT_LT(lip_time_to_apex(LipState{0.09, 0.3}, kOmega), 0.0);            // apex in the past
  EXPECT_TRUE(std::isnan(lip_time_to_apex(LipState{0.02, -0.5}, kOmega)));  // crosses
  EXPECT_TRUE(std::isnan(lip_apex_location(LipState{0.02, -0.5}, kOmega)));
  EXPECT_NEAR(lip_apex_location(LipState{-0.09, 0.3}, kOmega),
              -lip_apex_location(LipState{0.09, -0.3}, kOmega), 1e-15);
}

TEST(Lip, TimeToVelocity) {
  const LipState s0{0.09, -0.3};
  const double t = lip_time_to_velocity(s0, kOmega, 0.2);
  EXPECT_GT(t, 0.0);
  EXPECT_NEAR(rk4(s0, kOmega, t).ydot, 0.2, 1e-8);
  EXPECT_NEAR(lip_time_to_velocity(s0, kOmega, 0.0), lip_time_to_apex(s0, kOmega), 1e-12);
}

TEST(Lip, OriginPlacesTheNextApex) {
  const double alpha = 0.04;
  for (const double v : {0.05, 0.2, 0.6}) {
    const LipState exchange{0.06, v};
    const double p = lip_origin(exchange, kOmega, -alpha, 0.0);
    EXPECT_NEAR(p - exchange.y, std::sqrt(v * v / (kOmega * kOmega) + alpha * alpha), 1e-15);
    // Integrate about the new pivot and check the apex distance.
    const LipState rel{exchange.y - p, v};
    const double ta = lip_time_to_apex(rel, kOmega);
    ASSERT_GT(ta, 0.0);
    EXPECT_NEAR(rk4(rel, kOmega, ta).y, -alpha, 1e-9);
  }
  EXPECT_TRUE(std::isnan(lip_origin(LipState{0.0, 0.1}, kOmega, 0.0, 0.5)));
}

// The ZMP offset that makes the CoM reach x at time t: integrate ydd = omega^2 (y - z) about z.
TEST(Lip, ZmpToReachBringsTheCoMToTheLocationOnTime) {
  for (const LipState s0 : {LipState{0.05, -0.2}, LipState{0.07, 0.05}, LipState{0.03, 0.4}}) {
    for (const double t : {0.02, 0.2, 0.43}) {
      const double x = 0.08;
      const double z = lip_zmp_to_reach(s0, kOmega, x, t);
      ASSERT_TRUE(std::isfinite(z));
      const LipState end = rk4(LipState{s0.y - z, s0.ydot}, kOmega, t);
      EXPECT_NEAR(end.y + z, x, 1e-8) << s0.y << " " << s0.ydot << " t " << t;
    }
  }
  // On the orbit that reaches x at t anyway, no offset is needed.
  const LipState on_orbit = lip_propagate(LipState{0.08, 0.0}, kOmega, -0.3);
  EXPECT_NEAR(lip_zmp_to_reach(on_orbit, kOmega, 0.08, 0.3), 0.0, 1e-12);
  EXPECT_TRUE(std::isnan(lip_zmp_to_reach(on_orbit, kOmega, 0.08, 0.0)));
  EXPECT_TRUE(std::isnan(lip_zmp_to_reach(on_orbit, kOmega, 0.08, -0.1)));
}

}  // namespace
}  // namespace capstep::control
