#pragma once
/// Fall handling in the loop: the fall monitor (fall_monitor.hpp) watches the
/// estimated attitude; once it says falling, the protective motion replaces the
/// controller's command with the stiffness capped at protect_stiffness; once
/// the robot lies still prone or supine, that side's get-up motion (if there is
/// one) plays at full stiffness from where the protective pose left the goals;
/// after it and settle_s, an upright trunk (tilt below early_tilt) is a get-up.
/// The caller resets the robot when the recovery gives up (lying on a side, no
/// get-up for the side, still protecting after the timeout) or the get-up did
/// not stand the robot up.
///
/// update() is a loop function (noexcept, allocation-free: the motions are
/// sized at load).
#include <Eigen/Core>
#include <cstdint>

#include "control/behavior/fall_config.hpp"
#include "control/behavior/fall_monitor.hpp"
#include "control/motion/motion.hpp"
#include "control/motion/motion_player.hpp"
#include "drivers/hardware_interface.hpp"

namespace capstep::control {

/// The motions of a recovery; every one must outlive the FallRecovery.
struct FallRecoveryMotions {
  const Motion *protect = nullptr; ///< required
  const Motion *getup_prone =
      nullptr; ///< nullptr: no get-up from lying on the front
  const Motion *getup_supine =
      nullptr;           ///< nullptr: no get-up from lying on the back
  double settle_s = 0.5; ///< after the get-up, before it is judged
  /// With a get-up for either side: how long the protective pose may last
  /// before the robot lies still (the fall, then config.still_time_s); without
  /// one, config.protect_timeout_s.
  double lying_timeout_s = 5.0;
};

enum class FallRecoveryEvent : std::uint8_t {
  none = 0,
  falling = 1,    ///< the protective pose started
  getting_up = 2, ///< lying still prone or supine: the get-up started
  got_up = 3, ///< the get-up ended upright: the controller may take over again
  getup_failed = 4, ///< the get-up ended and the robot is not upright: reset it
  gave_up = 5, ///< lying on a side, no get-up for the side, or the protection
               ///< timed out
};

class FallRecovery {
public:
  FallRecovery(const FallConfig &config,
               const FallRecoveryMotions &motions) noexcept
      : config_(config), motions_(motions) {}

  /// One cycle after the controller's update: `R_world_trunk` and
  /// `omega_trunk_in_trunk` of the attitude estimate (skip the cycle while it
  /// is not initialised), `dt_s` the period. While recovering, `out` is
  /// replaced by the motion's command. Loop function.
  FallRecoveryEvent update(const Eigen::Matrix3d &R_world_trunk,
                           const Eigen::Vector3d &omega_trunk_in_trunk,
                           double dt_s, ActuatorCommand &out) noexcept;
  /// Back to watching (after the robot was reset); the monitor's fall count is
  /// kept.
  void reset() noexcept;

  /// The controller's command is being replaced (protecting or getting up).
  bool active() const noexcept { return stage_ != Stage::watching; }
  bool getting_up() const noexcept { return stage_ == Stage::getting_up; }
  /// Seconds since the protective pose started (0 while watching).
  double since_falling_s() const noexcept {
    return stage_ == Stage::watching ? 0.0 : since_fall_s_;
  }
  /// The side the last get-up started from (lying_prone or lying_supine).
  FallPhase getup_side() const noexcept { return side_; }
  const FallMonitorState &monitor() const noexcept { return monitor_; }

private:
  enum class Stage : std::uint8_t { watching, protecting, getting_up };
  FallRecoveryEvent give_up() noexcept;

  const FallConfig &config_;
  FallRecoveryMotions motions_;
  FallMonitorState monitor_;
  MotionPlayer player_;
  Stage stage_ = Stage::watching;
  FallPhase side_ = FallPhase::lying_prone;
  double since_fall_s_ = 0.0;
  double settled_s_ = 0.0;
};

} // namespace capstep::control
