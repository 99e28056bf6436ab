#pragma once
/// The ODE world of one robot on a ground plane: one dBody per link at the link CoM with the full
/// inertia tensor, one hinge per joint created at the URDF zero pose (so dJointGetHingeAngle is 0
/// there), primitive collision geoms and soft contacts (sim_config.hpp). Each World owns its own
/// ODE threading implementation, so several worlds can step in parallel threads.
///
/// Construction and placement allocate; `step()` and every accessor are loop functions (noexcept,
/// allocation-free: contacts use preallocated feedback and ODE's reused joint-group and step
/// memory). Ground truth (CoM, momentum, poses, contacts, foot forces) is read here; the
/// simulated hardware never passes it to the controller.
#include "sim/ode_random.hpp"
#include "sim/robot_description.hpp"
#include "sim/sim_config.hpp"

#include <ode/ode.h>

#include <Eigen/Geometry>

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace capstep::sim {

inline constexpr std::size_t kMaxFeet = 4;

/// Contacts of the last step.
struct ContactSummary {
  int foot_points = 0;   ///< contact points on foot bodies
  int other_points = 0;  ///< contact points on any other body (a fall, usually)
  int foot_foot_points = 0;  ///< contact points between two feet (contact.feet_collide)
  std::array<int, kMaxFeet> points_per_foot{};
  /// Ground reaction force on each foot (world frame, N), from dJointFeedback.
  std::array<Eigen::Vector3d, kMaxFeet> force_on_foot{};
};

class World {
 public:
  World(const RobotDescription& robot, const PhysicsConfig& physics, const ContactConfig& contact);
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  const RobotDescription& robot() const noexcept { return robot_; }
  std::size_t joint_count() const noexcept { return joints_.size(); }
  std::size_t body_count() const noexcept { return bodies_.size(); }
  double step_s() const noexcept { return physics_.step_s; }
  double time_s() const noexcept { return time_s_; }

  /// Puts every body at the link poses for `q_rad` (one per joint) with the root at
  /// `X_world_root`, all velocities zero. Allocation-free (preallocated scratch): a reset after a
  /// fall happens inside the control loop (tests/sim/lockstep_rig_test.cpp).
  void place(const double* q_rad, const Eigen::Isometry3d& X_world_root);
  /// As place(), with the root upright and shifted so the lowest collision point is at z = 0
  /// (resting on the ground) and the root above the origin.
  void place_on_ground(const double* q_rad);
  /// As place_on_ground(), with the root turned by `R_world_root` (a robot lying on the ground).
  void place_on_ground(const double* q_rad, const Eigen::Matrix3d& R_world_root);
  void reset_time() noexcept { time_s_ = 0.0; }

  /// Seeds this world's own stream of ODE's random generator (QuickStep's constraint reordering;
  /// sim/ode_random.hpp), so worlds stepping in parallel threads stay reproducible.
  void seed_random(std::uint64_t seed) noexcept { seed_ode_random(random_, seed); }

  /// Collides, steps by step_s, gathers contact forces. Applied torques and forces are consumed.
  void step() noexcept;

  // Actuation (applied in the next step).
  double joint_angle(std::size_t j) const noexcept { return dJointGetHingeAngle(joints_[j]); }
  double joint_rate(std::size_t j) const noexcept { return dJointGetHingeAngleRate(joints_[j]); }
  /// The same at the end of the last step() or place(), read once there (dJointGetHingeAngle
  /// costs an atan2 and two quaternion products): what the servos and encoders see.
  double last_joint_angle(std::size_t j) const noexcept { return q_rad_[j]; }
  double last_joint_rate(std::size_t j) const noexcept { return dq_rad_s_[j]; }
  /// Implicit velocity motor: torque = clamp((vel - rate) / cfm_per_step..., +-fmax); see servo.
  void set_motor(std::size_t j, double vel_rad_s, double fmax_nm, double cfm) noexcept;
  void add_torque(std::size_t j, double tau_nm) noexcept;
  /// Motor damping b (N*m*s/rad) -> the dParamCFM that makes ODE's velocity motor apply
  /// tau = b * (vel - rate) (ODE scales CFM by 1/h in the step).
  double motor_cfm_for_damping(double b_nm_s_rad) const noexcept;

  // Disturbances.
  void add_velocity(std::size_t body, const Eigen::Vector3d& dv_in_world) noexcept;
  void add_force_at_com(std::size_t body, const Eigen::Vector3d& f_in_world) noexcept;

  // Ground truth.
  double body_mass(std::size_t b) const noexcept { return robot_.bodies[b].mass_kg; }
  double total_mass() const noexcept { return total_mass_; }
  Eigen::Isometry3d link_pose(std::size_t b) const noexcept;  ///< X_world_link
  Eigen::Vector3d body_com(std::size_t b) const noexcept;
  Eigen::Vector3d body_com_velocity(std::size_t b) const noexcept;
  Eigen::Vector3d body_angular_velocity(std::size_t b) const noexcept;  ///< world frame
  Eigen::Vector3d point_velocity(std::size_t b, const Eigen::Vector3d& p_in_link) const noexcept;
  Eigen::Vector3d com() const noexcept;
  Eigen::Vector3d com_velocity() const noexcept;
  Eigen::Vector3d linear_momentum() const noexcept;
  const ContactSummary& contacts() const noexcept { return contacts_; }
  /// Indices of the foot bodies, in body order (foot k of ContactSummary).
  const std::vector<int>& feet() const noexcept { return feet_; }
  dWorldID ode_world() const noexcept { return world_; }
  dBodyID ode_body(std::size_t b) const noexcept { return bodies_[b]; }

 private:
  void collide() noexcept;
  /// One soft contact joint (the shared surface) between `a` and `b` (nullptr: the ground).
  dJointID add_contact(const dContactGeom& geom, dBodyID a, dBodyID b) noexcept;
  void read_joints() noexcept;

  RobotDescription robot_;
  PhysicsConfig physics_;
  ContactConfig contact_cfg_;
  double total_mass_ = 0.0;
  double time_s_ = 0.0;

  dWorldID world_ = nullptr;
  dSpaceID space_ = nullptr;
  dGeomID ground_ = nullptr;
  dJointGroupID contact_group_ = nullptr;
  // Scratch for placing the robot without allocating (sized in the constructor).
  std::vector<Eigen::Isometry3d> pose_scratch_, ground_scratch_;
  std::vector<int> joint_scratch_;
  dThreadingImplementationID threading_ = nullptr;
  dJointID root_weld_ = nullptr;
  std::vector<dBodyID> bodies_;
  std::vector<dJointID> joints_;
  std::vector<double> q_rad_, dq_rad_s_;  ///< joint state after the last step or placement
  OdeRandomStream random_;
  std::vector<dGeomID> geoms_;     ///< robot geoms, collided against the ground only
  std::vector<int> geom_body_;     ///< body index of each geom
  std::vector<double> geom_reach_;  ///< radius about the body origin that holds the geom
  std::vector<int> foot_of_body_;  ///< foot index per body, -1 if not a foot
  std::vector<int> feet_;
  std::vector<dContactGeom> contact_scratch_;
  std::vector<std::array<std::size_t, 2>> foot_geom_pairs_;  ///< geoms of different feet
  std::vector<dJointFeedback> feedback_;  ///< one per possible contact point
  std::vector<int> feedback_foot_;        ///< foot index of each used feedback, -1 other
  std::size_t feedback_used_ = 0;
  dSurfaceParameters surface_{};
  ContactSummary contacts_;
};

}  // namespace capstep::sim
