#pragma once
/// The soccer field as an immutable model: its dimensions, line segments and point landmarks
/// (L-corners, T-junctions, X-crossings, penalty marks, goal posts) with their orientations, all
/// in the field frame. Built once from config/field.yaml (control/world/field_loader.hpp) and
/// shared read-only by the simulated perception (sim/field/) and the localization
/// (control/localization/).
///
/// Field frame: origin at the centre spot, x towards the opponent goal, y left, z up. The field is
/// point-symmetric about the origin (both goals have the same colour), so every landmark has a
/// twin at (-x, -y) with its orientation turned by pi: a pose and its mirror (-x, -y, theta + pi)
/// see the same scene.
///
/// Orientation of a landmark (what a detector reports about its shape, turned into the field
/// frame):
/// - L-corner: direction of the bisector between its two arms, pointing between them;
/// - T-junction: direction of its stem, pointing away from the bar;
/// - X-crossing: direction of one of its lines; defined modulo pi/2 (symmetry 4);
/// - goal posts, penalty marks, lines: no orientation (symmetry 0).
#include <array>
#include <cstddef>
#include <span>
#include <vector>

namespace capstep::control {

/// What a detection or a landmark is. Also indexes per-type arrays.
enum class LandmarkType : unsigned char {
  ball = 0,
  goal_post,
  l_corner,
  t_junction,
  x_crossing,
  penalty_mark,
  line,  ///< a field line; its "position" is the foot of the perpendicular from the observer
};
inline constexpr std::size_t kLandmarkTypes = 7;

/// "goal_post", "l_corner", ...: for configs, CSV and messages.
const char* landmark_type_name(LandmarkType t) noexcept;

/// A point in the field plane.
struct Point2 {
  double x_m = 0.0;
  double y_m = 0.0;
};

/// A fixed point landmark.
struct Landmark {
  LandmarkType type = LandmarkType::goal_post;
  Point2 position_in_field;
  double orientation_in_field_rad = 0.0;
  int symmetry = 0;  ///< 0: no orientation; k: orientation defined modulo 2 pi / k
};

/// A straight field line between two points (its painted centre line).
struct LineSegment {
  Point2 a_in_field;
  Point2 b_in_field;
};

/// The field's dimensions as configured (metres).
struct FieldDimensions {
  double length_m = 9.0;
  double width_m = 6.0;
  double line_width_m = 0.05;
  double goal_width_m = 2.6;
  double goal_depth_m = 0.6;
  double goal_height_m = 1.8;
  double goal_post_diameter_m = 0.1;
  double goal_area_depth_m = 1.0;
  double goal_area_width_m = 5.0;
  double penalty_mark_distance_m = 2.1;
  double centre_circle_radius_m = 0.75;
  double border_strip_m = 0.7;
};

/// The field: dimensions, lines and landmarks. Immutable once built.
class FieldModel {
 public:
  /// Derives lines and landmarks from `dims`; throws std::invalid_argument when the dimensions do
  /// not describe a field (e.g. the goal area wider than the field), naming the field.
  explicit FieldModel(const FieldDimensions& dims);

  const FieldDimensions& dimensions() const noexcept { return dims_; }
  /// Every point landmark, grouped by type (ordered as LandmarkType).
  std::span<const Landmark> landmarks() const noexcept { return landmarks_; }
  /// The landmarks of one type (empty for ball and line).
  std::span<const Landmark> landmarks_of(LandmarkType t) const noexcept;
  /// The straight lines (touchlines, goal lines, centre line, goal-area lines).
  std::span<const LineSegment> lines() const noexcept { return lines_; }
  /// Half length and half width (the field lines' extent).
  double half_length_m() const noexcept { return 0.5 * dims_.length_m; }
  double half_width_m() const noexcept { return 0.5 * dims_.width_m; }

 private:
  FieldDimensions dims_;
  std::vector<Landmark> landmarks_;
  std::vector<LineSegment> lines_;
  std::array<std::size_t, kLandmarkTypes + 1> type_begin_{};
};

}  // namespace capstep::control
