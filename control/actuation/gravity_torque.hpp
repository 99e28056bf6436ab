#pragma once
/// Gravity and inertial feed-forward torques of the joints, for the compliant servo actuation
/// (control/actuation). Everything is in the trunk frame; torques in N m in the model's joint
/// order, each the torque the joint's actuator applies to its child link about the joint axis
/// (positive about +axis).
///
/// Statics (gravity_torque). Cut the tree at revolute joint j (origin o_j, axis a_j, both in the
/// trunk frame) into the child side D(j) (the distal subtree) and the parent side N(j) (everything
/// else). With the weight on sole F, the side that does not contain sole F hangs on joint j:
///   sole F not in D(j):  tau_j = -a_j . sum_{l in D(j)} (c_l - o_j) x m_l g
///   sole F in D(j)    :  tau_j = +a_j . sum_{l in N(j)} (c_l - o_j) x m_l g
/// (c_l the CoM of link l, g the gravity vector). The sum is (h_S - M_S o_j) x g with the set's
/// mass M_S and first moment h_S = sum m_l c_l; the first moments of all subtrees come from one
/// leaf-to-root accumulation, and N(j) is the whole body minus D(j). Sole F is in D(j) exactly when
/// j lies on the path from sole F to the trunk (precomputed per foot). This is the equilibrium of
/// the hanging side (Featherstone, "Rigid Body Dynamics Algorithms", 2008, ch. 5: the RNEA's
/// backward pass at zero velocity and acceleration) and equals dV/dq_j of the potential
/// V = -sum m_l g . c_l with sole F held fixed in the world (checked by finite differences in the
/// tests).
/// Double support is statically indeterminate: the split of the weight between the soles is not
/// fixed by statics. It is resolved as the share-weighted sum of the two single-support solutions,
///   tau = share_left tau(left sole) + (1 - share_left) tau(right sole),
/// which is the torque distribution for the case where sole F carries share_F of the weight and its
/// ground reaction acts along gravity through the CoM's vertical (no internal squeeze between the
/// feet). Only the leg joints differ between the two solutions; arms and head carry their distal
/// subtree either way.
///
/// Inertia (inertial_torque): the recursive Newton-Euler algorithm (Luh, Walker, Paul 1980;
/// Featherstone 2008, table 5.1) over the tree with the trunk as an inertial (fixed) base and
/// without gravity, for given joint velocities dq and accelerations qdd:
///   forward  (parents first): w_i = w_p + a_i dq_i,  wd_i = wd_p + a_i qdd_i + w_p x a_i dq_i,
///            ao_i = ao_p + wd_p x (o_i - o_p) + w_p x (w_p x (o_i - o_p)),
///            ac_i = ao_i + wd_i x r_i + w_i x (w_i x r_i)  (r_i = c_i - o_i),
///            f_i = m_i ac_i,  n_i = I_i wd_i + w_i x I_i w_i  (I_i about the CoM, trunk axes);
///   backward (children first): F_i = f_i + sum_children F_c,
///            N_i = n_i + r_i x f_i + sum_children (N_c + (o_c - o_i) x F_c),  tau_i = a_i . N_i.
/// The trunk's own acceleration is neglected: the balance controller owns the body's motion (the
/// capture-step controller decides where the CoM goes, and the support leg's joints produce it),
/// and the trunk's measured acceleration is noisy (impacts, servo shaking); a feed-forward that
/// chased it would fight the balance loop. The term is applied only to joints whose distal subtree
/// moves freely: the swing leg, arms and head. Joints of a support leg get 0 (their motion moves
/// the body, not a free subtree); in double support the leg terms are weighted like the gravity
/// solutions: a leg joint's term is scaled by the other foot's weight share.
///
/// The loop functions are noexcept and allocation-free; the model is built at configure time.
#include <Eigen/Core>
#include <array>
#include <cstddef>

#include "control/kinematics/forward_kinematics.hpp"
#include "control/model/robot_model.hpp"

namespace capstep::control {

/// What the feed-forward needs from the model, sized from it and precomputed once (configure
/// time): link masses, CoMs and inertias, subtree masses, each joint's child link and axis, and
/// which joints lie on the path from each sole to the trunk.
struct FeedForwardModel {
  /// Precomputes from `model` (allocation-free; configure time). Precondition: model is valid.
  explicit FeedForwardModel(const RobotModel& model) noexcept;

