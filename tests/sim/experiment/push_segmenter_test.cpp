#include "sim/experiment/push_segmenter.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace capstep::sim {
namespace {

// An ideal LIP stepping on the spot: apex alpha, exchange at delta, mirrored each step.
struct IdealWalker {
  double omega = 4.0, alpha = 0.04, delta = 0.06;
  double y = delta, ydot = 0.0;
  int l = 1;
  double t = 0.0;
  bool exchanged = false;
  IdealWalker() { ydot = -omega * std::sqrt(delta * delta - alpha * alpha); }
  LateralSample step(double dt) {
    // Exact LIP propagation in the mirrored frame.
    const double ym = l * y, ydm = l * ydot;
    const double c = std::cosh(omega * dt), s = std::sinh(omega * dt);
    double ym1 = ym * c + ydm / omega * s, ydm1 = ym * omega * s + ydm * c;
    exchanged = false;
    if (ym1 >= delta && ydm1 > 0) {  // exchange: new support on the other side
      l = -l;
      ym1 = delta;  // the nominal exchange state, so the orbit energy stays exactly nominal
      ydm1 = -omega * std::sqrt(delta * delta - alpha * alpha);
      exchanged = true;
    }
    y = l * ym1;
    ydot = l * ydm1;
    t += dt;
    return {t, y, ydot, l, exchanged};
  }
};

TEST(PushSegmenter, NominalWalkingHasNoExcessEnergy) {
  IdealWalker w;
  PushSegmenter seg({w.omega, w.alpha, 2.0, 0.01, 0.005});
  for (int i = 0; i < 2000; ++i) seg.on_cycle(w.step(0.001));
  seg.on_push(w.t, 0.0, 0.5, "timing", 0, 0);
  for (int i = 0; i < 2100; ++i) seg.on_cycle(w.step(0.001));
  auto r = seg.take_finished();
  ASSERT_TRUE(r.has_value());
  EXPECT_FALSE(r->fell);
  ASSERT_GE(r->step_excess_energy.size(), 3u);
  for (double e : r->step_excess_energy) EXPECT_LT(e, 1e-4);
  EXPECT_NEAR(static_cast<double>(r->excess_energy_series.size()), 200.0, 2.0);
  EXPECT_NEAR(static_cast<double>(r->trajectory.size()), 400.0, 2.0);
  for (const auto& p : r->trajectory) EXPECT_GT(p.y_m, 0.0);  // mirrored: always support side
}

// A LIP pivoting 3 cm outside each sole (a compliant ankle, controller.identified_pivot): its
// orbit has no excess energy about the pivot, while measured about the sole the nominal orbit's
// energy swings within every step.
TEST(PushSegmenter, APivotingWalkerHasNoExcessEnergyAboutItsPivot) {
  const double p = -0.03;
  IdealWalker w;  // its state is about the pivot; the segmenter sees it from the sole, where
                  // the apex lies at alpha + p
  PushSegmenter about_pivot({w.omega, w.alpha + p, 2.0, 0.01, 0.005, 0.025, p});
  PushSegmenter about_sole({w.omega, w.alpha + p, 2.0, 0.01, 0.005});
  for (int i = 0; i < 2000; ++i) {
    LateralSample s = w.step(0.001);
    s.y_m += s.support_sign * p;
    about_pivot.on_cycle(s);
    about_sole.on_cycle(s);
  }
  about_pivot.on_push(w.t, 0.0, 0.5, "timing", 0, 0);
  about_sole.on_push(w.t, 0.0, 0.5, "timing", 0, 0);
  for (int i = 0; i < 2100; ++i) {
    LateralSample s = w.step(0.001);
    s.y_m += s.support_sign * p;
    about_pivot.on_cycle(s);
    about_sole.on_cycle(s);
  }
  const auto rp = about_pivot.take_finished(), rs = about_sole.take_finished();
  ASSERT_TRUE(rp.has_value() && rs.has_value());
  double max_pivot = 0.0, max_sole = 0.0;
  for (double e : rp->excess_energy_series) max_pivot = std::max(max_pivot, e);
  for (double e : rs->excess_energy_series) max_sole = std::max(max_sole, e);
  EXPECT_LT(max_pivot, 1e-4);
  EXPECT_GT(max_sole, 0.005);  // J/kg: a 2 N s push on 13.5 kg is ~0.03
}

TEST(PushSegmenter, AVelocityKickShowsAsExcessEnergyOfThePushedStep) {
  IdealWalker w;
  PushSegmenter seg({w.omega, w.alpha, 2.0, 0.01, 0.005});
  for (int i = 0; i < 1500; ++i) seg.on_cycle(w.step(0.001));
  seg.on_push(w.t, 1.0, 0.3, "timing", 0, 0);
  w.ydot += 0.05 * w.l;  // kick outward in the mirrored frame: more energy
  const double expected = std::abs(PushSegmenter::orbital_energy(w.y, w.ydot, w.omega) +
                                   0.5 * w.omega * w.omega * w.alpha * w.alpha);
  for (int i = 0; i < 300; ++i) seg.on_cycle(w.step(0.001));
  seg.on_fall(w.t);
  auto r = seg.take_finished();
  ASSERT_TRUE(r.has_value());
  EXPECT_TRUE(r->fell);
  EXPECT_NEAR(r->time_to_fall_s, 0.3, 1e-9);
  ASSERT_GE(r->excess_energy_series.size(), 1u);
  EXPECT_NEAR(r->excess_energy_series[0], expected, 1e-3 * expected + 1e-9);
  EXPECT_LT(r->step_excess_energy[kPrePushStep], 1e-4);
}

// The push job ends each window itself when the next push is due: close() finishes the record
// as recovered at that time, and a later fall belongs to no push.
TEST(PushSegmenter, CloseEndsTheWindowWithoutAFall) {
  IdealWalker w;
  PushSegmenter seg({w.omega, w.alpha, 10.0, 0.01, 0.005});
  for (int i = 0; i < 1000; ++i) seg.on_cycle(w.step(0.001));
  seg.on_push(w.t, 0.5, 0.3, "timing", 0, 0);
  for (int i = 0; i < 3300; ++i) seg.on_cycle(w.step(0.001));
  EXPECT_TRUE(seg.recording()) << "the 10 s window is still open";
  EXPECT_FALSE(seg.take_finished().has_value());
  seg.close(w.t);
  EXPECT_FALSE(seg.recording());
  seg.on_fall(w.t + 0.1);
  auto r = seg.take_finished();
  ASSERT_TRUE(r.has_value());
  EXPECT_FALSE(r->fell);
  EXPECT_NEAR(static_cast<double>(r->excess_energy_series.size()), 330.0, 2.0);
}

// calm_steps() is how the push job tells that the robot has recovered: it counts the completed
// steps near the nominal orbit; a step off the orbit, a push or a reset starts it again from 0.
TEST(PushSegmenter, CalmStepsCountStepsBackOnTheNominalOrbit) {
  IdealWalker w;
  PushSegmenterOptions o{w.omega, w.alpha, 10.0, 0.01, 0.005};
  o.calm_excess_j_kg = 0.002;  // J/kg; E_nom = -0.0128 J/kg
  PushSegmenter seg(o);
  auto walk_steps = [&](int steps) {
    for (int n = 0; n < steps;) {
      const LateralSample s = w.step(0.001);
      seg.on_cycle(s);
      n += s.exchanged ? 1 : 0;
    }
  };
  walk_steps(4);
  EXPECT_EQ(seg.calm_steps(), 4) << "each exchange closes a calm step (the first a partial one)";
  // At the apex (tau = 0.24 s into the step) an outward kick of 0.15 m/s adds 0.011 J/kg for the
  // rest of the step.
  for (int i = 0; i < 240; ++i) seg.on_cycle(w.step(0.001));
  w.ydot += 0.15 * w.l;
  walk_steps(1);
  EXPECT_EQ(seg.calm_steps(), 0) << "a step off the orbit resets the count, push or not";
  walk_steps(2);  // the ideal walker's exchange puts it back on the orbit
  EXPECT_EQ(seg.calm_steps(), 2);
  seg.on_push(w.t, 0.0, 0.3, "timing", 0, 0);
  EXPECT_EQ(seg.calm_steps(), 0) << "a push starts the count again";
  walk_steps(1);
  EXPECT_EQ(seg.calm_steps(), 1);
  seg.on_reset();
  EXPECT_EQ(seg.calm_steps(), 0);
}

}  // namespace
}  // namespace capstep::sim
