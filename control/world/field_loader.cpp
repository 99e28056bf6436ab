#include "control/world/field_loader.hpp"

#include <stdexcept>

#include "control/model/yaml_checks.hpp"

namespace capstep::control {
namespace {
const std::string kExample = "config/field.yaml";
}  // namespace

FieldModel field_model_from_string(const std::string& text, const std::string& file) {
  const YamlContext c{file, kExample};
  const YAML::Node root = load_yaml_text(c, text);
  check_keys(c, root, "",
             {"length_m", "width_m", "line_width_m", "goal_width_m", "goal_depth_m",
              "goal_height_m", "goal_post_diameter_m", "goal_area_depth_m", "goal_area_width_m",
              "penalty_mark_distance_m", "centre_circle_radius_m", "border_strip_m"});
  auto metres = [&](const char* key, double lo, double hi) {
    return get_double(c, root[key], key, lo, hi);
  };
  FieldDimensions d;
  d.length_m = metres("length_m", 1.0, 50.0);
  d.width_m = metres("width_m", 1.0, 50.0);
  d.line_width_m = metres("line_width_m", 0.0, 0.5);
  d.goal_width_m = metres("goal_width_m", 0.1, 20.0);
  d.goal_depth_m = metres("goal_depth_m", 0.0, 5.0);
  d.goal_height_m = metres("goal_height_m", 0.1, 5.0);
  d.goal_post_diameter_m = metres("goal_post_diameter_m", 0.01, 1.0);
  d.goal_area_depth_m = metres("goal_area_depth_m", 0.1, 20.0);
  d.goal_area_width_m = metres("goal_area_width_m", 0.1, 50.0);
  d.penalty_mark_distance_m = metres("penalty_mark_distance_m", 0.1, 25.0);
  d.centre_circle_radius_m = metres("centre_circle_radius_m", 0.1, 20.0);
  d.border_strip_m = metres("border_strip_m", 0.0, 10.0);
  // The geometric relations: each failure names the key to change.
  auto relation = [&](bool ok, const char* key, const std::string& what, const std::string& fix) {
    if (!ok) c.fail(root[key], key, what, fix);
  };
  relation(d.goal_width_m < d.goal_area_width_m, "goal_width_m", "not narrower than the goal area",
           "make goal_width_m smaller than goal_area_width_m");
  relation(d.goal_area_width_m < d.width_m, "goal_area_width_m", "not narrower than the field",
           "make goal_area_width_m smaller than width_m");
  relation(d.penalty_mark_distance_m < 0.5 * d.length_m, "penalty_mark_distance_m",
           "beyond the centre line", "make it smaller than half of length_m");
  relation(d.centre_circle_radius_m < 0.5 * d.width_m, "centre_circle_radius_m",
           "wider than the field", "make it smaller than half of width_m");
  relation(d.goal_area_depth_m + d.centre_circle_radius_m < 0.5 * d.length_m, "goal_area_depth_m",
           "reaches the centre circle",
           "make goal_area_depth_m + centre_circle_radius_m smaller than half of length_m");
  return FieldModel(d);
}

FieldModel load_field_model(const std::string& path) {
  return field_model_from_string(read_config_file(path, kExample), path);
}

}  // namespace capstep::control
