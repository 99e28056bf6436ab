#pragma once
/// Frame names used across capstep, defined once. A relation between frames is written in Drake's
/// order, reference first: `R_world_trunk`, `X_trunk_sole`; a point in a frame is `com_in_support`.
///
/// - world:   gravity-aligned (z up), heading from the compass (x = true north after declination)
///            or, where no compass is used, the estimator's initial yaw.
/// - trunk:   the model's root link; origin at hip-yaw level on the body's midline, x forward,
///            y left, z up when standing upright.
/// - hip:     per leg, origin at the hip pitch joint's origin at q = 0 (the intersection of the
///            three hip axes where they meet in one point), axes parallel to trunk.
/// - sole:    per foot, on the sole plate under the ankle axes; z normal to the sole, x forward.
/// - support: origin at the support foot's sole frame, z against gravity, x the sole's x projected
///            onto the horizontal plane (the frame the capture-step controller works in).
/// - imu:     the IMU board frame (the URDF link config/robot.yaml `imu.link` names, plus the
///            configured mounting rotation).
/// Link names are the robot's own: the sole links are config/robot.yaml `soles`, the trunk is the
/// URDF's root link; none is written in code.
#include <cstdint>
#include <string_view>

namespace capstep::control {

/// Identifies a foot; also indexes per-foot arrays.
enum class Foot : std::uint8_t { left = 0, right = 1 };

/// The other foot.
constexpr Foot other(Foot f) noexcept { return f == Foot::left ? Foot::right : Foot::left; }

namespace frames {
inline constexpr std::string_view kWorld = "world";
inline constexpr std::string_view kSupport = "support";
}  // namespace frames

}  // namespace capstep::control
