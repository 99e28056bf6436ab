// One pass over the links in a precomputed order (parents first, limbs interleaved so their
// dependency chains overlap), compiled from the model by KinematicsData's constructor:
// - every joint on the shipped robot is a revolute about +-x, +-y or +-z of its link with an origin
//   that is a pure translation, so its rotation mixes two columns of the parent frame (u, v) and
//   keeps the third (w): 4 vector multiplies instead of a 3x3 product, and the kept column is not
//   copied (the link refers to it where the parent stored it). Fixed joints are the same step with
//   sin 0, cos 1 (exact copies), so the pass has no per-link branch on the joint kind;
// - frames are padded columns of four doubles (link_frames.hpp) in GCC/Clang vector types, so the
//   x86-64-v3 clone uses 256-bit registers; a step loads 4 columns and stores 3;
// - the CoM and CoM-velocity sums are accumulated in the same pass (two accumulators each, to
//   halve the loop-carried add chain); all sines/cosines come from one batched call.
// Joints with a rotated origin or a skew axis take a slower general step (Rodrigues).
#include "control/kinematics/forward_kinematics.hpp"

#include <cstring>
#include <utility>

#include "control/kinematics/sincos.hpp"

namespace capstep::control {
namespace {

using Step = KinematicsData::Step;

// Four doubles as one value: V4 (a GCC/Clang vector, one AVX register) for AVX2 code, V2x2 (two
// SSE2 registers) for the baseline, where GCC would lower a 32-byte vector through the stack. Both
// are internal to this file and always inlined, so the ABI of 32-byte vectors in baseline code
// never matters (GCC still notes it).
#pragma GCC diagnostic ignored "-Wpsabi"
// maybe_unused: each build uses one of the two vector types.
#define CAPSTEP_AI [[gnu::always_inline, maybe_unused]] inline
typedef double V2 __attribute__((vector_size(16)));
typedef double V4 __attribute__((vector_size(32)));
struct V2x2 {
  V2 lo, hi;
};
CAPSTEP_AI V2x2 operator+(V2x2 a, V2x2 b) noexcept { return {a.lo + b.lo, a.hi + b.hi}; }
CAPSTEP_AI V2x2 operator-(V2x2 a, V2x2 b) noexcept { return {a.lo - b.lo, a.hi - b.hi}; }
CAPSTEP_AI V2x2 operator*(V2x2 a, V2x2 b) noexcept { return {a.lo * b.lo, a.hi * b.hi}; }
CAPSTEP_AI V2x2 operator*(V2x2 a, double x) noexcept {
  const V2 t = {x, x};
  return {a.lo * t, a.hi * t};
}
CAPSTEP_AI V2x2 operator*(double x, V2x2 a) noexcept { return a * x; }
CAPSTEP_AI V2x2& operator+=(V2x2& a, V2x2 b) noexcept { return a = a + b; }

template <class V>
CAPSTEP_AI V load(const void* p) noexcept {
  V v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
template <class V>
CAPSTEP_AI void store(void* p, V v) noexcept {
  std::memcpy(p, &v, sizeof v);
}
// V2x2 half by half, so its halves stay in registers (a memcpy of the struct goes through the
// stack).
template <>
CAPSTEP_AI V2x2 load<V2x2>(const void* p) noexcept {
  return {load<V2>(p), load<V2>(static_cast<const char*>(p) + sizeof(V2))};
}
template <>
CAPSTEP_AI void store<V2x2>(void* p, V2x2 v) noexcept {
  store(p, v.lo);
  store(static_cast<char*>(p) + sizeof(V2), v.hi);
}
// Three doubles: a 16-byte store of lanes 0, 1 and an 8-byte store of lane 2 (a 24-byte memcpy
// would go through the stack).
CAPSTEP_AI void store3(double* p, V4 v) noexcept {
  const V2 lo = __builtin_shufflevector(v, v, 0, 1);
  std::memcpy(p, &lo, sizeof lo);
  p[2] = v[2];
}
CAPSTEP_AI void store3(double* p, V2x2 v) noexcept {
  std::memcpy(p, &v.lo, sizeof v.lo);
  p[2] = v.hi[0];
}
CAPSTEP_AI V4 yzx(V4 a) noexcept { return __builtin_shufflevector(a, a, 1, 2, 0, 3); }
CAPSTEP_AI V2x2 yzx(V2x2 a) noexcept {
  return {__builtin_shufflevector(a.lo, a.hi, 1, 2), __builtin_shufflevector(a.lo, a.hi, 0, 3)};
}
// a x b = (a * b.yzx - a.yzx * b).yzx; lane 3 stays 0.
template <class V>
CAPSTEP_AI V cross(V a, V b) noexcept {
  return yzx(a * yzx(b) - yzx(a) * b);
}

// General step: F.c_k = sum_j P.c_j R_local(j, k) with R_local = R0 Rot(axis, q) (Rodrigues:
// I + s K + (1 - c) K^2). Not on the shipped robot's path (scalar code).
[[gnu::noinline]] void rotate_general(const RobotModel& model, const Step& st, const char* base,
                                      double s, double c, FrameSlot& F) noexcept {
  const Joint& j = model.joint(static_cast<std::size_t>(st.joint));
  Eigen::Matrix3d R = j.X_parent_child_zero.R;
  if (j.type == JointType::revolute) {
    const Eigen::Vector3d& a = j.axis_in_child;
    Eigen::Matrix3d K;
    K << 0.0, -a.z(), a.y(), a.z(), 0.0, -a.x(), -a.y(), a.x(), 0.0;
    R = R * (Eigen::Matrix3d::Identity() + s * K + (1.0 - c) * (K * K));
  }
  Padded4 P[3];
  std::memcpy(P[0].v, base + st.off_pu, sizeof P[0].v);
  std::memcpy(P[1].v, base + st.off_pv, sizeof P[1].v);
  std::memcpy(P[2].v, base + st.off_pw, sizeof P[2].v);
  for (int k = 0; k < 3; ++k) {
    for (int r = 0; r < 4; ++r) {
      F.c[k].v[r] = P[0].v[r] * R(0, k) + P[1].v[r] * R(1, k) + P[2].v[r] * R(2, k);
    }
  }
}

// One link: pose, CoM contribution and (kVelocity) velocities.
template <class V, bool kVelocity>
CAPSTEP_AI void fk_step(const RobotModel& model, KinematicsData& d, std::size_t k, V& sum,
                        V& sum_v) noexcept {
  const Step& st = d.steps[k];
  const std::size_t qi = static_cast<std::size_t>(st.q);
  char* const base = reinterpret_cast<char*>(d.X_trunk_link.slots.data());
  // Loads first: the stores below may alias anything holding doubles.
  const double s = d.sin_q[qi], c = d.cos_q[qi];
  const V Pu = load<V>(base + st.off_pu), Pv = load<V>(base + st.off_pv),
          Pw = load<V>(base + st.off_pw), Pp = load<V>(base + st.off_pp);
  const V dp = Pu * st.t[0] + Pv * st.t[1] + Pw * st.t[2];  // R_trunk_parent t
  const V p = Pp + dp;
  const double mu = st.mass_com[0], mv = st.mass_com[1], mw = st.mass_com[2], m = st.mass;
  V wp{}, vp{};
  double dqi = 0.0, sign = 1.0;
  if constexpr (kVelocity) {
    const std::size_t parent = static_cast<std::size_t>(st.parent);
    wp = load<V>(d.omega_link_in_trunk.slots[parent].v);
    vp = load<V>(d.v_link_in_trunk.slots[parent].v);
    dqi = d.dq_pad[qi];
    sign = st.axis_sign;
  }
  V Fu, Fv, Fw, axis{};
  if (!st.general) [[likely]] {
    Fu = c * Pu + s * Pv;
    Fv = c * Pv - s * Pu;
    Fw = Pw;  // stays where the parent's column is
    store(base + st.off_fu, Fu);
    store(base + st.off_fv, Fv);
    if constexpr (kVelocity) axis = Fw * sign;
  } else {
    FrameSlot& F = d.X_trunk_link.slots[k + 1];
    rotate_general(model, st, base, s, c, F);
    Fu = load<V>(F.c[0].v);
    Fv = load<V>(F.c[1].v);
    Fw = load<V>(F.c[2].v);
    if constexpr (kVelocity) axis = Fu * st.axis[0] + Fv * st.axis[1] + Fw * st.axis[2];
  }
  store(base + st.off_fp, p);
  const V r = Fu * mu + Fv * mv + Fw * mw;  // R_trunk_link (m com)
  sum += p * m + r;
  if constexpr (kVelocity) {
    const V w = wp + axis * dqi;
    const V v = vp + cross(wp, dp);
    sum_v += v * m + cross(w, r);
    store(d.omega_link_in_trunk.slots[k + 1].v, w);
    store(d.v_link_in_trunk.slots[k + 1].v, v);
  }
}

template <class V, bool kVelocity>
CAPSTEP_AI void fk_pass(const RobotModel& model, KinematicsData& d, const JointVector& q,
                        const JointVector* dq) noexcept {
  sincos_batch(q.data(), d.sin_q.data(), d.cos_q.data(), d.dof);
  if constexpr (kVelocity) {
    for (std::size_t j = 0; j < d.dof; ++j) d.dq_pad[j] = dq->data()[j];
  }
  V sum0 = load<V>(d.trunk_mass_com), sum1{}, sum_v0{}, sum_v1{};
  const std::size_t n = d.step_count;
  std::size_t k = 0;
  for (; k + 1 < n; k += 2) {
    fk_step<V, kVelocity>(model, d, k, sum0, sum_v0);
    fk_step<V, kVelocity>(model, d, k + 1, sum1, sum_v1);
  }
  if (k < n) fk_step<V, kVelocity>(model, d, k, sum0, sum_v0);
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
  inv_total_mass = total_mass > 0.0 ? 1.0 / total_mass : 0.0;
  X_trunk_link.count = omega_link_in_trunk.count = v_link_in_trunk.count = link_count;
  sin_q[kFixedSlot] = 0.0;
  cos_q[kFixedSlot] = 1.0;
  dq_pad[kFixedSlot] = 0.0;
  FrameSlot& trunk = X_trunk_link.slots[0];
  for (std::size_t c = 0; c < 3; ++c) trunk.c[c].v[c] = 1.0;
  const Link& root = model.link(0);
  for (int r = 0; r < 3; ++r) trunk_mass_com[r] = root.mass * root.com_in_link[r];

  // Byte offset of column `col` (3: the origin) of a frame slot, and where each slot's columns are.
  const auto at = [](std::size_t slot, int col) {
    return static_cast<std::int32_t>(slot * sizeof(FrameSlot) +
                                     static_cast<std::size_t>(col) * sizeof(Padded4));
  };
  std::array<std::array<std::int32_t, 4>, kMaxLinks> source{};
  for (int col = 0; col < 4; ++col) source[0][static_cast<std::size_t>(col)] = at(0, col);
  X_trunk_link.source[0] = source[0];

  // Evaluation order: by depth (parents first), so consecutive steps belong to different limbs.
  std::array<int, kMaxLinks> depth{}, slot_of{};
  std::array<std::size_t, kMaxLinks> order{};
  std::size_t n = 0;
  for (int level = 1; n + 1 < link_count; ++level) {
    for (std::size_t i = 1; i < link_count; ++i) {
      depth[i] = depth[static_cast<std::size_t>(model.link(i).parent)] + 1;
      if (depth[i] == level) order[n++] = i;
    }
  }
  step_count = n;
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t i = order[k], self = k + 1;
    slot_of[i] = static_cast<int>(self);
    const Link& l = model.link(i);
    const Joint& j = model.joint(static_cast<std::size_t>(l.parent_joint));
    Step& st = steps[k];
    const std::size_t parent =
        static_cast<std::size_t>(slot_of[static_cast<std::size_t>(l.parent)]);
    st.parent = static_cast<std::int32_t>(parent);
    st.joint = l.parent_joint;
    st.mass = l.mass;
    const bool revolute = j.type == JointType::revolute;
    st.q = revolute ? j.q_index : static_cast<std::int32_t>(kFixedSlot);
    int w = 0;
    double sign = 1.0;
    const bool translation_only = j.X_parent_child_zero.R.isIdentity(1e-15);
    st.general = !translation_only || (revolute && !is_unit_axis(j.axis_in_child, w, sign));
    // Rotation about +-e_w mixes columns u, v; a negative axis swaps them.
    int u = 0, v = 1;
    if (st.general) {
      w = 2;
      for (int r = 0; r < 3; ++r) st.axis[r] = revolute ? j.axis_in_child[r] : 0.0;
    } else {
      u = (w + 1) % 3;
      v = (w + 2) % 3;
      if (sign < 0.0) std::swap(u, v);
    }
    st.axis_sign = sign;
    const int col[3] = {u, v, w};
    for (int r = 0; r < 3; ++r) {
      st.t[r] = j.X_parent_child_zero.p[col[r]];
      st.mass_com[r] = l.mass * l.com_in_link[col[r]];
    }
    const auto& ps = source[parent];
    st.off_pu = ps[static_cast<std::size_t>(u)];
    st.off_pv = ps[static_cast<std::size_t>(v)];
    st.off_pw = ps[static_cast<std::size_t>(w)];
    st.off_pp = ps[3];
    st.off_fu = at(self, u);
    st.off_fv = at(self, v);
    st.off_fp = at(self, 3);
    auto& own = source[self];
    own[static_cast<std::size_t>(u)] = st.off_fu;
    own[static_cast<std::size_t>(v)] = st.off_fv;
    own[static_cast<std::size_t>(w)] = st.general ? at(self, w) : st.off_pw;
    own[3] = st.off_fp;
    X_trunk_link.source[i] = own;
    omega_link_in_trunk.slot_of_link[i] = v_link_in_trunk.slot_of_link[i] =
        static_cast<std::int32_t>(self);
  }
}

namespace {

// The default build stays portable: on x86-64 with GCC the pass is also compiled for x86-64-v3
// (AVX2, FMA) and picked at run time when the CPU has it (as sincos_batch's target_clones).
// -DCAPSTEP_NO_TARGET_CLONES builds the baseline only (to measure what a CPU without AVX2 runs);
// a -march build with AVX uses V4 directly.
#if defined(__AVX__)
using NativeV = V4;
#else
using NativeV = V2x2;
#endif
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(__AVX2__) && \
    !defined(CAPSTEP_NO_TARGET_CLONES)
#define CAPSTEP_FK_DISPATCH 1
template <bool kVelocity>
[[gnu::target("arch=x86-64-v3")]] void fk_pass_v3(const RobotModel& model, KinematicsData& d,
                                                  const JointVector& q,
                                                  const JointVector* dq) noexcept {
  fk_pass<V4, kVelocity>(model, d, q, dq);
}
#endif

template <bool kVelocity>
inline void fk_dispatch(const RobotModel& model, KinematicsData& d, const JointVector& q,
                        const JointVector* dq) noexcept {
#ifdef CAPSTEP_FK_DISPATCH
  if (__builtin_cpu_supports("x86-64-v3")) return fk_pass_v3<kVelocity>(model, d, q, dq);
#endif
  fk_pass<NativeV, kVelocity>(model, d, q, dq);
}

}  // namespace

void forward_kinematics(const RobotModel& model, KinematicsData& data,
                        const JointVector& q) noexcept {
  fk_dispatch<false>(model, data, q, nullptr);
}

void forward_kinematics(const RobotModel& model, KinematicsData& data, const JointVector& q,
                        const JointVector& dq) noexcept {
  fk_dispatch<true>(model, data, q, &dq);
}

const Eigen::Vector3d& center_of_mass(const RobotModel&, KinematicsData& data) noexcept {
  return data.com_in_trunk;  // accumulated during the forward-kinematics pass
}

const Eigen::Vector3d& center_of_mass_velocity(const RobotModel&, KinematicsData& data) noexcept {
  return data.com_vel_in_trunk;  // accumulated during the velocity pass
}

}  // namespace capstep::control
