#pragma once
/// Fall detection from the estimated trunk attitude: a robot that tips too far, or tips fast
/// while already leaning, is falling (early, before it hits the ground, so the robot can take a
/// protective pose and lower its gains); a robot that lies still is lying prone (on its front),
/// supine (on its back) or on a side, which picks the get-up. Thresholds: config/falls.yaml
/// (control/behavior/fall_config.hpp).
///
///   tilt       = angle between the trunk's z axis and the world's z axis (R_world_trunk(2,2))
///   tilt_rate  = d tilt / dt, finite difference low-passed with time constant rate_filter_tau_s
///   falling    : tilt > falling_tilt_rad, or tilt > early_tilt_rad and tilt_rate > tilt_rate
///   lying      : falling or fallen, tilt > lying_tilt_rad and |omega| < still_rate for still_time
///   side       : the trunk's forward axis x points down (prone), up (supine), else on a side
///   upright    : tilt < early_tilt_rad again (after a get-up)
/// update() is a loop function: noexcept, allocation-free, no text.
#include <Eigen/Core>
#include <cstdint>

#include "control/behavior/fall_config.hpp"

namespace capstep::control {

enum class FallPhase : std::uint8_t {
  upright = 0,
  falling = 1,       ///< tipping over: take the protective pose, lower the gains
  lying_prone = 2,   ///< still, on the front (trunk x axis down)
  lying_supine = 3,  ///< still, on the back (trunk x axis up)
  lying_side = 4,    ///< still, on a side
};

struct FallMonitorState {
  FallPhase phase = FallPhase::upright;
  double tilt_rad = 0.0;
  double tilt_rate_rad_s = 0.0;  ///< filtered
  double still_s = 0.0;          ///< time the trunk has been still while down
  double phase_s = 0.0;          ///< time in the present phase
  std::uint32_t falls = 0;       ///< transitions upright -> falling
  bool has_last = false;
};

/// One update with the trunk attitude and its angular rate (in the trunk frame) after dt_s.
void update_fall_monitor(const FallConfig& config, FallMonitorState& state,
                         const Eigen::Matrix3d& R_world_trunk,
                         const Eigen::Vector3d& omega_trunk_in_trunk, double dt_s) noexcept;

/// The monitor back to upright (the fall count kept).
void reset_fall_monitor(FallMonitorState& state) noexcept;

bool is_lying(FallPhase p) noexcept;
const char* to_string(FallPhase p) noexcept;

}  // namespace capstep::control
