// `capstep localize`: the localization experiment. (a) The paper's Figure 2: the robot in a field
// corner, the particle distribution without and with the compass (two PNGs and their CSVs);
// (b) trials from random poses and kidnapped robots, 30 s of walking each, for sampled and
// maximum-likelihood association with and without the compass: the fraction ending on the
// correct half within the tolerances, the time to converge, the error over time; summary.json.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "control/localization/localization_config.hpp"
#include "control/world/field_loader.hpp"
#include "sim/field/corner_scene.hpp"
#include "sim/field/localization_campaign.hpp"
#include "sim/field/perception_config.hpp"
#include "tools/cli_checks.hpp"
#include "tools/command_registry.hpp"
#include "tools/data_files.hpp"
#include "tools/field_plot.hpp"
#include "tools/plot.hpp"

namespace {

namespace fs = std::filesystem;
using namespace capstep;

constexpr double kRadToDeg = 180.0 / std::numbers::pi;

struct LocalizeArgs {
  std::string field = tools::data_file("config/field.yaml");
  std::string localization = tools::data_file("config/localization.yaml");
  std::string perception = tools::data_file("config/perception.yaml");
  int trials = 200;
  int kidnapped = 100;
  double duration_s = 30.0;
  double kidnap_at_s = 15.0;
  double tolerance_m = 0.3;
  double tolerance_deg = 10.0;
  long long seed = 1;
  int scene_runs = 40;
  int jobs = 0;
  std::string out = "localize-results";
  bool png = true;
};

struct SceneFigure {
  bool compass = false;
  sim::CornerSceneResult result;
};

SceneFigure corner_figure(const control::FieldModel& field, const control::LocalizationConfig& lc,
                          const sim::PerceptionConfig& pc, bool compass, std::uint64_t seed,
                          const LocalizeArgs& a, const fs::path& out) {
  SceneFigure f{compass, sim::run_corner_scene(field, lc, pc, compass, seed)};
  const std::string stem = compass ? "figure2_with_compass" : "figure2_without_compass";
  tools::CsvTable t;
  t.header = {"x_m", "y_m", "theta_rad", "weight"};
  t.columns.resize(4);
  for (const control::Particle& p : f.result.particles) {
    t.columns[0].push_back(p.pose.x_m);
    t.columns[1].push_back(p.pose.y_m);
    t.columns[2].push_back(p.pose.theta_rad);
    t.columns[3].push_back(std::exp(p.log_w));
  }
  const std::string csv = (out / (stem + ".csv")).string();
  tools::write_csv(csv, t);
  if (a.png) {
    char title[160];
    std::snprintf(title, sizeof title, "Field corner scene, %s compass: %u mode(s), main %.0f %%",
                  compass ? "with" : "without", f.result.estimate.modes,
                  100.0 * f.result.estimate.confidence);
    tools::render_script(
        tools::field_particles_script(field, title, (out / "field.csv").string(), csv,
                                      sim::kCornerScenePose, (out / (stem + ".png")).string()),
        (out / (stem + ".png")).string());
  }
  std::printf("figure 2, %-15s %u mode(s);",
              compass ? "with compass:" : "without compass:", f.result.estimate.modes);
  for (std::uint32_t k = 0; k < f.result.estimate.modes && k < 4; ++k) {
    const control::FieldPose& m = f.result.estimate.mode_poses[k];
    std::printf(" (%.2f, %.2f, %.0f deg) %.0f %%", m.x_m, m.y_m, m.theta_rad * kRadToDeg,
                100.0 * f.result.estimate.mode_weights[k]);
  }
  std::printf("\n");
  return f;
}

void write_over_time(const fs::path& out, const std::string& stem,
                     const std::vector<sim::VariantResults>& results, bool kidnapped, bool png,
                     double kidnap_at_s) {
  tools::CsvTable t;
  t.header = {"t_s"};
  const auto& first = kidnapped ? results[0].kidnapped : results[0].random_start;
  t.columns.push_back(first.t_s);
  for (const auto& r : results) {
    const auto& s = kidnapped ? r.kidnapped : r.random_start;
    const std::string n = r.variant.name();
    t.header.insert(t.header.end(), {n + "_correct", n + "_mirrored", n + "_median_error_m"});
    t.columns.push_back(s.correct_over_time);
    t.columns.push_back(s.mirrored_over_time);
    t.columns.push_back(s.median_error_over_time_m);
  }
  const std::string csv = (out / (stem + ".csv")).string();
  tools::write_csv(csv, t);
  if (!png) return;
  const std::string when = kidnapped
                               ? ", kidnapped at " + std::to_string(kidnap_at_s).substr(0, 4) + " s"
                               : ", from random poses";
  tools::PlotSpec fraction{
      "Trials on the true pose (solid) and on the mirrored pose (dashed)" + when,
      "t (s)",
      "fraction of trials",
      false,
      "",
      "[0:1]",
      1000,
      600,
      {}};
  tools::PlotSpec error{
      "Median position error" + when, "t (s)", "error (m)", true, "", "", 1000, 600, {}};
  for (std::size_t i = 0; i < results.size(); ++i) {
    const std::string n = results[i].variant.name();
    const int c = 2 + 3 * static_cast<int>(i);
    const std::string colour = " lc " + std::to_string(i + 1);
    fraction.series.push_back({csv, 1, c, n, "lines lw 2" + colour});
    fraction.series.push_back({csv, 1, c + 1, n + " mirrored", "lines dt 2" + colour});
    error.series.push_back({csv, 1, c + 2, n, "lines lw 2" + colour});
  }
  tools::render_png(fraction, (out / (stem + "_fraction.png")).string());
  tools::render_png(error, (out / (stem + "_error.png")).string());
}

void json_set(std::FILE* f, const sim::TrialSetSummary& s, const char* indent) {
  std::fprintf(
      f,
      "{\n%s  \"trials\": %d,\n%s  \"correct_fraction\": %.4f,\n%s  \"mirrored_fraction\": "
      "%.4f,\n%s  \"median_convergence_s\": %.2f,\n%s  \"mean_convergence_s\": %.2f,\n%s  "
      "\"p90_convergence_s\": %.2f,\n%s  \"median_final_error_m\": %.3f\n%s}",
      indent, s.trials, indent, s.correct_fraction, indent, s.mirrored_fraction, indent,
      s.median_convergence_s, indent, s.mean_convergence_s, indent, s.p90_convergence_s, indent,
      s.median_final_error_m, indent);
}

void write_summary(const fs::path& path, const std::vector<sim::VariantResults>& results,
                   const std::vector<SceneFigure>& figures, const sim::CornerSceneStats& scenes,
                   const LocalizeArgs& a) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) throw std::runtime_error(path.string() + ": cannot write; check the folder");
  std::fprintf(f,
               "{\n  \"trials\": %d,\n  \"kidnapped_trials\": %d,\n  \"duration_s\": %.1f,\n  "
               "\"kidnap_at_s\": %.1f,\n  \"tolerance_m\": %.3f,\n  \"tolerance_deg\": %.1f,\n  "
               "\"seed\": %lld",
               a.trials, a.kidnapped, a.duration_s, a.kidnap_at_s, a.tolerance_m, a.tolerance_deg,
               a.seed);
  for (const bool compass : {true, false}) {
    std::fprintf(f, ",\n  \"%s\": {", compass ? "with_compass" : "without_compass");
    const char* sep = "";
    for (const auto& r : results) {
      if (r.variant.compass != compass) continue;
      std::fprintf(f, "%s\n    \"%s\": {\n      \"random_start\": ", sep,
                   control::association_name(r.variant.association));
      json_set(f, r.random_start, "      ");
      std::fprintf(f, ",\n      \"kidnapped\": ");
      json_set(f, r.kidnapped, "      ");
      std::fprintf(f, "\n    }");
      sep = ",";
    }
    for (const SceneFigure& s : figures)
      if (s.compass == compass)
        std::fprintf(f, "%s\n    \"figure2_modes\": %u,\n    \"figure2_main_mode_weight\": %.3f",
                     sep, s.result.estimate.modes, s.result.estimate.confidence);
    if (compass)
      std::fprintf(f, ",\n    \"corner_scene_runs\": %d,\n    \"corner_scene_one_true_mode\": %d",
                   scenes.runs, scenes.one_true_mode_with);
    else
      std::fprintf(f,
                   ",\n    \"corner_scene_runs\": %d,\n    \"corner_scene_two_modes\": %d,\n    "
                   "\"corner_scene_mirror_heavier\": %d",
                   scenes.runs, scenes.two_modes_without, scenes.mirror_heavier_without);
    std::fprintf(f, "\n  }");
  }
  std::fprintf(f, "\n}\n");
  std::fclose(f);
}

