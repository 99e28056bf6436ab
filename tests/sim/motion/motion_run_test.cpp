// The shipped motions in ODE (lockstep, open loop): the lying placement a get-up starts from; the
// kicks and sit-down/stand-up end standing.
#include "sim/motion_run.hpp"
#include "sim/motion_trace.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "control/motion/motion_file.hpp"
#include "tests/sim/robot_fixture.hpp"

namespace capstep::sim {
namespace {

using testing::shipped_model;
using testing::shipped_robot;
using testing::shipped_sim_config;

constexpr double kPeriodS = 0.001;

control::Motion shipped_motion(const std::string& name) {
  return control::load_motion(shipped_model(),
                              std::string(CAPSTEP_SOURCE_DIR) + "/motions/" + name + ".yaml");
}

/// CAPSTEP_MOTION_TRACE=1 prints the ground truth every 0.2 s (for tuning).
MotionObserver observer() {
  return std::getenv("CAPSTEP_MOTION_TRACE") != nullptr ? print_motion_trace : nullptr;
}

std::string describe(const MotionRunResult& r) {
  char b[256];
  std::snprintf(b, sizeof b,
                "played %.2f s, tilt %.1f deg, trunk z %.3f m, feet %d, other %d, peak torque "
                "%.0f %% (joint %d), %.2f s at the torque limit",
                r.duration_s, r.final_tilt_rad * 180.0 / M_PI, r.final_trunk_height_m,
                r.final_foot_points, r.final_other_points, 100.0 * r.peak_torque_fraction,
                r.peak_torque_joint, r.time_at_torque_limit_s);
  return b;
}

// The placement a get-up starts from: prone lies on its front, supine on its back, each seed a
// different posture and heading, at rest on the ground.
TEST(MotionInSim, PlacesTheRobotLyingProneOrSupineRandomisedPerSeed) {
  Simulation sim(shipped_robot(), shipped_sim_config());
  const auto& standing = shipped_robot().standing_q_rad;
  double last_yaw = 10.0;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    for (const Lying side : {Lying::prone, Lying::supine}) {
      sim.reset(seed);
      place_lying_randomised(sim, side, standing.data(), seed, 0.1, 0.15, 1.0);
      const Eigen::Matrix3d R = sim.world().link_pose(0).linear();
      // The trunk's forward axis (x) points down when prone, up when supine.
      if (side == Lying::prone)
        EXPECT_LT(R(2, 0), -0.8) << "seed " << seed;
      else
        EXPECT_GT(R(2, 0), 0.8) << "seed " << seed;
      EXPECT_LT(std::abs(R(2, 2)), 0.4) << "the trunk lies flat, seed " << seed;
      EXPECT_LT(sim.world().link_pose(0).translation().z(), 0.2);
      EXPECT_LT(sim.world().com_velocity().norm(), 0.05) << "at rest after settling";
      EXPECT_GT(sim.world().contacts().other_points, 0);
      const double yaw = std::atan2(R(1, 2), R(0, 2));  // the heading of the head
      EXPECT_GT(std::abs(yaw - last_yaw), 1e-3) << "each seed lies another way";
      last_yaw = yaw;
    }
  }
}

}  // namespace
}  // namespace capstep::sim

