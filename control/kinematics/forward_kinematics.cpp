// One pass over the links in a precomputed order (parents first, limbs interleaved so their
// dependency chains overlap), compiled from the model by KinematicsData's constructor:
// - every joint on the shipped robot is a revolute about +-x, +-y or +-z of its link with an origin
//   that is a pure translation, so its rotation mixes two columns of the parent frame (u, v) and
//   keeps the third (w): 4 vector multiplies instead of a 3x3 product; fixed joints are the same
//   step with sin 0, cos 1 (exact copies), so the pass has no per-link branch on the joint kind;
// - frames are four padded columns of four doubles (one AVX or two SSE2 registers each), held in
//   GCC/Clang vector types so the x86-64-v3 clone uses 256-bit registers;
// - the CoM and CoM-velocity sums are accumulated in the same pass (two accumulators each, to
//   halve the loop-carried add chain), all sines/cosines come from one batched call.
// Joints with a rotated origin or a skew axis take a slower general step (Rodrigues).
#include "control/kinematics/forward_kinematics.hpp"

#include <cstring>

#include "control/kinematics/sincos.hpp"

namespace capstep::control {
namespace {

using Step = KinematicsData::Step;
using Frame4 = KinematicsData::Frame4;
using Vel4 = KinematicsData::Vel4;

// Internal to this file and always inlined, so the ABI of 32-byte vectors in the baseline build
// never matters (GCC still notes it where the functions are inlined into the baseline clone).
#pragma GCC diagnostic ignored "-Wpsabi"
typedef double V4 __attribute__((vector_size(32)));

[[gnu::always_inline]] inline V4 load(const double* p) noexcept {
  V4 v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
[[gnu::always_inline]] inline void store(double* p, V4 v) noexcept { std::memcpy(p, &v, sizeof v); }
[[gnu::always_inline]] inline void store3(double* p, V4 v) noexcept {
  std::memcpy(p, &v, 3 * sizeof(double));
}
[[gnu::always_inline]] inline V4 splat(double x) noexcept { return V4{x, x, x, x}; }
[[gnu::always_inline]] inline V4 yzx(V4 a) noexcept { return __builtin_shufflevector(a, a, 1, 2, 0, 3); }
// a x b = (a * b.yzx - a.yzx * b).yzx; lane 3 stays 0.
[[gnu::always_inline]] inline V4 cross(V4 a, V4 b) noexcept { return yzx(a * yzx(b) - yzx(a) * b); }

// General step: F.c_k = sum_j P.c_j R_local(j, k) with R_local = R0 Rot(axis, q) (Rodrigues:
// I + s K + (1 - c) K^2). Not on the shipped robot's path.
[[gnu::noinline]] void rotate_general(const RobotModel& model, const Step& st, const Frame4& P, double s,
                                      double c, Frame4& F) noexcept {
  const Joint& j = model.joint(static_cast<std::size_t>(st.joint));
  Eigen::Matrix3d R = j.X_parent_child_zero.R;
  if (j.type == JointType::revolute) {
    const Eigen::Vector3d& a = j.axis_in_child;
    Eigen::Matrix3d K;
    K << 0.0, -a.z(), a.y(), a.z(), 0.0, -a.x(), -a.y(), a.x(), 0.0;
    R = R * (Eigen::Matrix3d::Identity() + s * K + (1.0 - c) * (K * K));
  }
  const V4 P0 = load(P.c[0]), P1 = load(P.c[1]), P2 = load(P.c[2]);
  for (int k = 0; k < 3; ++k) store(F.c[k], P0 * R(0, k) + P1 * R(1, k) + P2 * R(2, k));
}

// One link: pose, CoM contribution and (kVelocity) velocities.
template <bool kVelocity>
[[gnu::always_inline]] inline void fk_step(const RobotModel& model, KinematicsData& d, std::size_t k,
                                           V4& sum, V4& sum_v) noexcept {
  const Step& st = d.steps[k];
  const Frame4& P = d.frame4[static_cast<std::size_t>(st.parent)];
  Frame4& F = d.frame4[k + 1];
  const std::size_t qi = static_cast<std::size_t>(st.q);
  const std::size_t link = static_cast<std::size_t>(st.link);
  // Loads first: the stores below may alias anything holding doubles.
  const double s = d.sin_q[qi], c = d.cos_q[qi];
  const V4 Pu = load(P.c[st.u]), Pv = load(P.c[st.v]), Pw = load(P.c[st.w]), Pp = load(P.p);
  const V4 dp = Pu * st.t[0] + Pv * st.t[1] + Pw * st.t[2];  // R_trunk_parent t
  const V4 p = Pp + dp;
  const double mu = st.mass_com[0], mv = st.mass_com[1], mw = st.mass_com[2], m = st.mass;
  V4 wp{}, vp{};
  double dqi = 0.0, sign = 1.0;
  if constexpr (kVelocity) {
    const Vel4& Vp = d.vel4[static_cast<std::size_t>(st.parent)];
    wp = load(Vp.w);
    vp = load(Vp.v);
    dqi = d.dq_pad[qi];
    sign = st.axis_sign;
  }
  V4 Fu, Fv, Fw, axis{};
  if (!st.general) [[likely]] {
    Fu = c * Pu + s * Pv;
    Fv = c * Pv - s * Pu;
    Fw = Pw;
    store(F.c[st.u], Fu);
    store(F.c[st.v], Fv);
    store(F.c[st.w], Fw);
    if constexpr (kVelocity) axis = Fw * sign;
  } else {
    rotate_general(model, st, P, s, c, F);  // u, v, w = 0, 1, 2 for general steps
    Fu = load(F.c[0]);
    Fv = load(F.c[1]);
    Fw = load(F.c[2]);
    if constexpr (kVelocity) axis = Fu * st.axis[0] + Fv * st.axis[1] + Fw * st.axis[2];
  }
  store(F.p, p);
  const V4 r = Fu * mu + Fv * mv + Fw * mw;  // R_trunk_link (m com)
  sum += p * m + r;
  // Results in the public layout: columns 0 and 1 as four doubles each (the spare lane lands in
  // the next column, written right after), column 2 and p as three.
  Transform& X = d.X_trunk_link[link];
  store(X.R.data(), load(F.c[0]));
  store(X.R.data() + 3, load(F.c[1]));
  store3(X.R.data() + 6, load(F.c[2]));
  store3(X.p.data(), p);
  if constexpr (kVelocity) {
    const V4 w = wp + axis * dqi;
    const V4 v = vp + cross(wp, dp);
    sum_v += v * m + cross(w, r);
    Vel4& V = d.vel4[k + 1];
    store(V.w, w);
    store(V.v, v);
    store3(d.omega_link_in_trunk[link].data(), w);
    store3(d.v_link_in_trunk[link].data(), v);
  }
}

template <bool kVelocity>
[[gnu::always_inline]] inline void fk_pass(const RobotModel& model, KinematicsData& d, const JointVector& q,
                                           const JointVector* dq) noexcept {
  sincos_batch(q.data(), d.sin_q.data(), d.cos_q.data(), d.dof);
  if constexpr (kVelocity) {
    for (std::size_t j = 0; j < d.dof; ++j) d.dq_pad[j] = dq->data()[j];
  }
  V4 sum0 = load(d.trunk_mass_com), sum1{}, sum_v0{}, sum_v1{};
  const std::size_t n = d.step_count;
  std::size_t k = 0;
  for (; k + 1 < n; k += 2) {
    fk_step<kVelocity>(model, d, k, sum0, sum_v0);
    fk_step<kVelocity>(model, d, k + 1, sum1, sum_v1);
  }
  if (k < n) fk_step<kVelocity>(model, d, k, sum0, sum_v0);
  store3(d.com_in_trunk.data(), (sum0 + sum1) * d.inv_total_mass);
  if constexpr (kVelocity) store3(d.com_vel_in_trunk.data(), (sum_v0 + sum_v1) * d.inv_total_mass);
}

bool is_unit_axis(const Eigen::Vector3d& a, int& axis, double& sign) noexcept {
  for (int k = 0; k < 3; ++k) {
    for (double sg : {1.0, -1.0}) {
      if (a.isApprox(sg * Eigen::Vector3d::Unit(k), 1e-15)) {
        axis = k;
        sign = sg;
        return true;
      }
    }
  }
  return false;
}

}  // namespace

KinematicsData::KinematicsData(const RobotModel& model) noexcept
    : link_count(model.link_count()), dof(model.dof()), total_mass(model.total_mass()) {
  static_assert(sizeof(Transform) == 12 * sizeof(double), "FK stores assume a packed Transform");
  inv_total_mass = total_mass > 0.0 ? 1.0 / total_mass : 0.0;
  for (auto& w : omega_link_in_trunk) w.setZero();
  for (auto& v : v_link_in_trunk) v.setZero();
  sin_q[kFixedSlot] = 0.0;
  cos_q[kFixedSlot] = 1.0;
  dq_pad[kFixedSlot] = 0.0;
  Frame4& trunk = frame4[0];
  for (int c = 0; c < 3; ++c) {
    for (int r = 0; r < 4; ++r) trunk.c[c][r] = r == c ? 1.0 : 0.0;
  }
  for (double& x : trunk.p) x = 0.0;
  const Link& root = model.link(0);
  for (int r = 0; r < 3; ++r) trunk_mass_com[r] = root.mass * root.com_in_link[r];
  X_trunk_link[0] = Transform{};

  // Evaluation order: by depth (parents first), so consecutive steps belong to different limbs.
  std::array<int, kMaxLinks> depth{}, slot{};
  std::array<std::int32_t, kMaxLinks> order{};
  std::size_t n = 0;
  for (int dd = 1; n + 1 < link_count; ++dd) {
    for (std::size_t i = 1; i < link_count; ++i) {
      depth[i] = depth[static_cast<std::size_t>(model.link(i).parent)] + 1;
      if (depth[i] == dd) order[n++] = static_cast<std::int32_t>(i);
    }
  }
  step_count = n;
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t i = static_cast<std::size_t>(order[k]);
    slot[i] = static_cast<int>(k + 1);
    const Link& l = model.link(i);
    const Joint& j = model.joint(static_cast<std::size_t>(l.parent_joint));
    Step& st = steps[k];
    st.parent = slot[static_cast<std::size_t>(l.parent)];
    st.link = static_cast<std::int32_t>(i);
    st.joint = l.parent_joint;
    st.mass = l.mass;
    const bool revolute = j.type == JointType::revolute;
    st.q = revolute ? j.q_index : static_cast<std::int32_t>(kFixedSlot);
    int w = 0;
    double sign = 1.0;
    const bool translation_only = j.X_parent_child_zero.R.isIdentity(1e-15);
    st.general = !translation_only || (revolute && !is_unit_axis(j.axis_in_child, w, sign));
    // Fast step: rotation about +-e_w mixes columns u, v; a negative axis swaps u and v.
    int u = 0, v = 1;
    if (st.general) {
      w = 2;
      for (int r = 0; r < 3; ++r) st.axis[r] = revolute ? j.axis_in_child[r] : 0.0;
    } else {
      u = (w + 1) % 3;
      v = (w + 2) % 3;
      if (sign < 0.0) std::swap(u, v);
    }
    st.u = static_cast<std::uint8_t>(u);
    st.v = static_cast<std::uint8_t>(v);
    st.w = static_cast<std::uint8_t>(w);
    st.axis_sign = sign;
    // t and m com in the step's column order (u, v, w).
    const int col[3] = {u, v, w};
    for (int r = 0; r < 3; ++r) {
      st.t[r] = j.X_parent_child_zero.p[col[r]];
      st.mass_com[r] = l.mass * l.com_in_link[col[r]];
    }
  }
}

// Built twice on x86-64 with GCC (x86-64-v3 clone + baseline, chosen by the CPU at load time, as
// sincos_batch): the default build stays portable and uses AVX2/FMA where present.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(__AVX2__)
#define CAPSTEP_FK_CLONES __attribute__((target_clones("arch=x86-64-v3", "default")))
#else
#define CAPSTEP_FK_CLONES
#endif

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