void print_table(const std::vector<sim::VariantResults>& results) {
  std::printf("\n%-32s %-14s %8s %9s %9s %10s %10s\n", "variant", "trials", "correct", "mirrored",
              "other", "median t_c", "p90 t_c");
  for (const auto& r : results) {
    for (const bool kidnapped : {false, true}) {
      const auto& s = kidnapped ? r.kidnapped : r.random_start;
      if (s.trials == 0) continue;
      char t[32];
      std::snprintf(t, sizeof t, "%d %s", s.trials, kidnapped ? "kidnapped" : "random");
      std::printf("%-32s %-14s %7.1f%% %8.1f%% %8.1f%% %8.1f s %8.1f s\n", r.variant.name().c_str(),
                  t, 100.0 * s.correct_fraction, 100.0 * s.mirrored_fraction,
                  100.0 * (1.0 - s.correct_fraction - s.mirrored_fraction), s.median_convergence_s,
                  s.p90_convergence_s);
    }
  }
  std::printf(
      "correct/mirrored: within the tolerances of the true/mirrored pose at the end; "
      "t_c: time from the start (or the kidnap) after which the estimate stays correct\n");
}

void run_localize(const LocalizeArgs& a) {
  const control::FieldModel field = control::load_field_model(a.field);
  const control::LocalizationConfig lc = control::load_localization_config(a.localization);
  const sim::PerceptionConfig pc = sim::load_perception_config(a.perception);
  const fs::path out(a.out);
  fs::create_directories(out);
  tools::write_field_segments_csv((out / "field.csv").string(), field);

  // The corner scene over many seeds; the figures show the first run with both hypotheses.
  const sim::CornerSceneStats scenes =
      sim::run_corner_scenes(field, lc, pc, static_cast<std::uint64_t>(a.seed), a.scene_runs);
  std::printf(
      "corner scene, %d runs of 1 s standing: without compass two modes in %d (the "
      "mirrored half heavier in %d); with compass one mode at the true pose in %d\n",
      scenes.runs, scenes.two_modes_without, scenes.mirror_heavier_without,
      scenes.one_true_mode_with);
  const std::uint64_t figure_seed = scenes.first_two_mode_seed != 0
                                        ? scenes.first_two_mode_seed
                                        : static_cast<std::uint64_t>(a.seed);
  std::vector<SceneFigure> figures;
  for (const bool compass : {false, true})
    figures.push_back(corner_figure(field, lc, pc, compass, figure_seed, a, out));

  sim::CampaignSpec spec;
  spec.trials = a.trials;
  spec.kidnapped_trials = a.kidnapped;
  spec.base.duration_s = a.duration_s;
  spec.base.kidnap_at_s = a.kidnap_at_s;
  spec.base.position_tolerance_m = a.tolerance_m;
  spec.base.heading_tolerance_rad = a.tolerance_deg / kRadToDeg;
  spec.seed = static_cast<std::uint64_t>(a.seed);
  spec.jobs = a.jobs;
  std::printf(
      "localization trials: %d from random poses + %d kidnapped at %.1f s, %.0f s each, "
      "%d particles, 4 variants\n",
      a.trials, a.kidnapped, a.kidnap_at_s, a.duration_s, lc.particles);
  std::fflush(stdout);
  const auto start = std::chrono::steady_clock::now();
  double printed_s = -1.0;
  auto progress = [&](std::size_t done, std::size_t total) {
    const double s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (done < total && s - printed_s < 1.0) return;  // once a second is enough to watch
    printed_s = s;
    const double eta =
        done > 0 ? s * static_cast<double>(total - done) / static_cast<double>(done) : 0.0;
    std::fprintf(stderr, "\r  %zu/%zu trials, %.0f s elapsed, ETA %.0f s   ", done, total, s, eta);
    if (done == total) std::fprintf(stderr, "\n");
  };
  const auto results = sim::run_localization_campaign(
      field, lc, pc, sim::all_localization_variants(), spec, progress);
  write_over_time(out, "error_over_time", results, false, a.png, a.kidnap_at_s);
  if (a.kidnapped > 0)
    write_over_time(out, "kidnapped_over_time", results, true, a.png, a.kidnap_at_s);
  write_summary(out / "summary.json", results, figures, scenes, a);
  print_table(results);
  std::printf("\nfigures, CSVs and summary.json in %s\n", out.c_str());
}

