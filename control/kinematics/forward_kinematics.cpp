// One pass over the links in topological order (parents first) with frames whose columns are
// padded to four doubles (Eigen::Vector4d: two SSE2 or one AVX register per column), the CoM sums
// accumulated in the same pass, and all joint sines/cosines from one batched call.
#include "control/kinematics/forward_kinematics.hpp"

#include "control/kinematics/sincos.hpp"

namespace capstep::control {
namespace {

using V4 = Eigen::Vector4d;

// Rotation part for fixed joints with a rotated origin and general axes (not on the shipped
// robot's hot path): R_local = R0 (fixed) or R0 Rot(axis, q) (Rodrigues: I + s K + (1 - c) K^2).
[[gnu::noinline]] void place_general(const RobotModel& model, const FkEntry& e,
                                     const KinematicsData::Frame4& P, double s, double c,
                                     KinematicsData::Frame4& F) noexcept {
  const Joint& j = model.joint(static_cast<std::size_t>(e.joint));
  Eigen::Matrix3d R = j.X_parent_child_zero.R;
  if (e.kind == FkKind::general) {
    const Eigen::Vector3d& a = j.axis_in_child;
    Eigen::Matrix3d K;
    K << 0.0, -a.z(), a.y(), a.z(), 0.0, -a.x(), -a.y(), a.x(), 0.0;
    R = R * (Eigen::Matrix3d::Identity() + s * K + (1.0 - c) * (K * K));
  }
  F.c0 = P.c0 * R(0, 0) + P.c1 * R(1, 0) + P.c2 * R(2, 0);
  F.c1 = P.c0 * R(0, 1) + P.c1 * R(1, 1) + P.c2 * R(2, 1);
  F.c2 = P.c0 * R(0, 2) + P.c1 * R(1, 2) + P.c2 * R(2, 2);
}

// F = P * (translation t, rotation R0 Rot(axis, q)) for the entry's kind.
[[gnu::always_inline]] inline void place(const RobotModel& model, const FkEntry& e, const KinematicsData::Frame4& P,
                  double s, double c, KinematicsData::Frame4& F) noexcept {
  switch (e.t_kind) {
    case VecKind::zero: F.p = P.p; break;
    case VecKind::z_only: F.p = P.p + P.c2 * e.t[2]; break;
    case VecKind::general: F.p = P.p + P.c0 * e.t[0] + P.c1 * e.t[1] + P.c2 * e.t[2]; break;
  }
  switch (e.kind) {
    case FkKind::axis_x:
      F.c0 = P.c0;
      F.c1 = c * P.c1 + s * P.c2;
      F.c2 = c * P.c2 - s * P.c1;
      break;
    case FkKind::axis_y:
      F.c0 = c * P.c0 - s * P.c2;
      F.c1 = P.c1;
      F.c2 = s * P.c0 + c * P.c2;
      break;
    case FkKind::axis_z:
      F.c0 = c * P.c0 + s * P.c1;
      F.c1 = c * P.c1 - s * P.c0;
      F.c2 = P.c2;
      break;
    case FkKind::fixed_translation:
      F.c0 = P.c0;
      F.c1 = P.c1;
      F.c2 = P.c2;
      break;
    case FkKind::fixed:
    case FkKind::general:
    case FkKind::root:
      place_general(model, e, P, s, c, F);
      break;
  }
}

inline void store(const KinematicsData::Frame4& F, Transform& X) noexcept {
  X.R.col(0) = F.c0.head<3>();
  X.R.col(1) = F.c1.head<3>();
  X.R.col(2) = F.c2.head<3>();
  X.p = F.p.head<3>();
}

template <bool kVelocity>
[[gnu::always_inline]] inline void fk_pass(const RobotModel& model, KinematicsData& d, const JointVector& q,
                    const JointVector* dq) noexcept {
  sincos_batch(q.data(), d.sin_q.data(), d.cos_q.data(), model.dof());
  const auto& table = model.fk_table();
  const std::size_t n = model.link_count();
  auto& f = d.frame4;
  f[0].c0 = V4(1, 0, 0, 0);
  f[0].c1 = V4(0, 1, 0, 0);
  f[0].c2 = V4(0, 0, 1, 0);
  f[0].p.setZero();
  d.X_trunk_link[0] = Transform{};
  V4 sum = table[0].mass_com;  // trunk: sum m (p + R com) with p = 0, R = I
  Eigen::Vector3d sum_v = Eigen::Vector3d::Zero();
  if constexpr (kVelocity) {
    d.omega_link_in_trunk[0].setZero();
    d.v_link_in_trunk[0].setZero();
  }
  const auto& order = model.fk_order();
  for (std::size_t k_link = 1; k_link < n; ++k_link) {
    const std::size_t i = static_cast<std::size_t>(order[k_link]);
    const FkEntry& e = table[i];
    const std::size_t p = static_cast<std::size_t>(e.parent);
    const bool moving = e.q_index >= 0;
    const std::size_t k = moving ? static_cast<std::size_t>(e.q_index) : 0;
    const double s = moving ? d.sin_q[k] : 0.0;
    const double c = moving ? d.cos_q[k] : 1.0;
    KinematicsData::Frame4& F = f[i];
    place(model, e, f[p], s, c, F);
    V4 r = V4::Zero();  // R * (m com)
    switch (e.mass_com_kind) {
      case VecKind::zero: break;
      case VecKind::z_only: r = F.c2 * e.mass_com[2]; break;
      case VecKind::general:
        r = F.c0 * e.mass_com[0] + F.c1 * e.mass_com[1] + F.c2 * e.mass_com[2];
        break;
    }
    if (e.mass > 0.0) sum += e.mass * F.p + r;
    if constexpr (kVelocity) {
      const Eigen::Vector3d wp = d.omega_link_in_trunk[p];
      Eigen::Vector3d& v = d.v_link_in_trunk[i];
      Eigen::Vector3d& w = d.omega_link_in_trunk[i];
      v = d.v_link_in_trunk[p];
      if (e.t_kind != VecKind::zero) v += wp.cross((F.p - f[p].p).head<3>());
      w = wp;
      if (moving) {
        const V4 axis_w = F.c0 * e.axis[0] + F.c1 * e.axis[1] + F.c2 * e.axis[2];
        w += axis_w.head<3>() * (*dq)[e.q_index];
      }
      if (e.mass > 0.0) sum_v += e.mass * v + w.cross(r.head<3>());
    }
    store(F, d.X_trunk_link[i]);
  }
  const double inv_mass = 1.0 / model.total_mass();
  d.com_in_trunk = sum.head<3>() * inv_mass;
  if constexpr (kVelocity) d.com_vel_in_trunk = sum_v * inv_mass;
}

}  // namespace

// Built twice on x86-64 with GCC (x86-64-v3 clone + baseline, chosen by the CPU at load time, as
// sincos_batch): the default build stays portable and uses AVX2 where present. Same results
// (no FMA contraction in ISO C++ mode).
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(__AVX2__)
#define CAPSTEP_FK_CLONES __attribute__((target_clones("arch=x86-64-v3", "default")))
#else
#define CAPSTEP_FK_CLONES
#endif

KinematicsData::KinematicsData(const RobotModel& model) noexcept
    : link_count(model.link_count()), dof(model.dof()), total_mass(model.total_mass()) {
  for (auto& w : omega_link_in_trunk) w.setZero();
  for (auto& v : v_link_in_trunk) v.setZero();
}

CAPSTEP_FK_CLONES
void forward_kinematics(const RobotModel& model, KinematicsData& data, const JointVector& q) noexcept {
  fk_pass<false>(model, data, q, nullptr);
}

CAPSTEP_FK_CLONES
void forward_kinematics(const RobotModel& model, KinematicsData& data, const JointVector& q,
                        const JointVector& dq) noexcept {
  fk_pass<true>(model, data, q, &dq);
}

const Eigen::Vector3d& center_of_mass(const RobotModel&, KinematicsData& data) noexcept {
  return data.com_in_trunk;  // accumulated during the forward-kinematics pass
}

const Eigen::Vector3d& center_of_mass_velocity(const RobotModel&, KinematicsData& data) noexcept {
  return data.com_vel_in_trunk;  // accumulated during the velocity pass
}

}  // namespace capstep::control