namespace capstep::sim {
namespace {

/// Plays `names` one after the other from standing; each must end upright on its feet without a
/// fall, the last one standing (a crouch is upright but lower).
void from_standing(std::initializer_list<const char*> names) {
  Simulation sim(testing::shipped_robot(), testing::shipped_sim_config());
  sim.reset(7);
  sim.advance(0.5);
  for (const char* name : names) {
    const control::Motion motion = shipped_motion(name);
    StandingCheck check;
    if (name != *(names.end() - 1)) check.min_height_fraction = 0.5;
    const MotionRunResult r = play_motion_in_sim(sim, motion, kPeriodS, 1.0, check, observer());
    std::printf("%s: %s\n", name, describe(r).c_str());
    EXPECT_TRUE(r.standing) << name << ": " << describe(r);
    EXPECT_EQ(sim.fall(), FallReason::none) << name << ": " << to_string(sim.fall());
  }
}

TEST(MotionInSim, SitDownThenStandUpEndsStanding) { from_standing({"sit_down", "stand_up"}); }

/// How far the kicking foot rises and swings ahead of the support foot (body CoMs, along the
/// trunk's heading), gathered every period.
struct KickSwing {
  std::size_t kick_body = 0, support_body = 0;
  double max_lift_m = 0.0, max_ahead_m = 0.0;
};

void watch_kick(const Simulation& sim, std::size_t, void* context) {
  auto& k = *static_cast<KickSwing*>(context);
  const Eigen::Vector3d kick = sim.world().body_com(k.kick_body);
  const Eigen::Vector3d support = sim.world().body_com(k.support_body);
  Eigen::Vector3d heading = sim.world().link_pose(0).linear().col(0);
  heading.z() = 0.0;
  heading.normalize();
  k.max_lift_m = std::max(k.max_lift_m, kick.z() - support.z());
  k.max_ahead_m = std::max(k.max_ahead_m, (kick - support).dot(heading));
}

/// The simulated body of a foot: the sole link's parent in the model.
std::size_t foot_body(control::Foot f) {
  const control::RobotModel& m = shipped_model();
  const control::Link& sole = m.link(static_cast<std::size_t>(m.sole_link(f)));
  const std::string& name = m.link(static_cast<std::size_t>(sole.parent)).name;
  return static_cast<std::size_t>(shipped_robot().find_body(name));
}

/// A kick on three seeds: the kicking foot rises and swings ahead, the robot ends standing and
/// never falls.
void kick(const char* name, control::Foot kicking) {
  const control::Motion motion = shipped_motion(name);
  const control::Foot support =
      kicking == control::Foot::left ? control::Foot::right : control::Foot::left;
  Simulation sim(shipped_robot(), shipped_sim_config());
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    sim.reset(seed);
    sim.advance(0.5);
    KickSwing k;
    k.kick_body = foot_body(kicking);
    k.support_body = foot_body(support);
    const MotionRunResult r = play_motion_in_sim(sim, motion, kPeriodS, 1.0, {}, watch_kick, &k);
    std::printf("%s seed %llu: %s; foot lifted %.3f m, %.3f m ahead\n", name,
                static_cast<unsigned long long>(seed), describe(r).c_str(), k.max_lift_m,
                k.max_ahead_m);
    EXPECT_TRUE(r.standing) << name << " seed " << seed << ": " << describe(r);
    EXPECT_EQ(sim.fall(), FallReason::none) << name << " seed " << seed;
    EXPECT_GT(k.max_lift_m, 0.05) << "the kicking foot did not rise";
    EXPECT_GT(k.max_ahead_m, 0.15) << "the kicking foot did not swing ahead";
  }
}

TEST(MotionInSim, KickWithTheLeftFootWithoutAFall) { kick("kick_left", control::Foot::left); }

TEST(MotionInSim, KickWithTheRightFootWithoutAFall) { kick("kick_right", control::Foot::right); }

}  // namespace
}  // namespace capstep::sim

namespace capstep::sim {
namespace {

/// A get-up from the randomised lying placement (posture perturbed by up to 0.1 rad per joint,
/// any heading, roll up to 0.15 rad, settled 1 s) on seeds 1-10: each ends standing on its feet,
/// as `capstep motion play NAME --from SIDE --seed N` does.
void get_up(const char* name, Lying side) {
  const control::Motion motion = shipped_motion(name);
  Simulation sim(shipped_robot(), shipped_sim_config());
  const auto& standing = shipped_robot().standing_q_rad;
  int stood = 0;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    sim.reset(seed);
    place_lying_randomised(sim, side, standing.data(), seed, 0.1, 0.15, 1.0);
    const MotionRunResult r = play_motion_in_sim(sim, motion, kPeriodS, 1.0, {}, observer());
    std::printf("%s seed %llu: %s\n", name, static_cast<unsigned long long>(seed),
                describe(r).c_str());
    EXPECT_TRUE(r.standing) << name << " seed " << seed << ": " << describe(r);
    stood += r.standing ? 1 : 0;
  }
  std::printf("%s: %d of 10 seeds standing\n", name, stood);
}

TEST(MotionInSim, GetUpFromSupineStandsOnTenSeeds) { get_up("getup_supine", Lying::supine); }

}  // namespace
}  // namespace capstep::sim