const tools::CommandRegistration kLocalize{[](CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "localize", "Particle-filter localization with and without the compass: Figure 2, trials");
  auto a = std::make_shared<LocalizeArgs>();
  cmd->add_option("--trials", a->trials, "Trials from random poses per variant")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  cmd->add_option("--kidnapped", a->kidnapped, "Kidnapped trials per variant")
      ->check(CLI::Range(0, 100000))
      ->capture_default_str();
  cmd->add_option("--duration", a->duration_s, "Walking per trial (s)")
      ->check(tools::finite_in(1.0, 3600.0, "s"))
      ->capture_default_str();
  cmd->add_option("--kidnap-at", a->kidnap_at_s, "When the kidnapped robots are moved (s)")
      ->check(tools::finite_in(0.0, 3600.0, "s"))
      ->capture_default_str();
  cmd->add_option("--tolerance", a->tolerance_m, "Position tolerance of a correct pose (m)")
      ->check(tools::finite_in(0.01, 10.0, "m"))
      ->capture_default_str();
  cmd->add_option("--tolerance-deg", a->tolerance_deg, "Heading tolerance of a correct pose (deg)")
      ->check(tools::finite_in(0.1, 180.0, "deg"))
      ->capture_default_str();
  cmd->add_option("--seed", a->seed, "Campaign seed")
      ->check(CLI::Range(0LL, 1LL << 62))
      ->capture_default_str();
  cmd->add_option("--scene-runs", a->scene_runs, "Seeds of the Figure 2 corner scene")
      ->check(CLI::Range(1, 10000))
      ->capture_default_str();
  cmd->add_option("--jobs,-j", a->jobs, "Worker threads (0: one per core)")
      ->check(CLI::Range(0, 256))
      ->capture_default_str();
  cmd->add_option("--out,-o", a->out, "Output folder")->capture_default_str();
  cmd->add_option("--field", a->field, "Field config")->capture_default_str();
  cmd->add_option("--localization-config", a->localization, "Localization config")
      ->capture_default_str();
  cmd->add_option("--perception-config", a->perception, "Simulated perception config")
      ->capture_default_str();
  cmd->add_flag("!--no-png", a->png, "Skip rendering the PNG plots");
  cmd->callback([a] {
    if (a->kidnapped > 0 && a->kidnap_at_s >= a->duration_s)
      throw CLI::ValidationError("--kidnap-at", "must be before the end of --duration");
    run_localize(*a);
  });
}};

}  // namespace
