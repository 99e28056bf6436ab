#pragma once
/// The live stream's own channels beside the run's (run_channels.hpp): /tf, every link's pose in
/// its parent's frame as foxglove.FrameTransforms, and /robot_description, the URDF text (as
/// std_msgs/String's {data}), which Foxglove's 3D panel draws posed by /tf.
///
/// /tf: world -> trunk is the estimated R_world_trunk with the trunk origin at its estimated
/// height above the support sole (x, y zero: the position is not estimated); parent link ->
/// link from forward kinematics of the measured joint angles (control/kinematics),
/// X_parent_link = X_trunk_parent^-1 X_trunk_link. Stream thread, not the loop.
#include <cstdint>
#include <string>
#include <string_view>

#include "control/kinematics/forward_kinematics.hpp"
#include "control/model/robot_model.hpp"
#include "tools/telemetry/json_writer.hpp"
#include "tools/telemetry/telemetry_sample.hpp"

namespace capstep::telemetry {

inline constexpr std::string_view kTfTopic = "/tf";
inline constexpr std::string_view kTfSchemaName = "foxglove.FrameTransforms";
inline constexpr std::string_view kRobotDescriptionTopic = "/robot_description";
inline constexpr std::string_view kRobotDescriptionSchemaName = "std_msgs/String";

/// JSON schemas of the two channels.
const std::string& tf_schema();
const std::string& robot_description_schema();

/// Encodes /tf messages; owns its kinematics data, sized from `model` (which must outlive it).
class TfEncoder {
 public:
  explicit TfEncoder(const control::RobotModel& model);
  /// Clears `w` and writes the transforms of sample `s` stamped `log_time_ns`.
  void encode(const TelemetrySample& s, std::uint64_t log_time_ns, JsonWriter& w);

 private:
  const control::RobotModel& model_;
  control::KinematicsData data_;
  control::JointVector q_;
};

/// Clears `w` and writes {"data": urdf}.
void encode_robot_description(std::string_view urdf, JsonWriter& w);

}  // namespace capstep::telemetry
