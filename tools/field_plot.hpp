#pragma once
/// Drawings on the soccer field for `capstep localize`: the field's lines (CSV of segments) and a
/// gnuplot script that draws them with particles (as short arrows along their headings) and the
/// true pose on top.
#include <string>

#include "control/world/field_model.hpp"
#include "control/world/field_observations.hpp"

namespace capstep::tools {

/// Writes the field's lines, the centre circle (as chords) and the goals as segments x1,y1,x2,y2.
void write_field_segments_csv(const std::string& path, const control::FieldModel& field);

/// The gnuplot script: field from `field_csv`, particles from `particles_csv` (x_m, y_m,
/// theta_rad, weight, with a header row), the true pose as a blue arrow, into `png_path`.
std::string field_particles_script(const control::FieldModel& field, const std::string& title,
                                   const std::string& field_csv, const std::string& particles_csv,
                                   const control::FieldPose& truth, const std::string& png_path);

}  // namespace capstep::tools
