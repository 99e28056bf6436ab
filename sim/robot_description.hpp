#pragma once
/// The simulator's view of the robot: rigid bodies (link CoM, full inertia, collision shapes)
/// joined by actuated hinges, in the robot model's joint order. It is built from control's robot
/// model (sim/model_adapter.hpp) so the simulator and the controller always describe the same
/// robot; tests also build small ones by hand (a pendulum, a falling box).
///
/// Frames follow URDF: a child link's frame is its joint frame, X_parent_child(q) =
/// X_parent_joint * Rot(axis_in_joint, q). Everything is SI. Built and validated before any
/// world exists; never touched in the loop.
#include <Eigen/Geometry>

#include <string>
#include <array>
#include <vector>

namespace capstep::sim {

/// A primitive collision shape attached to a body.
struct CollisionShape {
  enum class Type { box, sphere, capsule, cylinder };
  Type type = Type::box;
  /// box: full side lengths (x, y, z); sphere: (radius, -, -); capsule and cylinder: (radius,
  /// length of the cylindrical part along the shape's z, -).
  Eigen::Vector3d size = Eigen::Vector3d::Zero();
  Eigen::Isometry3d X_link_shape = Eigen::Isometry3d::Identity();
};

/// One rigid body (a URDF link with its fixed children lumped in).
struct BodySpec {
  std::string name;
  int parent = -1;  ///< index of the parent body, -1 for the root (the trunk)
  double mass_kg = 0.0;
  Eigen::Vector3d com_in_link = Eigen::Vector3d::Zero();
  /// Inertia tensor about the CoM, expressed in the link frame's axes (kg*m^2).
  Eigen::Matrix3d inertia_about_com_in_link = Eigen::Matrix3d::Zero();
  std::vector<CollisionShape> shapes;
  bool is_foot = false;  ///< contacts of this body count as foot contacts (not as a fall)
};

/// Electrical and mechanical figures of one servo (or of two identical servos in parallel, with
/// torque and current already doubled). Stall torque and no-load speed are at the supply voltage.
struct ServoSpec {
  std::string model = "MX-106(2.0)";
  double stall_torque_nm = 8.4;
  double no_load_speed_rad_s = 4.71;  ///< 45 rpm
  double stall_current_a = 5.2;
  double supply_voltage_v = 12.0;
  int parallel_count = 1;
  /// Motor rotor inertia reflected through the gearbox, J_rotor G^2, at the joint, summed over
  /// the parallel servos [kg*m^2]. The world adds it to the child body (about all three axes,
  /// see sim/world.cpp). 0 leaves the link's own inertia (hand-built rigs).
  double reflected_inertia_kg_m2 = 0.0;
};

/// One actuated hinge between two bodies.
struct HingeSpec {
  std::string name;
  int parent_body = -1;
  int child_body = -1;
  Eigen::Isometry3d X_parent_joint = Eigen::Isometry3d::Identity();  ///< at q = 0
  Eigen::Vector3d axis_in_joint = Eigen::Vector3d::UnitZ();          ///< unit vector
  double lower_rad = -3.14159;
  double upper_rad = 3.14159;
  ServoSpec servo;
};

/// The whole robot as the simulator builds it.
struct RobotDescription {
  std::vector<BodySpec> bodies;   ///< topological order: a parent before its children; 0 is root
  std::vector<HingeSpec> joints;  ///< the control model's joint order
  int imu_body = 0;
  Eigen::Isometry3d X_imu_link_imu = Eigen::Isometry3d::Identity();  ///< IMU frame in its link
  std::vector<double> standing_q_rad;  ///< standing pose, one entry per joint (may be empty)
  /// Per leg [left, right], joint indices root to foot (hip yaw, hip roll, hip pitch, knee, ankle
  /// pitch, ankle roll), from the model's chains to its soles; -1 where the robot has no legs.
  std::array<std::array<int, 6>, 2> leg_joints{{{-1, -1, -1, -1, -1, -1}, {-1, -1, -1, -1, -1, -1}}};
  /// Weld the root to the world where it is placed (test rigs: a pendulum, a servo on a bench).
  bool fixed_root = false;

  /// Throws std::invalid_argument naming the body/joint and what is wrong (bad mass, non
  /// positive-definite inertia, broken tree order, unnormalised axis, bad servo figures, ...).
  void validate() const;
  double total_mass_kg() const;
  int find_body(const std::string& name) const;   ///< -1 if absent
  int find_joint(const std::string& name) const;  ///< -1 if absent
};

/// World poses of all body *link frames* for joint angles q (one per joint) and a root pose.
/// Pure kinematics over the description (used to place the robot); not a loop function.
std::vector<Eigen::Isometry3d> link_poses(const RobotDescription& robot, const double* q_rad,
                                          const Eigen::Isometry3d& X_world_root);
/// The same into caller-owned buffers: allocation-free once they have the capacity (resets).
void link_poses(const RobotDescription& robot, const double* q_rad,
                const Eigen::Isometry3d& X_world_root, std::vector<Eigen::Isometry3d>& X,
                std::vector<int>& joint_of_body);

}  // namespace capstep::sim
