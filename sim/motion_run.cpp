#include "sim/motion_run.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "control/motion/motion_player.hpp"

namespace capstep::sim {
namespace {

double tilt_of(const Simulation& sim) noexcept {
  return std::acos(std::clamp(sim.world().link_pose(0).linear()(2, 2), -1.0, 1.0));
}

}  // namespace

MotionRunResult play_motion_in_sim(Simulation& sim, const control::Motion& motion, double period_s,
                                   double settle_s, const StandingCheck& check,
                                   MotionObserver observe, void* context) noexcept {
  MotionRunResult r;
  const std::size_t n = sim.joint_count();
  control::MotionPlayer player;
  control::MotionPlayer::Pose q0{}, s0{};
  for (std::size_t j = 0; j < n && j < kMaxJoints; ++j) {
    q0[j] = sim.world().last_joint_angle(j);
    s0[j] = 1.0;
  }
  player.start(motion, q0, s0);
  ActuatorCommand cmd{};
  const auto settle_periods = static_cast<long>(settle_s / period_s + 0.5);
  long after = 0;
  bool playing = true;
  while (after < settle_periods) {
    playing = player.step(period_s, cmd) && playing;
    if (playing)
      r.duration_s = player.elapsed_s();
    else
      ++after;
    sim.set_command(cmd);
    sim.advance(period_s);
    for (std::size_t j = 0; j < n; ++j) {
      const double f = std::abs(sim.servo_state(j).torque_nm) / sim.servo_params(j).torque_limit_nm;
      if (f > r.peak_torque_fraction) r.peak_torque_fraction = f, r.peak_torque_joint = int(j);
    }
    bool at_limit = false;
    for (std::size_t j = 0; j < n; ++j)
      at_limit = at_limit || std::abs(sim.servo_state(j).torque_nm) >=
                                 0.99 * sim.servo_params(j).torque_limit_nm;
    if (at_limit) r.time_at_torque_limit_s += period_s;
    const Eigen::Vector3d w = sim.world().body_angular_velocity(0);
    r.max_tilt_rate_rad_s = std::max(r.max_tilt_rate_rad_s, std::hypot(w.x(), w.y()));
    for (const auto& f : sim.world().contacts().force_on_foot)
      r.max_foot_force_n = std::max(r.max_foot_force_n, f.z());
    if (observe != nullptr) observe(sim, player.keyframe(), context);
  }
  r.final_tilt_rad = tilt_of(sim);
  r.final_trunk_height_m = sim.world().link_pose(0).translation().z();
  r.final_foot_points = sim.world().contacts().foot_points;
  r.final_other_points = sim.world().contacts().other_points;
  r.standing =
      r.final_tilt_rad <= check.max_tilt_rad &&
      r.final_trunk_height_m >= check.min_height_fraction * sim.standing_trunk_height_m() &&
      r.final_foot_points > 0 && r.final_other_points == 0;
  return r;
}

void place_lying_randomised(Simulation& sim, Lying side, const double* q_lying_rad,
                            std::uint64_t seed, double joint_noise_rad, double roll_noise_rad,
                            double settle_s) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const RobotDescription& robot = sim.world().robot();
  std::vector<double> q(q_lying_rad, q_lying_rad + robot.joints.size());
  for (std::size_t j = 0; j < q.size(); ++j) {
    q[j] = std::clamp(q[j] + joint_noise_rad * u(rng), robot.joints[j].lower_rad,
                      robot.joints[j].upper_rad);
  }
  const double yaw = std::numbers::pi * u(rng);
  const double roll = roll_noise_rad * u(rng);
  sim.place_lying(side, q.data(), yaw, roll);
  sim.advance(settle_s);
}

}  // namespace capstep::sim
