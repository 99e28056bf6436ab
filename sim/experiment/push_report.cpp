#include "sim/experiment/push_report.hpp"

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

namespace capstep::sim {
namespace {

namespace fs = std::filesystem;

struct Out {
  fs::path path;
  std::ofstream stream;
  explicit Out(fs::path p) : path(std::move(p)), stream(path, std::ios::trunc) {
    if (!stream) throw std::runtime_error(path.string() + ": cannot open for writing");
    stream.precision(9);
  }
  ~Out() = default;
  void close(std::vector<fs::path>& files) {
    stream.close();
    if (!stream) throw std::runtime_error(path.string() + ": write failed");
    files.push_back(path);
  }
};

std::string num(double v) {
  if (!std::isfinite(v)) return "NaN";
  std::ostringstream s;
  s.precision(9);
  s << v;
  return s.str();
}
std::string json_num(double v) { return std::isfinite(v) ? num(v) : "null"; }

const char* kColours[] = {"#7f7f7f", "#1f77b4", "#ff7f0e", "#2ca02c"};

std::string gnuplot_header(const std::string& png, const std::string& title, int w = 900,
                           int h = 600) {
  std::ostringstream s;
  s << "set terminal pngcairo noenhanced size " << w << "," << h << " font 'sans,11'\n"
    << "set output '" << png << "'\n"
    << "set datafile separator ','\n"
    << "set datafile missing 'NaN'\n"
    << "set title '" << title << "'\n"
    << "set grid\n";
  return s.str();
}

/// Boundary segments between cells with counts >= level and cells below it.
void write_contour(std::ostream& out, const PhaseGrid& g, int level) {
  const double dy = (g.y_max_m - g.y_min_m) / g.ny,
               dv = (g.ydot_max_m_s - g.ydot_min_m_s) / g.nydot;
  auto in = [&](int iy, int iv) {
    return iy >= 0 && iy < g.ny && iv >= 0 && iv < g.nydot && g.counts[iv * g.ny + iy] >= level;
  };
  out << "y_m,ydot_m_s\n";
  for (int iv = 0; iv <= g.nydot; ++iv)
    for (int iy = 0; iy <= g.ny; ++iy) {
      const double x0 = g.y_min_m + iy * dy, v0 = g.ydot_min_m_s + iv * dv;
      if (in(iy, iv) != in(iy - 1, iv) && iv < g.nydot)  // vertical edge at x0
        out << x0 << ',' << v0 << '\n' << x0 << ',' << v0 + dv << "\n\n";
      if (in(iy, iv) != in(iy, iv - 1) && iy < g.ny)  // horizontal edge at v0
        out << x0 << ',' << v0 << '\n' << x0 + dy << ',' << v0 << "\n\n";
    }
}

// The step spans and readings of step_efficiency.csv, in its column order.
constexpr const char* kSpans[] = {"capture", "next_step", "two_steps"};
constexpr const char* kReadings[] = {"ratio_of_means", "ratio_of_medians", "median_of_ratios"};
std::array<const EfficiencyReading*, 3> readings(const StepEfficiency& e) {
  return {&e.ratio_of_means, &e.ratio_of_medians, &e.median_of_ratios};
}

/// {"headline": ..., "pushes": N, "ratio_of_means": {"value": v, "ci_lo": lo, "ci_hi": hi}, ...}
std::string json_readings(const StepEfficiency& e) {
  std::ostringstream s;
  s << "{\"headline\": \"" << kHeadlineEfficiencyReading << "\", \"pushes\": " << e.pushes;
  const auto rs = readings(e);
  for (std::size_t k = 0; k < rs.size(); ++k)
    s << ", \"" << kReadings[k] << "\": {\"value\": " << json_num(rs[k]->value)
      << ", \"ci_lo\": " << json_num(rs[k]->ci_lo) << ", \"ci_hi\": " << json_num(rs[k]->ci_hi)
      << '}';
  s << '}';
  return s.str();
}

}  // namespace

const std::vector<std::string>& canonical_controllers() {
  static const std::vector<std::string> names{"open_loop", "timing", "timing_step",
                                              "timing_step_learning"};
  return names;
}

std::string run_gnuplot(const fs::path& script) {
  if (std::system("command -v gnuplot >/dev/null 2>&1") != 0)
    return "gnuplot not found: install gnuplot-nox (scripts/install-deps.sh) for PNG plots";
  const std::string cmd = "cd '" + script.parent_path().string() + "' && gnuplot '" +
                          script.filename().string() + "' 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return "cannot start gnuplot";
  std::string output;
  char buf[256];
  while (std::fgets(buf, sizeof buf, p)) output += buf;
  const int rc = pclose(p);
  if (rc != 0) return "gnuplot failed on " + script.string() + ": " + output;
  return {};
}

PushReportResult write_push_report(const fs::path& dir, const std::vector<PushRecord>& records,
                                   const PushReportOptions& o) {
  fs::create_directories(dir);
  PushReportResult result;
  std::vector<fs::path> scripts;
  std::vector<std::string> present;
  std::map<std::string, std::vector<PushRecord>> by;
  for (const auto& c : canonical_controllers()) {
    auto sel = select_controller(records, c);
    if (!sel.empty()) {
      present.push_back(c);
      by[c] = std::move(sel);
    }
  }
  auto colour = [&](const std::string& c) {
    for (std::size_t i = 0; i < canonical_controllers().size(); ++i)
      if (canonical_controllers()[i] == c) return kColours[i];
    return kColours[0];
  };

  // 1. Fall probability.
  {
    Out csv(dir / "fall_probability.csv");
    csv.stream << "impulse_lo_n_s,impulse_hi_n_s,impulse_mid_n_s";
    for (const auto& c : present)
      csv.stream << ',' << c << "_pushes," << c << "_falls," << c << "_p," << c << "_ci_lo," << c
                 << "_ci_hi";
    csv.stream << '\n';
    std::vector<std::vector<FallBin>> curves;
    for (const auto& c : present)
      curves.push_back(fall_probability(by[c], o.bin_n_s, o.max_impulse_n_s));
    const std::size_t bins = curves.empty() ? 0 : curves[0].size();
    for (std::size_t b = 0; b < bins; ++b) {
      csv.stream << curves[0][b].impulse_lo_n_s << ',' << curves[0][b].impulse_hi_n_s << ','
                 << 0.5 * (curves[0][b].impulse_lo_n_s + curves[0][b].impulse_hi_n_s);
      for (const auto& cv : curves)
        csv.stream << ',' << cv[b].pushes << ',' << cv[b].falls << ',' << num(cv[b].probability)
                   << ',' << num(cv[b].ci_lo) << ',' << num(cv[b].ci_hi);
      csv.stream << '\n';
    }
    csv.close(result.files);
    Out gp(dir / "fall_probability.gp");
    gp.stream << gnuplot_header("fall_probability.png", "Probability to fall vs impulse magnitude")
              << "set xlabel '|impulse| (N s)'\nset ylabel 'probability to fall'\n"
              << "set yrange [0:1.05]\nset key top left\nplot ";
    for (std::size_t i = 0; i < present.size(); ++i) {
      const int col = 4 + 5 * static_cast<int>(i);
      const double shift = (static_cast<double>(i) - 1.5) * 0.05;
      gp.stream << (i ? ", \\\n     " : "") << "'fall_probability.csv' skip 1 using ($3+" << shift
                << "):" << col + 2 << ':' << col + 3 << ':' << col + 4
                << " with yerrorlines lw 2 lc rgb '" << colour(present[i]) << "' title '"
                << present[i] << "'";
    }
    // The logistic fits (summary.json fall_impulse_*), dashed.
    for (std::size_t i = 0; i < present.size(); ++i) {
      const FallFit f = fit_fall_probability(by[present[i]], 1, 0);  // the curve, no interval
      if (!f.ok) continue;
      gp.stream << ", \\\n     1/(1+exp(-(" << f.a << "+" << f.b
                << "*x))) with lines dt 2 lw 1 lc rgb '" << colour(present[i]) << "' notitle";
    }
    gp.stream << '\n';
    gp.close(result.files);
    scripts.push_back(gp.path);
  }

  // 2. Heat maps.
  for (const auto& c : present) {
    PhaseGrid grid;
    accumulate_fall_heat_map(by[c], grid);
    const double dy = (grid.y_max_m - grid.y_min_m) / grid.ny;
    const double dv = (grid.ydot_max_m_s - grid.ydot_min_m_s) / grid.nydot;
    Out csv(dir / ("heatmap_" + c + ".csv"));
    csv.stream << "y_m,ydot_m_s,falling_trajectories\n";
    for (int iv = 0; iv < grid.nydot; ++iv) {
      for (int iy = 0; iy < grid.ny; ++iy)
        csv.stream << grid.y_min_m + (iy + 0.5) * dy << ',' << grid.ydot_min_m_s + (iv + 0.5) * dv
                   << ',' << grid.counts[iv * grid.ny + iy] << '\n';
      csv.stream << '\n';
    }
    csv.close(result.files);
    Out contour(dir / ("heatmap_" + c + "_contour10.csv"));
    write_contour(contour.stream, grid, 10);
    contour.close(result.files);
    Out gp(dir / ("heatmap_" + c + ".gp"));
    gp.stream << gnuplot_header("heatmap_" + c + ".png", "Falls in the lateral phase plane: " + c,
                                800, 700)
              << "set xlabel 'y (m, mirrored to right support)'\nset ylabel 'ydot (m/s)'\n"
              << "set xrange [" << grid.y_min_m << ':' << grid.y_max_m << "]\n"
              << "set yrange [" << grid.ydot_min_m_s << ':' << grid.ydot_max_m_s << "]\n"
              << "set palette defined (0 'white', 1 '#fdd49e', 4 '#fc8d59', 10 '#b30000')\n"
              << "set cblabel 'falling trajectories through the cell'\n"
              << "omega = " << o.omega_1_s << "\n"
              << "plot 'heatmap_" << c << ".csv' skip 1 using 1:2:3 with image notitle, \\\n"
              << "     'heatmap_" << c << "_contour10.csv' skip 1 using 1:2 with lines lc rgb "
              << "'black' lw 1 title 'visited >= 10', \\\n"
              << "     omega*x with lines dt 2 lc rgb '#1f77b4' lw 2 title 'zero energy', \\\n"
              << "     -omega*x with lines dt 2 lc rgb '#1f77b4' lw 2 notitle\n";
    gp.close(result.files);
    scripts.push_back(gp.path);
  }

  // 3a. Energy synchronised at the impact. Late samples come only from the longest windows, so
  // each controller's curve is drawn only where enough of its pushes still contribute
  // (energy_after_impact_min_pushes); below that its statistics are NaN, which gnuplot skips.
  {
    std::size_t samples = 0;
    double dt = 0.01;
    for (const auto& r : records) {
      samples = std::max(samples, r.excess_energy_series.size());
      dt = r.energy_dt_s;
    }
    Out csv(dir / "energy_after_impact.csv");
    csv.stream << "t_s";
    for (const auto& c : present)
      csv.stream << ',' << c << "_pushes," << c << "_min_pushes," << c << "_mean," << c << "_q1,"
                 << c << "_median," << c << "_q3";
    csv.stream << '\n';
    std::vector<std::vector<Distribution>> series;
    std::vector<int> min_pushes;
    for (const auto& c : present) {
      min_pushes.push_back(energy_after_impact_min_pushes(by[c]));
      series.push_back(energy_after_impact(by[c], samples, min_pushes.back()));
    }
    for (std::size_t i = 0; i < samples; ++i) {
      csv.stream << num(static_cast<double>(i) * dt);
      for (std::size_t k = 0; k < series.size(); ++k) {
        const Distribution& d = series[k][i];
        csv.stream << ',' << d.n << ',' << min_pushes[k] << ',' << num(d.mean) << ',' << num(d.q1)
                   << ',' << num(d.median) << ',' << num(d.q3);
      }
      csv.stream << '\n';
    }
    csv.close(result.files);
    Out gp(dir / "energy_after_impact.gp");
    gp.stream << gnuplot_header("energy_after_impact.png",
                                "Excess lateral orbital energy after the push (no falls; drawn "
                                "where >= max(" +
                                    std::to_string(kEnergyMinPushes) + ", " +
                                    std::to_string(static_cast<int>(100 * kEnergyMinFraction)) +
                                    " % of the pushes) contribute)")
              << "set xlabel 'time after impact (s)'\nset ylabel '|E - E_nom| (J/kg), median'\n"
              << "set key top right\n";
    bool drawn = false;
    for (const auto& sr : series)
      for (const auto& d : sr) drawn = drawn || std::isfinite(d.median);
    // gnuplot refuses to autoscale a plot without a point.
    if (!drawn)
      gp.stream << "set xrange [0:" << num(samples > 1 ? (samples - 1) * dt : 1.0)
                << "]\nset yrange [0:1]\nset label 1 'no time sample has enough pushes' at graph "
                   "0.5, 0.5 center\n";
    gp.stream << "plot ";
    for (std::size_t i = 0; i < present.size(); ++i)
      gp.stream << (i ? ", \\\n     " : "")
                << "'energy_after_impact.csv' skip 1 using 1:" << 2 + 6 * static_cast<int>(i) + 4
                << " with lines lw 2 lc rgb '" << colour(present[i]) << "' title '" << present[i]
                << ", drawn where >= " << min_pushes[i] << " pushes contribute'";
    if (present.empty()) gp.stream << "NaN notitle";
    gp.stream << '\n';
    gp.close(result.files);
    scripts.push_back(gp.path);
  }

  // 3b. Energy per step after the push (the open loop cannot be synchronised per step).
  std::vector<std::string> feedback;
  for (const auto& c : present)
    if (c != "open_loop") feedback.push_back(c);
  {
    Out csv(dir / "energy_per_step.csv");
    csv.stream << "controller,step,n,min,q1,median,q3,max,mean\n";
    for (const auto& c : feedback) {
      const auto d = energy_per_step(by[c], o.steps_after_push + 2);
      for (std::size_t s = kPushedStep; s < d.size(); ++s)
        csv.stream << c << ',' << static_cast<int>(s) - 1 << ',' << d[s].n << ',' << num(d[s].min)
                   << ',' << num(d[s].q1) << ',' << num(d[s].median) << ',' << num(d[s].q3) << ','
                   << num(d[s].max) << ',' << num(d[s].mean) << '\n';
      csv.stream << "\n\n";
    }
    csv.close(result.files);
    Out gp(dir / "energy_per_step.gp");
    gp.stream << gnuplot_header("energy_per_step.png",
                                "Excess energy per step (0 = pushed step, 1 = capture step)")
              << "set xlabel 'step after the push'\nset ylabel '|E - E_nom| (J/kg)'\n"
              << "set boxwidth 0.2\nset style fill solid 0.4\nset xtics 1\nset xrange [-0.6:"
              << o.steps_after_push - 0.4 << "]\nplot ";
    for (std::size_t i = 0; i < feedback.size(); ++i) {
      const double shift = (static_cast<double>(i) - 1.0) * 0.25;
      gp.stream << (i ? ", \\\n     " : "") << "'energy_per_step.csv' index " << i << " using ($2+"
                << shift << "):5:4:8:7 with candlesticks whiskerbars lc rgb '"
                << colour(feedback[i]) << "' title '" << feedback[i] << "', \\\n"
                << "     '' index " << i << " using ($2+" << shift
                << "):6:6:6:6 with candlesticks lc rgb 'black' notitle";
    }
    if (feedback.empty()) gp.stream << "NaN notitle";
    gp.stream << '\n';
    gp.close(result.files);
    scripts.push_back(gp.path);
  }

  // 4. Step efficiency and learning curve: the capture step, the step after it, and both
  // together, each in the three readings (docs/push_experiment.md, "Excess orbital energy").
  std::map<std::string, ControllerEfficiency> efficiency;
  {
    Out csv(dir / "step_efficiency.csv");
    csv.stream << "controller,index,headline";
    for (const char* span : kSpans) {
      csv.stream << ',' << span << "_pushes";
      for (const char* reading : kReadings)
        csv.stream << ',' << span << '_' << reading << ',' << span << '_' << reading << "_ci_lo,"
                   << span << '_' << reading << "_ci_hi";
    }
    csv.stream << '\n';
    bool finite = false;
    for (std::size_t i = 0; i < present.size(); ++i) {
      const auto& rs = by[present[i]];
      const ControllerEfficiency& eff = efficiency[present[i]] = {
          present[i], step_efficiency(rs, kCaptureStep), step_efficiency(rs, kCaptureStep + 1),
          energy_reduction(rs, kPushedStep, kCaptureStep + 1)};
      result.efficiencies.push_back(eff);
      csv.stream << present[i] << ',' << i << ',' << kHeadlineEfficiencyReading;
      for (const StepEfficiency* e : {&eff.capture, &eff.next_step, &eff.two_steps}) {
        csv.stream << ',' << e->pushes;
        for (const EfficiencyReading* r : readings(*e))
          csv.stream << ',' << num(r->value) << ',' << num(r->ci_lo) << ',' << num(r->ci_hi);
      }
      csv.stream << '\n';
      for (const EfficiencyReading* r : readings(eff.capture))
        finite = finite || std::isfinite(r->value);
    }
    csv.close(result.files);
    // Three bars per controller, the headline solid; columns 5, 8, 11 (+1, +2: the interval).
    Out gp(dir / "step_efficiency.gp");
    gp.stream << gnuplot_header("step_efficiency.png",
                                "Capture-step efficiency 1 - e_1/e_0, three readings (95 % "
                                "bootstrap intervals; headline: ratio of means)")
              << "set ylabel 'step efficiency'\nset boxwidth 0.26\n"
              << "set xrange [-0.6:" << present.size() - 0.4 << "]\n"
              << (finite ? "set yrange [*:1]\n" : "set yrange [-1:1]\n") << "set xtics (";
    for (std::size_t i = 0; i < present.size(); ++i)
      gp.stream << (i ? ", " : "") << "'" << present[i] << "' " << i;
    gp.stream << ")\nset key bottom right\nplot ";
    const char* fills[] = {"fs solid 0.7", "fs solid 0.3", "fs pattern 4"};
    const char* titles[] = {"ratio of means (headline)", "ratio of medians",
                            "median of per-push ratios"};
    for (int k = 0; k < 3; ++k) {
      const double shift = (k - 1) * 0.28;
      const int col = 5 + 3 * k;
      gp.stream << (k ? ", \\\n     " : "") << "'step_efficiency.csv' skip 1 using ($2+" << shift
                << "):" << col << " with boxes " << fills[k] << " lc rgb '#1f77b4' title '"
                << titles[k] << "', \\\n     '' skip 1 using ($2+" << shift << "):" << col << ':'
                << col + 1 << ':' << col + 2 << " with yerrorbars lc rgb 'black' pt 0 notitle";
    }
    gp.stream << '\n';
    gp.close(result.files);
    scripts.push_back(gp.path);
  }
  {
    Out csv(dir / "learning_curve.csv");
    // efficiency, ci_lo, ci_hi: the headline (ratio of means); the other readings after them.
    csv.stream << "controller,first_push,last_push,pushes,efficiency,ci_lo,ci_hi,fall_rate,"
                  "ratio_of_medians,ratio_of_medians_ci_lo,ratio_of_medians_ci_hi,"
                  "median_of_ratios,median_of_ratios_ci_lo,median_of_ratios_ci_hi\n";
    for (const auto& c : present) {
      for (const auto& p : learning_curve(by[c], o.learning_window)) {
        const StepEfficiency& e = p.efficiency;
        csv.stream << c << ',' << p.first_push << ',' << p.last_push << ',' << e.pushes << ','
                   << num(e.ratio_of_means.value) << ',' << num(e.ratio_of_means.ci_lo) << ','
                   << num(e.ratio_of_means.ci_hi) << ',' << num(p.fall_rate);
        for (const EfficiencyReading* r : {&e.ratio_of_medians, &e.median_of_ratios})
          csv.stream << ',' << num(r->value) << ',' << num(r->ci_lo) << ',' << num(r->ci_hi);
        csv.stream << '\n';
      }
      csv.stream << "\n\n";
    }
    csv.close(result.files);
    Out gp(dir / "learning_curve.gp");
    gp.stream << gnuplot_header("learning_curve.png",
                                "Capture-step efficiency over the pushes (ratio of means)")
              << "set xlabel 'push index'\nset ylabel 'step efficiency (window of "
              << o.learning_window << " pushes)'\nset key bottom right\nplot ";
    for (std::size_t i = 0; i < present.size(); ++i)
      gp.stream << (i ? ", \\\n     " : "") << "'learning_curve.csv' index " << i
                << " using (($2+$3)/2):5 with linespoints lw 2 lc rgb '" << colour(present[i])
                << "' title '" << present[i] << "'";
    if (present.empty()) gp.stream << "NaN notitle";
    gp.stream << '\n';
    gp.close(result.files);
    scripts.push_back(gp.path);
  }

  // summary.json
  {
    Out js(dir / "summary.json");
    js.stream << "{\n  \"model\": {\"omega_1_s\": " << json_num(o.omega_1_s)
              << ", \"alpha_m\": " << json_num(o.alpha_m)
              << ", \"delta_m\": " << json_num(o.delta_m) << "},\n  \"controllers\": {";
    for (std::size_t i = 0; i < present.size(); ++i) {
      const auto& rs = by[present[i]];
      int falls = 0, unrecovered = 0;
      double window_sum_s = 0.0;
      for (const auto& r : rs) {
        falls += r.fell ? 1 : 0;
        if (r.fell) continue;
        unrecovered += r.recovered ? 0 : 1;
        window_sum_s += r.window_s;
      }
      const int stood = static_cast<int>(rs.size()) - falls;
      const FallFit fit = fit_fall_probability(rs);
      const auto& e = efficiency[present[i]].capture;
      const auto& next = efficiency[present[i]].next_step;
      const auto& two = efficiency[present[i]].two_steps;
      js.stream << (i ? "," : "") << "\n    \"" << present[i] << "\": {\"pushes\": " << rs.size()
                << ", \"falls\": " << falls
                << ", \"fall_rate\": " << json_num(static_cast<double>(falls) / rs.size())
                << ", \"min_fall_impulse_n_s\": " << json_num(minimal_fall_impulse(rs))
                << ", \"fall_impulse_10_n_s\": " << json_num(fit.impulse_10_n_s)
                << ", \"fall_impulse_10_ci\": [" << json_num(fit.impulse_10_ci_lo) << ", "
                << json_num(fit.impulse_10_ci_hi)
                << "], \"fall_impulse_50_n_s\": " << json_num(fit.impulse_50_n_s)
                << ", \"fall_impulse_50_ci\": [" << json_num(fit.impulse_50_ci_lo) << ", "
                << json_num(fit.impulse_50_ci_hi) << "]"
                << ", \"step_efficiency\": " << json_num(e.mean) << ", \"step_efficiency_ci\": ["
                << json_num(e.ci_lo) << ", " << json_num(e.ci_hi)
                << "], \"step_efficiency_median_per_push\": " << json_num(e.median_per_push)
                << ", \"step_efficiency_pushes\": " << e.pushes
                << ", \"next_step_efficiency\": " << json_num(next.mean)
                << ", \"next_step_efficiency_ci\": [" << json_num(next.ci_lo) << ", "
                << json_num(next.ci_hi) << "], \"two_step_efficiency\": " << json_num(two.mean)
                << ", \"two_step_efficiency_ci\": [" << json_num(two.ci_lo) << ", "
                << json_num(two.ci_hi) << "], \"two_step_efficiency_pushes\": " << two.pushes
                << ",\n      \"capture_step_efficiency\": " << json_readings(e)
                << ",\n      \"next_step_efficiency_readings\": " << json_readings(next)
                << ",\n      \"two_step_efficiency_readings\": " << json_readings(two)
                << ",\n      \"mean_window_s\": "
                << json_num(stood ? window_sum_s / stood : std::nan(""))
                << ", \"unrecovered_windows\": " << unrecovered << "}";
    }
    js.stream << "\n  }\n}\n";
    js.close(result.files);
  }

  result.png_rendered = o.render_png;
  if (!o.render_png) result.png_message = "PNG rendering disabled";
  for (const auto& s : scripts) {
    if (!o.render_png) break;
    const std::string err = run_gnuplot(s);
    if (!err.empty()) {
      result.png_rendered = false;
      result.png_message = err;
      break;
    }
    fs::path png = s;
    png.replace_extension(".png");
    result.files.push_back(png);
  }
  return result;
}

}  // namespace capstep::sim
