#pragma once
/// Where forward kinematics keeps its per-link results: padded columns of four doubles (one AVX or
/// two SSE2 registers each), in the pass's evaluation order, each column stored once. A joint about
/// a link axis leaves one column of its parent's frame unchanged and a fixed joint all three, so a
/// link's frame refers to those columns where they already are instead of copying them. Reading a
/// link gives the usual types: `poses[i]` is a Transform, `velocities[i]` an Eigen::Vector3d (built
/// on access from the stored columns: a few loads, no arithmetic).
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <cstring>

#include "control/model/robot_model.hpp"

namespace capstep::control {

/// Four doubles, 32-byte aligned; lane 3 is zero.
struct alignas(32) Padded4 {
  double v[4] = {0, 0, 0, 0};
};

/// One frame slot of the pass: columns 0..2 of the rotation and the origin, padded.
struct alignas(32) FrameSlot {
  Padded4 c[3];
  Padded4 p;
};

/// The poses of all links in the trunk frame. Copyable (offsets are relative to its own storage).
struct LinkPoses {
  /// Pose of link i in the trunk frame.
  Transform operator[](std::size_t link) const noexcept {
    Transform X;
    const char* base = reinterpret_cast<const char*>(slots.data());
    for (int k = 0; k < 3; ++k) {
      std::memcpy(X.R.col(k).data(), base + source[link][static_cast<std::size_t>(k)],
                  3 * sizeof(double));
    }
    std::memcpy(X.p.data(), base + source[link][3], 3 * sizeof(double));
    return X;
  }
  std::size_t size() const noexcept { return count; }

  // ---- Storage, written by the FK pass. ----
  std::size_t count = 0;
  std::array<FrameSlot, kMaxLinks> slots{};  ///< slot 0: the trunk (identity)
  /// Per link: byte offsets into `slots` of its rotation columns 0..2 and of its origin.
  std::array<std::array<std::int32_t, 4>, kMaxLinks> source{};
};

/// One 3-vector per link (angular or linear velocity), padded, in the pass's slot order.
struct LinkVectors {
  /// The vector of link i.
  Eigen::Vector3d operator[](std::size_t link) const noexcept {
    const Padded4& s = slots[static_cast<std::size_t>(slot_of_link[link])];
    return {s.v[0], s.v[1], s.v[2]};
  }
  std::size_t size() const noexcept { return count; }

  // ---- Storage, written by the FK pass. ----
  std::size_t count = 0;
  std::array<Padded4, kMaxLinks> slots{};  ///< slot 0: the trunk (zero)
  std::array<std::int32_t, kMaxLinks> slot_of_link{};
};

}  // namespace capstep::control
