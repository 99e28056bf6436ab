// `capstep push`: the paper's push experiment (sim/experiment/); `capstep push merge`: the figures
// of a campaign spread over shards.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "control/balance/balance_config.hpp"
#include "sim/experiment/process_pool.hpp"
#include "sim/experiment/push_campaign.hpp"
#include "sim/experiment/push_job.hpp"
#include "sim/experiment/push_report.hpp"
#include "tools/cli_checks.hpp"
#include "tools/command_registry.hpp"
#include "tools/data_files.hpp"

namespace {

namespace fs = std::filesystem;
using namespace capstep;

struct PushArgs {
  tools::RobotFiles files;
  std::vector<std::string> controllers = sim::canonical_controllers();
  int pushes = 400;
  int runs = 1;
  long long seed = 1;
  int jobs = 0;
  std::string shard = "1/1";
  std::string out = "push-results";
  sim::PushProtocol protocol;
  bool png = true;
  bool serial = false;
};

struct MergeArgs {
  tools::RobotFiles files;
  std::vector<std::string> inputs;
  std::string out = "push-results";
  bool png = true;
};

sim::PushReportOptions report_options(const tools::RobotFiles& files, bool png) {
  const control::BalanceConfig bc = control::load_balance_config(files.balance_config);
  sim::PushReportOptions o;
  o.omega_1_s = bc.controller.omega;
  o.alpha_m = bc.controller.alpha;
  o.delta_m = bc.controller.delta;
  o.render_png = png;
  return o;
}

// "  16.3% (  10.9 ..   21.4)": a reading and its 95 % interval in percent, 26 characters.
std::string reading_cell(const sim::EfficiencyReading& r) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%6.1f%% (%6.1f .. %6.1f)", 100 * r.value, 100 * r.ci_lo,
                100 * r.ci_hi);
  return buf;
}

void print_table(const std::vector<sim::PushRecord>& records, const sim::PushReportResult& result) {
  std::printf("\n%-22s %7s %6s %9s %9s %9s\n", "controller", "pushes", "falls", "min J", "J@10%",
              "J@50%");
  for (const auto& c : sim::canonical_controllers()) {
    const auto rs = sim::select_controller(records, c);
    if (rs.empty()) continue;
    int falls = 0;
    for (const auto& r : rs) falls += r.fell ? 1 : 0;
    const auto fit =
        sim::fit_fall_probability(rs, 1, 0);  // the impulses; intervals in summary.json
    std::printf("%-22s %7zu %6d %7.2f Ns %6.2f Ns %6.2f Ns\n", c.c_str(), rs.size(), falls,
                sim::minimal_fall_impulse(rs), fit.impulse_10_n_s, fit.impulse_50_n_s);
  }
  // The three readings of the capture step's efficiency (docs/push_experiment.md); the capture
  // step and the step after it together in the headline reading.
  std::printf(
      "\nstep efficiency, %% (95 %% bootstrap interval), over the pushes that did not fall"
      "\n%-30s %-80s %s\n%-22s %7s %-26s %-26s %-26s %s\n",
      "", "capture step, 1 - e_1 / e_0", "two steps, 1 - e_2 / e_0", "controller", "stood",
      "ratio of means*", "ratio of medians", "median of ratios", "ratio of means*");
  for (const auto& e : result.efficiencies)
    std::printf("%-22s %7d %-26s %-26s %-26s %s\n", e.controller.c_str(), e.capture.pushes,
                reading_cell(e.capture.ratio_of_means).c_str(),
                reading_cell(e.capture.ratio_of_medians).c_str(),
                reading_cell(e.capture.median_of_ratios).c_str(),
                reading_cell(e.two_steps.ratio_of_means).c_str());
  std::printf("* the headline reading; all readings, and the next step's, in summary.json\n");
}

void report(const fs::path& out, const std::vector<sim::PushRecord>& records,
            const tools::RobotFiles& files, bool png) {
  const auto result = sim::write_push_report(out, records, report_options(files, png));
  print_table(records, result);
  std::printf("\nfigures and summary.json in %s\n", out.c_str());
  if (png && !result.png_rendered)
    std::fprintf(stderr, "warning: %s\n", result.png_message.c_str());
}

std::vector<sim::PushRecord> read_all(const std::vector<fs::path>& roots) {
  std::vector<sim::PushRecord> all;
  for (const auto& dir : sim::find_job_folders(roots)) {
    auto rs = sim::read_push_records(dir);
    all.insert(all.end(), std::make_move_iterator(rs.begin()), std::make_move_iterator(rs.end()));
  }
  return all;
}

