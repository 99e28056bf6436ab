// The field's lines and landmarks derived from its dimensions (see the header for the frame and
// the orientation conventions).
#include "control/world/field_model.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace capstep::control {
namespace {

constexpr double kPi = std::numbers::pi;

void require_less(double a, const char* a_name, double b, const char* b_name) {
  if (!(a < b))
    throw std::invalid_argument(std::string("field: ") + a_name + " (" + std::to_string(a) +
                                " m) must be smaller than " + b_name + " (" + std::to_string(b) +
                                " m)");
}

}  // namespace

const char* landmark_type_name(LandmarkType t) noexcept {
  switch (t) {
    case LandmarkType::ball:
      return "ball";
    case LandmarkType::goal_post:
      return "goal_post";
    case LandmarkType::l_corner:
      return "l_corner";
    case LandmarkType::t_junction:
      return "t_junction";
    case LandmarkType::x_crossing:
      return "x_crossing";
    case LandmarkType::penalty_mark:
      return "penalty_mark";
    case LandmarkType::line:
      return "line";
  }
  return "unknown";
}

FieldModel::FieldModel(const FieldDimensions& dims) : dims_(dims) {
  const double hl = 0.5 * dims.length_m, hw = 0.5 * dims.width_m;
  const double gw = 0.5 * dims.goal_area_width_m, gd = dims.goal_area_depth_m;
  require_less(dims.goal_width_m, "goal_width_m", dims.goal_area_width_m, "goal_area_width_m");
  require_less(dims.goal_area_width_m, "goal_area_width_m", dims.width_m, "width_m");
  require_less(dims.goal_area_depth_m, "goal_area_depth_m", hl - dims.centre_circle_radius_m,
               "half the length less the centre circle's radius");
  require_less(dims.penalty_mark_distance_m, "penalty_mark_distance_m", hl, "half the length");
  require_less(dims.centre_circle_radius_m, "centre_circle_radius_m", hw, "half the width");

  const double signs[2] = {1.0, -1.0};
  auto add = [&](LandmarkType t, double x, double y, double orientation, int symmetry) {
    landmarks_.push_back({t, {x, y}, std::remainder(orientation, 2.0 * kPi), symmetry});
  };
  // Grouped by type, in LandmarkType order, so landmarks_of() is a slice.
  for (std::size_t t = 0; t < kLandmarkTypes; ++t) {
    type_begin_[t] = landmarks_.size();
    const auto type = static_cast<LandmarkType>(t);
    for (const double sx : signs) {
      for (const double sy : signs) {
        switch (type) {
          case LandmarkType::goal_post:
            add(type, sx * hl, sy * 0.5 * dims.goal_width_m, 0.0, 0);
            break;
          case LandmarkType::l_corner:
            add(type, sx * hl, sy * hw, std::atan2(-sy, -sx), 1);        // field corner
            add(type, sx * (hl - gd), sy * gw, std::atan2(-sy, sx), 1);  // goal area
            break;
          case LandmarkType::t_junction:
            add(type, sx * hl, sy * gw, sx > 0 ? kPi : 0.0, 1);       // goal area on the goal line
            if (sx > 0) add(type, 0.0, sy * hw, -sy * 0.5 * kPi, 1);  // centre line, touchline
            break;
          case LandmarkType::x_crossing:
            if (sx > 0) add(type, 0.0, sy * dims.centre_circle_radius_m, 0.0, 4);
            break;
          case LandmarkType::penalty_mark:
            if (sy > 0) add(type, sx * (hl - dims.penalty_mark_distance_m), 0.0, 0.0, 0);
            break;
          default:
            break;
        }
      }
    }
  }
  type_begin_[kLandmarkTypes] = landmarks_.size();

  lines_.push_back({{-hl, hw}, {hl, hw}});  // touchlines
  lines_.push_back({{-hl, -hw}, {hl, -hw}});
  lines_.push_back({{0.0, -hw}, {0.0, hw}});  // centre line
  for (const double sx : signs) {
    lines_.push_back({{sx * hl, -hw}, {sx * hl, hw}});                // goal line
    lines_.push_back({{sx * (hl - gd), -gw}, {sx * (hl - gd), gw}});  // goal-area front
    lines_.push_back({{sx * hl, gw}, {sx * (hl - gd), gw}});          // goal-area sides
    lines_.push_back({{sx * hl, -gw}, {sx * (hl - gd), -gw}});
  }
}

std::span<const Landmark> FieldModel::landmarks_of(LandmarkType t) const noexcept {
  const auto i = static_cast<std::size_t>(t);
  return std::span<const Landmark>(landmarks_)
      .subspan(type_begin_[i], type_begin_[i + 1] - type_begin_[i]);
}

}  // namespace capstep::control
