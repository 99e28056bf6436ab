#include "control/behavior/fall_monitor.hpp"

#include <algorithm>
#include <cmath>

namespace capstep::control {
namespace {

void enter(FallMonitorState& s, FallPhase p) noexcept {
  if (s.phase == FallPhase::upright && p == FallPhase::falling) ++s.falls;
  s.phase = p;
  s.phase_s = 0.0;
  s.still_s = 0.0;
}

FallPhase lying_side(const FallConfig& c, const Eigen::Matrix3d& R_world_trunk) noexcept {
  const double forward_up = R_world_trunk(2, 0);  // world z of the trunk's x axis
  if (forward_up < -std::sin(c.side_margin_rad)) return FallPhase::lying_prone;
  if (forward_up > std::sin(c.side_margin_rad)) return FallPhase::lying_supine;
  return FallPhase::lying_side;
}

}  // namespace

void update_fall_monitor(const FallConfig& c, FallMonitorState& s,
                         const Eigen::Matrix3d& R_world_trunk,
                         const Eigen::Vector3d& omega_trunk_in_trunk, double dt_s) noexcept {
  const double tilt = std::acos(std::clamp(R_world_trunk(2, 2), -1.0, 1.0));
  if (s.has_last && dt_s > 0.0) {
    const double raw = (tilt - s.tilt_rad) / dt_s;
    const double k = dt_s / (c.rate_filter_tau_s + dt_s);
    s.tilt_rate_rad_s += k * (raw - s.tilt_rate_rad_s);
  }
  s.tilt_rad = tilt;
  s.has_last = true;
  s.phase_s += dt_s;
  const bool still = omega_trunk_in_trunk.norm() < c.still_rate_rad_s;

  switch (s.phase) {
    case FallPhase::upright:
      if (tilt > c.falling_tilt_rad ||
          (tilt > c.early_tilt_rad && s.tilt_rate_rad_s > c.falling_tilt_rate_rad_s)) {
        enter(s, FallPhase::falling);
      }
      break;
    case FallPhase::falling:
      s.still_s = still && tilt > c.lying_tilt_rad ? s.still_s + dt_s : 0.0;
      if (s.still_s >= c.still_time_s) {
        enter(s, lying_side(c, R_world_trunk));
      } else if (tilt < c.early_tilt_rad && still && s.phase_s > c.still_time_s) {
        enter(s, FallPhase::upright);  // caught itself
      }
      break;
    case FallPhase::lying_prone:
    case FallPhase::lying_supine:
    case FallPhase::lying_side:
      if (tilt < c.early_tilt_rad) {
        enter(s, FallPhase::upright);  // got up
      } else if (lying_side(c, R_world_trunk) != s.phase && still) {
        s.phase = lying_side(c, R_world_trunk);  // rolled over while lying
      }
      break;
  }
}

void reset_fall_monitor(FallMonitorState& s) noexcept {
  const std::uint32_t falls = s.falls;
  s = FallMonitorState{};
  s.falls = falls;
}

bool is_lying(FallPhase p) noexcept {
  return p == FallPhase::lying_prone || p == FallPhase::lying_supine || p == FallPhase::lying_side;
}

const char* to_string(FallPhase p) noexcept {
  switch (p) {
    case FallPhase::upright:
      return "upright";
    case FallPhase::falling:
      return "falling";
    case FallPhase::lying_prone:
      return "lying prone";
    case FallPhase::lying_supine:
      return "lying supine";
    case FallPhase::lying_side:
      return "lying on a side";
  }
  return "?";
}

}  // namespace capstep::control
