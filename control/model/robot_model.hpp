#pragma once
/// The immutable robot description (Pinocchio's Model / MuJoCo's mjModel): links in topological
/// order with their inertia and collision shapes, joints with axes, zero-pose origins, limits and
/// the servos that drive them, the foot sole and IMU frames, and the robot's configuration
/// (servo rate, sensor mounting, estimator parameters). Built once, before any loop starts, by
/// `RobotModel::load` from a URDF and config/robot.yaml; read-only afterwards, shared by the loop,
/// the simulator and tests. Storage is fixed-capacity (no heap in the kinematic data; the names are
/// strings used only at configure time).
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <string_view>

#include "control/frames.hpp"
#include "control/model/robot_config.hpp"
#include "drivers/hardware_interface.hpp"

namespace capstep::control {

inline constexpr std::size_t kMaxLinks = 48;           ///< links incl. massless frames
inline constexpr std::size_t kMaxModelJoints = 48;     ///< revolute + fixed joints
inline constexpr std::size_t kMaxDof = capstep::kMaxJoints;  ///< actuated joints
inline constexpr std::size_t kMaxShapesPerLink = 4;

/// A rigid transform X_a_b: the pose of frame b in frame a (p_a = R * p_b + p).
struct Transform {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
};

enum class JointType : std::uint8_t { revolute, fixed };
enum class ShapeType : std::uint8_t { box, cylinder, sphere };

/// One collision primitive. box: size = (x, y, z) edge lengths; cylinder: size = (radius, length, 0)
/// with its axis along the shape frame's z; sphere: size = (radius, 0, 0).
struct CollisionShape {
  ShapeType type = ShapeType::box;
  Eigen::Vector3d size = Eigen::Vector3d::Zero();
  Transform X_link_shape;
};

struct Link {
  std::string name;
  int parent = -1;        ///< parent link index (< this link's index); -1 for the root
  int parent_joint = -1;  ///< index into RobotModel::joint(); -1 for the root
  double mass = 0.0;      ///< kg; 0 only for massless frames (fixed links without <inertial>)
  Eigen::Vector3d com_in_link = Eigen::Vector3d::Zero();
  Eigen::Matrix3d inertia_about_com_in_link = Eigen::Matrix3d::Zero();  ///< kg m^2
  std::uint32_t shape_count = 0;
  std::array<CollisionShape, kMaxShapesPerLink> shapes{};
  bool is_frame = false;  ///< massless frame on a fixed joint (sole, IMU)
};

/// The servo(s) driving one joint. Two servos on one joint act in parallel.
struct ServoSpec {
  ServoModel model = ServoModel::mx106_2;
  std::uint32_t count = 1;
  std::array<std::uint8_t, kMaxServosPerJoint> ids{};
  std::array<std::int8_t, kMaxServosPerJoint> direction{};  ///< +1 or -1
  std::array<double, kMaxServosPerJoint> zero_offset_rad{};  ///< servo angle at URDF zero
  double stall_torque_nm = 0.0;       ///< one servo, at the configured supply voltage
  double no_load_speed_rad_s = 0.0;   ///< at the configured supply voltage
  double ticks_per_rev = 4096.0;
};

struct Joint {
  std::string name;
  JointType type = JointType::fixed;
  int parent_link = -1;
  int child_link = -1;
  int q_index = -1;  ///< index into q/dq (= this joint's index) for revolute joints, -1 for fixed
  Eigen::Vector3d axis_in_child = Eigen::Vector3d::UnitZ();  ///< unit axis (revolute)
  Transform X_parent_child_zero;  ///< child frame in parent frame at q = 0 (the URDF origin)
  double lower_rad = 0.0, upper_rad = 0.0;
  double effort_nm = 0.0;         ///< URDF effort limit (= servo count x stall torque)
  double velocity_rad_s = 0.0;    ///< URDF velocity limit (= no-load speed)
  ServoSpec servo;                ///< valid for revolute joints
};

/// Where an inertial sensor sits: the link it is fixed to and the sensor axes in that link.
struct SensorMount {
  int link = -1;
  Eigen::Matrix3d R_link_sensor = Eigen::Matrix3d::Identity();
};

/// The immutable model. Joints 0..dof()-1 are the actuated (revolute) joints in config order (the
/// order of SensorFrame / ActuatorCommand arrays, q and dq); fixed joints follow. Link 0 is the root
/// (trunk); every link's parent has a smaller index.
class RobotModel {
 public:
  /// Loads and validates the URDF and the robot config. Throws std::runtime_error naming the file,
  /// the element or key (with line where known), what is wrong and how to fix it.
  static RobotModel load(const std::string& urdf_path, const std::string& config_path);
  /// Same from in-memory text; the names are used in error messages.
  static RobotModel from_strings(const std::string& urdf_xml, const std::string& config_yaml,
                                 const std::string& urdf_name, const std::string& config_name);

  std::string_view name() const noexcept { return name_; }
  std::size_t link_count() const noexcept { return link_count_; }
  std::size_t joint_count() const noexcept { return joint_count_; }
  /// Number of actuated joints (size of q, dq).
  std::size_t dof() const noexcept { return dof_; }
  const Link& link(std::size_t i) const noexcept { return links_[i]; }
  const Joint& joint(std::size_t i) const noexcept { return joints_[i]; }
  /// Index of the named link / joint, or -1. Configure-time helpers (string compares).
  int find_link(std::string_view name) const noexcept;
  int find_joint(std::string_view name) const noexcept;
  /// Like find_*, but throws std::runtime_error naming the missing element.
  std::size_t link_index(std::string_view name) const;
  std::size_t joint_index(std::string_view name) const;

  double total_mass() const noexcept { return total_mass_; }
  /// Sole frame link of a foot.
  int sole_link(Foot f) const noexcept { return sole_link_[static_cast<std::size_t>(f)]; }
  /// The joints of one leg from hip to ankle: hip yaw, hip roll, hip pitch, knee, ankle pitch,
  /// ankle roll (joint indices == q indices).
  const std::array<int, 6>& leg_joints(Foot f) const noexcept {
    return leg_joints_[static_cast<std::size_t>(f)];
  }
  const SensorMount& imu() const noexcept { return imu_; }
  const SensorMount& compass() const noexcept { return compass_; }
  /// The validated config/robot.yaml contents (servo rate, estimator parameters, ...).
  const RobotConfig& config() const noexcept { return config_; }
  /// Standing pose (rad), indexed like q; joints not given in the config are 0.
  const std::array<double, kMaxDof>& standing_pose() const noexcept { return standing_pose_; }

 private:
  friend class RobotModelBuilder;
  std::string name_;
  std::size_t link_count_ = 0, joint_count_ = 0, dof_ = 0;
  std::array<Link, kMaxLinks> links_{};
  std::array<Joint, kMaxModelJoints> joints_{};
  double total_mass_ = 0.0;
  std::array<int, 2> sole_link_{-1, -1};
  std::array<std::array<int, 6>, 2> leg_joints_{};
  SensorMount imu_, compass_;
  RobotConfig config_;
  std::array<double, kMaxDof> standing_pose_{};
};

}  // namespace capstep::control
