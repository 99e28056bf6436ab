#pragma once
/// Loads a keyframe motion file (motions/*.yaml, format in docs/motions.md) against the robot
/// model. Every key is checked like the other config loaders (control/model/yaml_checks.hpp):
/// unknown, duplicate or missing keys, joint names the model does not have, angles outside the
/// joint's limits, bounds or durations out of range are errors naming the file, the line, the key
/// and the fix. Configure-time only: allocates and throws std::runtime_error.
#include <string>

#include "control/model/robot_model.hpp"
#include "control/motion/motion.hpp"

namespace capstep::control {

/// Default acceleration bound: the joint reaches its velocity limit in this time.
inline constexpr double kDefaultTimeToFullSpeedS = 0.1;

Motion load_motion(const RobotModel& model, const std::string& path);
/// Same from text; `file` names it in messages, the motion's name is the file's stem.
Motion motion_from_string(const RobotModel& model, const std::string& text,
                          const std::string& file);

}  // namespace capstep::control