  std::size_t link_count = 0;
  std::size_t dof = 0;
  double total_mass = 0.0;                               ///< kg
  std::array<int, kMaxLinks> parent{};                   ///< parent link, -1 for the trunk
  std::array<int, kMaxLinks> q_index{};                  ///< joint of the link, -1 if fixed
  std::array<double, kMaxLinks> mass{};                  ///< kg
  std::array<Eigen::Vector3d, kMaxLinks> com_in_link{};  ///< m
  std::array<Eigen::Matrix3d, kMaxLinks> inertia_about_com_in_link{};  ///< kg m^2
  std::array<double, kMaxLinks> subtree_mass{};          ///< kg, the link and its descendants
  std::array<int, kMaxDof> child_link{};                 ///< child link of joint j
  std::array<Eigen::Vector3d, kMaxDof> axis_in_child{};  ///< unit axis of joint j
  /// on_support_path[F][j]: joint j lies between sole F and the trunk (sole F is in its subtree).
  std::array<std::array<bool, kMaxDof>, 2> on_support_path{};
};

/// Per-cycle results and scratch of the feed-forward, fixed capacity (no heap).
struct FeedForwardData {
  /// Gravity torques of the last gravity_torque call (N m), model joint order.
  std::array<double, kMaxDof> tau_gravity_nm{};
  /// Inertial torques of the last inertial_torque call (N m), model joint order.
  std::array<double, kMaxDof> tau_inertial_nm{};

  // ---- Scratch (trunk frame). ----
  std::array<Eigen::Vector3d, kMaxLinks> first_moment_in_trunk{};  ///< subtree sum m c (kg m)
  std::array<Eigen::Vector3d, kMaxLinks> origin_in_trunk{};
  std::array<Eigen::Vector3d, kMaxLinks> axis_in_trunk{};  ///< axis of the link's parent joint
  std::array<Eigen::Vector3d, kMaxLinks> com_offset_in_trunk{};  ///< c_l - o_l
  std::array<Eigen::Vector3d, kMaxLinks> omega_in_trunk{};
  std::array<Eigen::Vector3d, kMaxLinks> omega_dot_in_trunk{};
  std::array<Eigen::Vector3d, kMaxLinks> origin_acc_in_trunk{};
  std::array<Eigen::Vector3d, kMaxLinks> force_in_trunk{};   ///< subtree force (N)
  std::array<Eigen::Vector3d, kMaxLinks> moment_in_trunk{};  ///< subtree moment about o_l (N m)
};

/// Joint torques (N m) that hold the robot static under gravity with the weight on the soles,
/// written to data.tau_gravity_nm (model joint order).
/// `kin`: forward_kinematics(model, kin, q) already ran for the current q (link poses in the trunk
/// frame). `g_in_trunk`: the gravity vector in the trunk frame (m/s^2), R_world_trunk^T (0, 0, -g).
/// `share_left`: fraction of the weight on the left sole, clamped to [0, 1] (1: single support on
/// the left foot, 0: on the right). Loop function: noexcept, allocation-free.
void gravity_torque(const FeedForwardModel& model, const KinematicsData& kin,
                    const Eigen::Vector3d& g_in_trunk, double share_left,
                    FeedForwardData& data) noexcept;

/// Joint torques (N m) that give the joints' free distal subtrees (swing leg, arms, head) the
/// accelerations `qdd` (rad/s^2) at velocities `dq` (rad/s), with the trunk as an inertial base and
/// without gravity (see the top of this file), written to data.tau_inertial_nm. Leg joints are
/// weighted by the other foot's share of the weight (0 on a single-support leg); `share_left` as
/// in gravity_torque. `dq`, `qdd`: model.dof() values in model joint order. `kin`:
/// forward_kinematics ran for the current q. Loop function: noexcept, allocation-free.
void inertial_torque(const FeedForwardModel& model, const KinematicsData& kin, const double* dq,
                     const double* qdd, double share_left, FeedForwardData& data) noexcept;

/// The same recursion without the support weighting: the fixed-trunk inverse dynamics of the
/// whole tree (no gravity), into data.tau_inertial_nm. For tests and tools. Loop function.
void fixed_trunk_inverse_dynamics(const FeedForwardModel& model, const KinematicsData& kin,
                                  const double* dq, const double* qdd,
                                  FeedForwardData& data) noexcept;

}  // namespace capstep::control
