#pragma once
/// A keyframe motion played open loop on the simulated robot in lockstep, as the get-up, kick and
/// sit tests and `capstep motion play --hw sim` run it: each control period the MotionPlayer
/// writes the command, the simulation advances one period. Ground truth (trunk tilt, contacts,
/// servo torques) is gathered on the way, and whether the robot ends standing.
///
/// Also places the robot lying for a get-up: prone or supine, with a per-seed randomised posture
/// around a lying pose, yaw and roll (so ten seeds are ten different falls).
/// place_lying_randomised() allocates nothing but is a test/tool helper; play_motion_in_sim() is
/// allocation-free in its loop.
#include <cstdint>

#include "control/motion/motion.hpp"
#include "sim/simulation.hpp"

namespace capstep::sim {

/// What a robot standing upright looks like from ground truth.
struct StandingCheck {
  double max_tilt_rad = 0.2;         ///< trunk z within this of the vertical
  double min_height_fraction = 0.8;  ///< trunk origin at least this part of its standing height
};

/// Ground truth gathered while playing.
struct MotionRunResult {
  double duration_s = 0.0;      ///< until the player finished
  double final_tilt_rad = 0.0;  ///< trunk tilt at the end of the settle time
  double final_trunk_height_m = 0.0;
  double max_tilt_rate_rad_s = 0.0;
  int final_foot_points = 0;          ///< ground contact points on the feet at the end
  int final_other_points = 0;         ///< ground contact points on any other link at the end
  double peak_torque_fraction = 0.0;  ///< max over servos and time of |torque| / stall torque
  int peak_torque_joint = -1;
  double time_at_torque_limit_s = 0.0;  ///< any servo at >= 99 % of its stall torque
  double max_foot_force_n = 0.0;        ///< vertical ground force on one foot
  bool standing = false;                ///< upright, high enough, on its feet only
};

/// Plays `motion` from the servos' present goals (full stiffness), then holds the last keyframe
/// for `settle_s`; the control period is `period_s` (a whole number of physics steps).
/// `observe`, when set, is called after every period with `context` (a trace for tuning).
using MotionObserver = void (*)(const Simulation& sim, std::size_t keyframe, void* context);
MotionRunResult play_motion_in_sim(Simulation& sim, const control::Motion& motion, double period_s,
                                   double settle_s, const StandingCheck& check = {},
                                   MotionObserver observe = nullptr,
                                   void* context = nullptr) noexcept;

/// Puts the robot lying on `side` in `q_lying_rad` (one per joint) perturbed per `seed`: each
/// joint by up to +-`joint_noise_rad` (clamped to its limits), yaw anywhere, roll by up to
/// +-`roll_noise_rad`; then lets it settle `settle_s` holding that posture.
void place_lying_randomised(Simulation& sim, Lying side, const double* q_lying_rad,
                            std::uint64_t seed, double joint_noise_rad, double roll_noise_rad,
                            double settle_s);

}  // namespace capstep::sim