void run_push(const PushArgs& a) {
  const sim::Shard shard = sim::parse_shard(a.shard);
  const auto jobs = sim::plan_push_jobs(a.controllers, a.runs, a.pushes,
                                        static_cast<std::uint64_t>(a.seed), shard);
  const fs::path out(a.out);
  fs::create_directories(out / "jobs");
  const sim::PushJobFiles files{a.files.urdf, a.files.robot_config, a.files.sim_config,
                                a.files.balance_config, a.files.actuation_config};
  // Fail early, in this process, on a broken config.
  report_options(a.files, false);

  std::vector<sim::PoolJob> pool;
  for (const auto& spec : jobs) {
    pool.push_back({spec.name(), static_cast<std::uint64_t>(spec.pushes),
                    [spec, files, protocol = a.protocol, out](const auto& progress) {
                      sim::PushJobStats stats;
                      const auto records =
                          sim::run_push_job(spec, files, protocol, progress, &stats);
                      sim::write_push_records(out / "jobs" / spec.name(), records);
                      return 0;
                    }});
  }
  std::printf("push experiment: %zu job(s) x %d pushes, shard %d/%d, seed %lld, %d worker(s)\n",
              jobs.size(), a.pushes, shard.index + 1, shard.count, a.seed,
              a.serial ? 1 : (a.jobs > 0 ? a.jobs : -1));
  const auto results = sim::run_process_pool(pool, a.serial ? 1 : a.jobs, true, false);
  int failed = 0;
  for (const auto& r : results) {
    std::printf("  %-28s %s in %.1f s\n", r.name.c_str(), r.exit_status == 0 ? "done" : "FAILED",
                r.seconds);
    if (r.exit_status != 0) ++failed;
  }
  if (failed) {
    std::fprintf(stderr, "capstep push: %d job(s) failed; their folders were not written\n",
                 failed);
    throw tools::ExitCode{1};
  }
  if (shard.count > 1) {
    std::printf(
        "shard %d/%d written to %s/jobs; after all shards: capstep push merge <dirs> --out "
        "<dir>\n",
        shard.index + 1, shard.count, out.c_str());
    return;
  }
  report(out, read_all({out / "jobs"}), a.files, a.png);
}


const tools::CommandRegistration kPush{[](CLI::App& app) {
  auto* cmd = app.add_subcommand("push",
                                 "The paper's push experiment: four controllers, random "
                                 "lateral pushes, fall curves, heat maps, step efficiency");
  auto a = std::make_shared<PushArgs>();
  cmd->add_option("--pushes", a->pushes, "Pushes per controller and run")
      ->check(CLI::Range(1, 1000000))
      ->capture_default_str();
  cmd->add_option("--controllers", a->controllers, "Controllers to run")
      ->delimiter(',')
      ->check(CLI::IsMember(sim::canonical_controllers()))
      ->capture_default_str();
  cmd->add_option("--runs", a->runs, "Repetitions with different seeds")
      ->check(CLI::Range(1, 10000))
      ->capture_default_str();
  cmd->add_option("--seed", a->seed, "Campaign seed (each job's seed derives from it)")
      ->check(CLI::Range(0LL, 1LL << 62))
      ->capture_default_str();
  cmd->add_option("--jobs,-j", a->jobs, "Worker processes (0: one per core)")
      ->check(CLI::Range(0, 256))
      ->capture_default_str();
  cmd->add_option("--shard", a->shard, "Run only shard i of N (e.g. 2/4); merge later")
      ->capture_default_str();
  cmd->add_option("--out,-o", a->out, "Output folder")->capture_default_str();
  cmd->add_option("--max-impulse", a->protocol.max_impulse_n_s, "Largest |J| (N s)")
      ->check(tools::finite_in(0.0, 100.0, "N s"))
      ->capture_default_str();
  cmd->add_option("--recovery", a->protocol.recovery_s, "Shortest recovery window after a push (s)")
      ->check(tools::finite_in(0.5, 60.0, "s"))
      ->capture_default_str();
  cmd->add_option("--max-window", a->protocol.max_window_s,
                  "Longest wait for the robot to recover before the next push (s)")
      ->check(tools::finite_in(0.5, 600.0, "s"))
      ->capture_default_str();
  cmd->add_option("--settle", a->protocol.settle_s,
                  "Stepping before the first push after a "
                  "reset (s)")
      ->check(tools::finite_in(0.5, 60.0, "s"))
      ->capture_default_str();
  cmd->add_flag("--serial", a->serial, "One worker process (same results, for comparison)");
  cmd->add_flag("!--no-png", a->png, "Skip rendering the PNG plots");
  tools::add_robot_file_options(cmd, a->files);
  cmd->callback([a] { run_push(*a); });

  auto* merge = cmd->add_subcommand("merge", "Merge shard folders and write the figures");
  auto m = std::make_shared<MergeArgs>();
  merge->add_option("inputs", m->inputs, "Shard output folders")
      ->required()
      ->check(CLI::ExistingDirectory);
  merge->add_option("--out,-o", m->out, "Output folder")->capture_default_str();
  merge->add_flag("!--no-png", m->png, "Skip rendering the PNG plots");
  tools::add_robot_file_options(merge, m->files);
  merge->callback([m] {
    std::vector<fs::path> roots(m->inputs.begin(), m->inputs.end());
    const auto records = read_all(roots);
    if (records.empty()) {
      std::fprintf(stderr, "capstep push merge: no job folders (pushes.csv) below the inputs\n");
      throw tools::ExitCode{2};
    }
    report(m->out, records, m->files, m->png);
  });
  // `capstep push merge ...` must not also run the experiment.
  cmd->require_subcommand(0, 1);
  cmd->callback([a, cmd] {
    if (cmd->got_subcommand("merge")) return;
    run_push(*a);
  });
}};

}  // namespace
