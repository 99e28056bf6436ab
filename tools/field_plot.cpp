#include "tools/field_plot.hpp"

#include <cmath>
#include <numbers>
#include <sstream>

#include "tools/plot.hpp"

namespace capstep::tools {

void write_field_segments_csv(const std::string& path, const control::FieldModel& field) {
  CsvTable t;
  t.header = {"x1_m", "y1_m", "x2_m", "y2_m"};
  t.columns.resize(4);
  auto add = [&](double x1, double y1, double x2, double y2) {
    t.columns[0].push_back(x1);
    t.columns[1].push_back(y1);
    t.columns[2].push_back(x2);
    t.columns[3].push_back(y2);
  };
  for (const control::LineSegment& s : field.lines())
    add(s.a_in_field.x_m, s.a_in_field.y_m, s.b_in_field.x_m, s.b_in_field.y_m);
  const double r = field.dimensions().centre_circle_radius_m;
  constexpr int kChords = 48;
  for (int i = 0; i < kChords; ++i) {
    const double a0 = 2.0 * std::numbers::pi * i / kChords;
    const double a1 = 2.0 * std::numbers::pi * (i + 1) / kChords;
    add(r * std::cos(a0), r * std::sin(a0), r * std::cos(a1), r * std::sin(a1));
  }
  // Goals: the posts joined behind the goal line at the goal's depth.
  const double hl = field.half_length_m(), g = 0.5 * field.dimensions().goal_width_m;
  const double d = field.dimensions().goal_depth_m;
  for (const double sx : {1.0, -1.0}) {
    add(sx * hl, g, sx * (hl + d), g);
    add(sx * (hl + d), g, sx * (hl + d), -g);
    add(sx * (hl + d), -g, sx * hl, -g);
  }
  write_csv(path, t);
}

std::string field_particles_script(const control::FieldModel& field, const std::string& title,
                                   const std::string& field_csv, const std::string& particles_csv,
                                   const control::FieldPose& truth, const std::string& png_path) {
  const double xm = field.half_length_m() + field.dimensions().border_strip_m;
  const double ym = field.half_width_m() + field.dimensions().border_strip_m;
  std::ostringstream s;
  s << "set terminal pngcairo size 1000,720 enhanced font 'sans,10'\n"
    << "set output '" << png_path << "'\n"
    << "set datafile separator ','\n"
    << "set title '" << title << "' noenhanced\n"
    << "set size ratio -1\nunset key\n"
    << "set xrange [" << -xm << ":" << xm << "]\nset yrange [" << -ym << ":" << ym << "]\n"
    << "set xlabel 'x (m), towards the opponent goal'\nset ylabel 'y (m)'\n"
    << "set object 1 rectangle from " << -xm << "," << -ym << " to " << xm << "," << ym
    << " behind fillcolor rgb '#2e7d32' fillstyle solid noborder\n"
    << "set arrow 1 from " << truth.x_m << "," << truth.y_m << " rto "
    << 0.6 * std::cos(truth.theta_rad) << "," << 0.6 * std::sin(truth.theta_rad)
    << " lw 4 lc rgb '#1565c0' front\n"
    << "plot '" << field_csv << "' skip 1 using 1:2:($3-$1):($4-$2) with vectors nohead lw 3 "
    << "lc rgb 'white', \\\n     '" << particles_csv
    << "' skip 1 using 1:2:(0.25*cos($3)):(0.25*sin($3)) with vectors head size 0.06,20 "
    << "lc rgb '#d32f2f'\n";
  return s.str();
}

}  // namespace capstep::tools
