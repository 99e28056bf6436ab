#include "tools/telemetry/tf_channel.hpp"

#include <Eigen/Geometry>

#include "control/frames.hpp"
#include "tools/telemetry/run_channels.hpp"

namespace capstep::telemetry {
namespace {

constexpr int kMetres = 5;  // 10 um, as the run's channels
constexpr int kQuat = 6;    // 1e-6 per component, as /attitude

void transform(std::uint64_t log_time_ns, std::string_view parent, std::string_view child,
               const Eigen::Vector3d& p, const Eigen::Quaterniond& q, JsonWriter& w) {
  w.begin_object();
  time_field(log_time_ns, w);
  w.field("parent_frame_id", parent).field("child_frame_id", child);
  w.key("translation").begin_object();
  w.key("x").fixed(p.x(), kMetres).key("y").fixed(p.y(), kMetres).key("z").fixed(p.z(), kMetres);
  w.end_object().key("rotation").begin_object();
  w.key("x").fixed(q.x(), kQuat).key("y").fixed(q.y(), kQuat).key("z").fixed(q.z(), kQuat);
  w.key("w").fixed(q.w(), kQuat).end_object();
  w.end_object();
}

}  // namespace

const std::string& tf_schema() {
  static const std::string s =
      R"({"title":"foxglove.FrameTransforms","description":"Every link's pose in its parent )"
      R"(link's frame from forward kinematics of the measured joint angles, and world -> trunk )"
      R"(from the attitude estimate","type":"object","properties":{"transforms":{"type":"array",)"
      R"("items":{"type":"object","properties":{"timestamp":{"type":"object","properties":)"
      R"({"sec":{"type":"integer"},"nsec":{"type":"integer"}}},"parent_frame_id":)"
      R"({"type":"string"},"child_frame_id":{"type":"string"},"translation":{"type":"object",)"
      R"("properties":{"x":{"type":"number"},"y":{"type":"number"},"z":{"type":"number"}}},)"
      R"("rotation":{"type":"object","properties":{"x":{"type":"number"},"y":{"type":"number"},)"
      R"("z":{"type":"number"},"w":{"type":"number"}}}}}}}})";
  return s;
}

const std::string& robot_description_schema() {
  static const std::string s =
      R"({"title":"std_msgs/String","description":"The robot's URDF","type":"object",)"
      R"("properties":{"data":{"type":"string"}}})";
  return s;
}

TfEncoder::TfEncoder(const control::RobotModel& model)
    : model_(model),
      data_(model),
      q_(control::JointVector::Zero(static_cast<Eigen::Index>(model.dof()))) {}

void TfEncoder::encode(const TelemetrySample& s, std::uint64_t log_time_ns, JsonWriter& w) {
  for (std::size_t j = 0; j < model_.dof() && j < s.joint_count; ++j)
    q_[static_cast<Eigen::Index>(j)] = s.q_rad[j];
  control::forward_kinematics(model_, data_, q_);
  w.clear();
  w.begin_object().key("transforms").begin_array();
  const auto& qa = s.q_world_trunk_wxyz;
  const Eigen::Quaterniond q_world_trunk =
      Eigen::Quaterniond(qa[0], qa[1], qa[2], qa[3]).normalized();
  transform(log_time_ns, control::frames::kWorld, model_.link(0).name,
            Eigen::Vector3d(0.0, 0.0, s.trunk_in_support_m[2]), q_world_trunk, w);
  for (std::size_t i = 1; i < model_.link_count(); ++i) {
    const control::Link& link = model_.link(i);
    const control::Transform X_trunk_parent =
        data_.X_trunk_link[static_cast<std::size_t>(link.parent)];
    const control::Transform X_trunk_link = data_.X_trunk_link[i];
    const Eigen::Matrix3d R_parent_link = X_trunk_parent.R.transpose() * X_trunk_link.R;
    const Eigen::Vector3d p_parent_link =
        X_trunk_parent.R.transpose() * (X_trunk_link.p - X_trunk_parent.p);
    transform(log_time_ns, model_.link(static_cast<std::size_t>(link.parent)).name, link.name,
              p_parent_link, Eigen::Quaterniond(R_parent_link), w);
  }
  w.end_array().end_object();
}

void encode_robot_description(std::string_view urdf, JsonWriter& w) {
  w.clear();
  w.begin_object().field("data", urdf).end_object();
}

}  // namespace capstep::telemetry
