#pragma once
/// A keyframe motion (get-up, kick, sit down) as loaded from a file in motions/: an immutable
/// description, sized and checked at load time, that MotionPlayer plays in the loop.
///
/// Each keyframe sets some joints' goal angles (the others keep their previous goal), their
/// stiffness scale (the others keep theirs; all start at 1), and either a duration or "as fast as
/// the bounds allow"; the player moves every joint rest to rest on a trapezoid within its velocity
/// and acceleration bounds (control/motion/trapezoid.hpp), all arriving together, then holds for
/// hold_s. Radians, seconds. The file format is in docs/motions.md; the loader is motion_file.hpp.
#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "drivers/hardware_interface.hpp"

namespace capstep::control {

struct Keyframe {
  std::array<double, kMaxJoints> q_rad{};      ///< goal of the joints with sets_q
  std::array<bool, kMaxJoints> sets_q{};       ///< false: the joint keeps its previous goal
  std::array<double, kMaxJoints> stiffness{};  ///< stiffness scale in [0, 1] where sets_stiffness
  std::array<bool, kMaxJoints> sets_stiffness{};
  double duration_s = 0.0;  ///< <= 0: as fast as the bounds allow (never faster than the bounds)
  double hold_s = 0.0;      ///< stand still at the keyframe this long afterwards
  int line = 0;             ///< line in the file, for messages
};

struct Motion {
  std::string name;  ///< the file's stem (configure time only)
  std::string file;
  std::size_t dof = 0;
  std::array<double, kMaxJoints> max_velocity_rad_s{};
  std::array<double, kMaxJoints> max_acceleration_rad_s2{};
  std::vector<Keyframe> keyframes;  ///< at least one; never resized after load
};

}  // namespace capstep::control
