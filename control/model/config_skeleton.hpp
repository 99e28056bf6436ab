#pragma once
/// A first config/robot.yaml for a URDF capstep has not seen (`capstep init`). Configure time
/// only. What it decides, and how (everything from the URDF's structure and numbers, no names):
/// - joints: every revolute and continuous joint, the two legs first (left, then right), then the
///   others in file order. Servo guess per joint: the smallest model (MX-28, MX-64, MX-106,
///   XM540-W270 at 12 V) whose stall torque and no-load speed cover the URDF's effort and
///   velocity limits, two in parallel where one is not enough; IDs 1, 2, ... in that order,
///   direction +1, zero offset 0. Continuous joints get limits_deg [-180, 180].
/// - soles: the two links at the end of a six-joint chain from the root that are massless frames
///   (fixed joints) below a link with collision geometry, the lowest at q = 0 per side; left is
///   the one at +y.
/// - imu/compass: a massless frame fixed to the root link, else the root link itself; rpy_deg
///   undoes the frame's rotation (the board assumed mounted along the trunk's axes).
/// - mesh_search_path: for `package://NAME/...` meshes, the folder above the first folder called
///   NAME found upwards from the URDF's folder.
/// - standing_pose_deg: hip pitch -20, knee +40, ankle pitch -20 degrees, signed by each pitch
///   axis's direction so that the knees bend forward and the soles stay parallel to the trunk
///   (the caller checks the result on the loaded model).
#include <string>
#include <vector>

namespace capstep::control {

struct ConfigSkeleton {
  std::string robot_yaml;                 ///< the robot config's text
  std::vector<std::string> servo_models;  ///< the servo models it uses (config names)
  std::vector<std::string> notes;         ///< what was guessed, for the user
};

/// Builds the robot config for `urdf_xml` (read from `urdf_path`, for relative paths) to be
/// written at `config_path`. `standing_pose_deg` is written as given: a list of "joint: deg"
/// lines; empty for the first pass (see standing_pose_for). Throws std::runtime_error naming the
/// URDF and what could not be found (no legs, no sole frame).
ConfigSkeleton make_config_skeleton(const std::string& urdf_xml, const std::string& urdf_path,
                                    const std::string& config_path,
                                    const std::vector<std::string>& standing_pose_lines);

}  // namespace capstep::control
