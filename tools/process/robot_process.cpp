#include "tools/process/robot_process.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <optional>
#include <thread>
#include <type_traits>

#include "control/behavior/fall_recovery.hpp"
#include "control/motion/motion_player.hpp"
#include "rt/allocation_counter.hpp"
#include "rt/clock.hpp"
#include "rt/latency_histogram.hpp"
#include "rt/mailbox.hpp"
#include "rt/spsc_ring.hpp"
#include "rt/stop_signal.hpp"
#include "sim/experiment/push_analysis.hpp"
#include "sim/experiment/push_report.hpp"
#include "sim/experiment/push_segmenter.hpp"
#include "sim/lockstep_rig.hpp"
#include "sim/simulation.hpp"
#include "tools/process/behavior_thread.hpp"
#include "tools/process/decimating_series.hpp"
#include "tools/process/loop_channels.hpp"
#include "tools/process/run_logger.hpp"
#include "tools/process/run_report.hpp"
#include "tools/process/shutdown_watch.hpp"
#include "tools/process/status_text.hpp"
#include "tools/process/viz_stream.hpp"
#include "tools/telemetry/param_server.hpp"
#include "tools/telemetry/run_mcap.hpp"
#include "tools/telemetry/telemetry_sample.hpp"

namespace capstep::tools {
namespace {

namespace fs = std::filesystem;


/// The smallest value (ns) at or below which a fraction `p` of the histogram's samples lie, from
/// its 1 us bins (an overflow reads as the range). Allocation-free: the loop calls it.
std::int64_t percentile_ns(const rt::LatencyHistogram& h, double p) noexcept {
  const std::uint64_t n = h.count();
  if (n == 0) return 0;
  const auto need = static_cast<std::uint64_t>(std::ceil(p * static_cast<double>(n)));
  std::uint64_t seen = 0;
  for (std::int64_t us = 0; us < h.range_us(); ++us) {
    seen += h.bin(us);
    if (seen >= need) return (us + 1) * 1000;
  }
  return h.range_us() * 1000;
}

/// Why a cycle overran (counted by the loop thread, read after join).
struct OverrunCauses {
  std::uint64_t io_read = 0;   ///< the read returned later than its deadline + slack
  std::uint64_t io_write = 0;  ///< the write took longer than the slack
  std::uint64_t late_wakeup = 0;  ///< the loop woke after the read deadline (the scheduler)
  std::uint64_t read_woke_late = 0;  ///< the read was late because its wait woke late (same)
  std::uint64_t compute = 0;  ///< I/O on time; compute + write outgrew the reserve (or preemption)
  std::int64_t max_read_overshoot_ns = 0;
};

/// Everything the loop thread touches, allocated before it starts.
struct LoopContext {
  HardwareInterface& hw;
  control::RobotCycle& cycle;
  sim::Simulation* sim;
  const sim::SupportSoleTruth* truth;  ///< with `sim`: ground truth for the logger
  const RobotProcessOptions& options;
  std::int64_t period_ns;
  rt::Mailbox<OperatorCommand> commands;
  rt::SpscRing<PushRequest> push_requests{64};
  rt::SpscRing<LogRecord> log;
  // Joints, servos, attitude and CoM at the telemetry rate: 1024 samples are ~10 s of logger lag.
  rt::SpscRing<telemetry::TelemetrySample> samples{1024};
  std::uint64_t sample_every = 1;
  telemetry::TelemetrySample sample;  // filled in place: 1 kB is too much to build on the stack
  rt::Mailbox<StateSnapshot> state;
  // Live parameters: the server writes a complete set, the loop takes it at a cycle's start.
  rt::Mailbox<telemetry::LiveBalanceParams> params;
  telemetry::LiveBalanceParams live_params;  // read in place: ~2 kB with the actuation config
  std::uint64_t params_version = 0;
  rt::SpscRing<telemetry::ParamChange> param_changes{64};  // server -> logger
  rt::LatencyHistogram compute{10000, 256};  // 1 us bins up to 10 ms
  // Read end -> cycle end (compute + write) and read overshoot past its deadline: their p99.9
  // is the time the read leaves before the cycle deadline.
  rt::LatencyHistogram after_read{10000, 256};
  rt::LatencyHistogram read_overshoot{10000, 256};
  std::int64_t reserve_ns;
  OverrunCauses overrun_causes;
  SensorFrame frame;
  ActuatorCommand command;
  std::int32_t pushes = 0, falls = 0;
  std::int32_t thermal_holds = 0;  // times the thermal guard stopped the walk
  bool was_thermal_hold = false;
  double max_servo_temperature_c = 0.0;
  std::uint64_t world_falls_seen = 0;
  // Fall protection (options.fall_config and protect_motion).
  std::optional<control::FallRecovery> recovery;  // with options.fall_config + protect_motion
  bool getups_enabled = false;  // a get-up for either side: the recovery decides about resets
  double fall_seen_at_s = -1.0;  // the protective pose started (-1: none under way)
  double getup_started_at_s = -1.0;
  std::int32_t getup_attempts = 0, getups = 0, resets = 0;
  double getup_time_sum_s = 0.0;
  std::int32_t falls_seen_early = 0;
  double fall_warning_sum_s = 0.0;
  double resume_walk_at_s = -1.0;
  bool operator_walk = false;
  RobotState lifecycle_state = RobotState::running;
  std::uint32_t states_seen = 0;

  /// The operator's walk command reaches the controller only when it runs (not while the robot
  /// stands up or shuts down).
  bool controller_free() const noexcept {
    return options.lifecycle == nullptr || options.lifecycle->controller_runs();
  }

  LoopContext(HardwareInterface& h, control::RobotCycle& c, sim::Simulation* s,
              const sim::SupportSoleTruth* t, const RobotProcessOptions& o, std::int64_t period)
      : hw(h), cycle(c), sim(s), truth(t), options(o), period_ns(period), log(o.log_capacity),
        sample_every(std::max<std::uint64_t>(
            1, static_cast<std::uint64_t>(std::llround(1e9 / telemetry::kTelemetrySampleHz /
                                                       static_cast<double>(period))))),
        reserve_ns(period / 4),
        world_falls_seen(o.world_falls ? o.world_falls->load(std::memory_order_relaxed) : 0) {
    if (o.fall_config != nullptr && o.protect_motion != nullptr) {
      control::FallRecoveryMotions m;
      m.protect = o.protect_motion;
      m.getup_prone = o.getup_prone;
      m.getup_supine = o.getup_supine;
      recovery.emplace(*o.fall_config, m);
      getups_enabled = o.getup_prone != nullptr || o.getup_supine != nullptr;
    }
  }

  /// The fall recovery on the cycle's attitude (control/behavior/fall_recovery.hpp): the
  /// protective pose, then a get-up where there is one; its event for this cycle.
  control::FallRecoveryEvent recover(double t, ActuatorCommand& out) noexcept {
    const auto& att = cycle.attitude();
    // After a reset the estimate restarts; until its first sample it still holds the fallen
    // attitude, which must not read as a new fall.
    if (!recovery || !att.initialised) return control::FallRecoveryEvent::none;
    const control::FallRecoveryEvent e =
        recovery->update(att.R_world_trunk, att.omega_trunk_in_trunk,
                         static_cast<double>(period_ns) * 1e-9, out);
    if (e == control::FallRecoveryEvent::falling) fall_seen_at_s = t;
    if (e == control::FallRecoveryEvent::getting_up) {
      ++getup_attempts;
      getup_started_at_s = t;
    }
    return e;
  }

  /// A fall the recovery saw coming: counted with the time from the protective pose to now.
  void note_fall_seen_early(double t) noexcept {
    if (fall_seen_at_s < 0.0) return;
    ++falls_seen_early;
    fall_warning_sum_s += t - fall_seen_at_s;
    fall_seen_at_s = -1.0;
  }

  /// Every I/O wait ends early enough for the rest of the cycle: the read's budget is the time
  /// left minus the measured p99.9 of compute + write (+ the read's own wake-up overshoot).
  void update_reserve() noexcept {
    const std::int64_t want = percentile_ns(after_read, 0.999) +
                              percentile_ns(read_overshoot, 0.999) + 50 * rt::kNsPerUs;
    reserve_ns = std::clamp(want, period_ns / 10, period_ns / 2);
  }

  void operator()(const rt::CycleInfo& info) noexcept {
    const std::int64_t start_ns = rt::monotonic_now_ns();
    const std::int64_t deadline_ns = info.deadline_ns + period_ns;
    const std::int64_t read_deadline_ns = deadline_ns - reserve_ns;
    hw.read(frame, read_deadline_ns);
    const std::int64_t read_end_ns = rt::monotonic_now_ns();
    read_overshoot.record(std::max<std::int64_t>(0, read_end_ns - read_deadline_ns), info.cycle);
    const double t = static_cast<double>(frame.stamp_ns) * 1e-9;

    OperatorCommand op;
    if (commands.try_read(op, 4) != 0 && op.walk != operator_walk) {
      operator_walk = op.walk;
      if (controller_free()) cycle.set_walking(op.walk);
    }
    if (resume_walk_at_s >= 0.0 && t >= resume_walk_at_s) {
      resume_walk_at_s = -1.0;
      if (operator_walk && controller_free()) cycle.set_walking(true);
    }
    float push_n_s = 0.0F;
    bool pushed = false;
    PushRequest p;
    while (push_requests.try_pop(p)) {
      if (sim != nullptr && cycle.walking() && !(recovery && recovery->active())) {
        sim->push_impulse(Eigen::Vector3d(0.0, p.impulse_n_s, 0.0));
        push_n_s += static_cast<float>(p.impulse_n_s);
        pushed = true;
        ++pushes;
      }
    }

    // A parameter change takes effect at this cycle boundary, before the cycle computes.
    bool params_applied = false;
    if (params.version() != params_version) {
      telemetry::LiveBalanceParams& live = live_params;
      if (const std::uint64_t v = params.try_read(live, 4); v != 0) {
        cycle.balance().set_params(live.controller, live.learner, live.gait);
        if (live.has_actuation) cycle.set_actuation_config(live.actuation);
        params_version = v;
        params_applied = true;
      }
    }
    control::CycleRecord record = cycle.update(frame, command);
    if (params_applied) record.flags |= control::kCycleParamsApplied;
    if (options.lifecycle != nullptr) {
      options.lifecycle->apply(t, frame, cycle, command);
      const RobotState now = options.lifecycle->state();
      // Up: the controller takes over, and walks if it was asked to meanwhile.
      if (now == RobotState::running && lifecycle_state != RobotState::running && operator_walk)
        cycle.set_walking(true);
      lifecycle_state = now;
      states_seen |= 1U << static_cast<unsigned>(now);
    }
    const control::FallRecoveryEvent fall_event = recover(t, command);
    if (cycle.thermal_hold() && !was_thermal_hold) ++thermal_holds;
    was_thermal_hold = cycle.thermal_hold();
    max_servo_temperature_c = std::max(max_servo_temperature_c, cycle.max_servo_temperature_c());
    const std::int64_t write_start_ns = rt::monotonic_now_ns();
    hw.write(command, deadline_ns);
    const std::int64_t write_end_ns = rt::monotonic_now_ns();
    // The simulation is at this frame's time (real-time pacing steps it in read()); the truth is
    // read before a fall reset moves the robot.
    LogRecord entry;
    if (truth != nullptr) {
      const sim::LateralState s = (*truth)(*sim, record.support_sign);
      entry.true_y_m = s.y_m;
      entry.true_ydot_m_s = s.ydot_m_s;
    }

    // A get-up that stood the robot up: the controller takes over where it stands, no reset.
    if (fall_event == control::FallRecoveryEvent::got_up) {
      ++falls;
      ++getups;
      getup_time_sum_s += t - getup_started_at_s;
      record.flags |= control::kCycleFell;
      note_fall_seen_early(t);
      if (sim != nullptr) sim->clear_fall();
      cycle.reset();
      resume_walk_at_s = t + options.stand_s;
    }
    // The reset to standing (the paper's protocol): the simulation saw a fall and no get-up is
    // under way, or the recovery gave up or its get-up failed.
    const bool recovering = getups_enabled && recovery && recovery->active();
    const bool down = fall_event == control::FallRecoveryEvent::gave_up ||
                      fall_event == control::FallRecoveryEvent::getup_failed;
    if (sim != nullptr && ((sim->fall() != sim::FallReason::none && !recovering) || down)) {
      ++falls;
      ++resets;
      record.flags |= control::kCycleFell;
      note_fall_seen_early(t);
      if (recovery) recovery->reset();
      sim->reset_to_standing();
      cycle.reset();
      resume_walk_at_s = t + options.stand_s;
    }
    if (options.world_falls != nullptr) {
      const std::uint64_t f = options.world_falls->load(std::memory_order_relaxed);
      if (f != world_falls_seen) {  // the world has put the robot back on its feet
        world_falls_seen = f;
        ++falls;
        record.flags |= control::kCycleFell;
        fall_seen_at_s = -1.0;
        if (recovery) recovery->reset();
        cycle.reset();
        resume_walk_at_s = t + options.stand_s;
      }
    }
    if (pushed) {
      record.flags |= control::kCyclePushed;
      record.push_n_s = push_n_s;
    }
    const std::int64_t end_ns = rt::monotonic_now_ns();
    record.cycle = info.cycle;
    record.latency_us = static_cast<float>(static_cast<double>(info.latency_ns) * 1e-3);
    record.compute_us = static_cast<float>(static_cast<double>(end_ns - start_ns) * 1e-3);
    compute.record(end_ns - start_ns, info.cycle);
    entry.cycle = record;
    log.try_push(entry);
    if (info.cycle % sample_every == 0) {
      telemetry::fill_telemetry_sample(frame, command, cycle, info.cycle, sample);
      samples.try_push(sample);
    }
    StateSnapshot snap;
    snap.record = record;
    snap.pushes = pushes;
    snap.falls = falls;
    snap.log_dropped = log.dropped();
    snap.state = lifecycle_state;
    snap.states_seen = states_seen;
    fill_localization_state(snap);
    state.write(snap);
    const std::int64_t done_ns = rt::monotonic_now_ns();
    after_read.record(done_ns - read_end_ns, info.cycle);
    if (info.cycle % 256 == 255) update_reserve();
    if (done_ns > deadline_ns) note_overrun(start_ns, read_deadline_ns, read_end_ns,
                                            write_end_ns - write_start_ns);
  }

  /// The heading, odometry and (simulation) true pose the localization thread reads.
  void fill_localization_state(StateSnapshot& snap) const noexcept {
    const control::AttitudeEstimatorData& att = cycle.attitude();
    snap.heading_rad = att.heading_rad;
    snap.heading_valid = att.initialised && cycle.model().config().estimator.kp_mag > 0.0;
    const control::SteppingGait& gait = cycle.balance().gait();
    snap.odometry = gait.odometry();
    snap.odometry_epoch = gait.odometry_epoch();
    if (sim != nullptr) {
      const Eigen::Isometry3d X = sim->world().link_pose(0);
      snap.has_truth = true;
      snap.truth_in_world = {X.translation().x(), X.translation().y(),
                             std::atan2(X.linear()(1, 0), X.linear()(0, 0))};
    }
  }

  void note_overrun(std::int64_t read_start_ns, std::int64_t read_deadline_ns,
                    std::int64_t read_end_ns, std::int64_t write_ns) noexcept {
    auto& c = overrun_causes;
    const std::int64_t slack = period_ns / 10;  // the loop's own late wake-up threshold
    const std::int64_t overshoot = read_end_ns - read_deadline_ns;
    c.max_read_overshoot_ns = std::max(c.max_read_overshoot_ns, overshoot);
    if (read_start_ns > read_deadline_ns)
      ++c.late_wakeup;
    else if (overshoot > slack && overshoot - hw.read_wait_lateness_ns() <= slack)
      ++c.read_woke_late;
    else if (overshoot > slack)
      ++c.io_read;
    else if (write_ns > slack)
      ++c.io_write;
    else
      ++c.compute;
  }
};

/// Throws naming `what`, the path and the fix when `file` could not be written: its folder is
/// missing or not writable (tried with a scratch file beside it, removed again).
void preflight_writable(const fs::path& file, const std::string& what) {
  const fs::path dir = file.has_parent_path() ? file.parent_path() : fs::path(".");
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    throw std::runtime_error(what + " " + file.string() + ": its folder " + dir.string() +
                             " does not exist; create it or choose another path");
  }
  const fs::path probe = dir / (".capstep-preflight-" + std::to_string(::getpid()));
  std::FILE* f = std::fopen(probe.c_str(), "w");
  if (f == nullptr) {
    throw std::runtime_error(what + " " + file.string() + ": cannot write in " + dir.string() +
                             " (" + std::strerror(errno) + "); fix its permissions or choose another path");
  }
  std::fclose(f);
  fs::remove(probe, ec);
}

/// Opens the run's MCAP log, its folder checked first (an unwritable path fails now, not after
/// the run), with the run's settings as metadata.
std::unique_ptr<telemetry::RunMcap> open_run_mcap(const RobotProcessOptions& o, const fs::path& out,
                                                  const control::RobotCycle& cycle,
                                                  std::int64_t period_ns) {
  const fs::path path = o.mcap_path.empty() ? out / "run.mcap" : fs::path(o.mcap_path);
  preflight_writable(path, "the MCAP log");
  std::vector<std::string> names;
  for (std::size_t j = 0; j < cycle.model().dof(); ++j) names.push_back(cycle.model().joint(j).name);
  const telemetry::StringMap info = {
      {"robot", std::string(cycle.model().name())},
      {"controller", control::to_string(cycle.balance().config().mode)},
      {"loop_rate_hz", std::to_string(1e9 / static_cast<double>(period_ns))},
      {"telemetry_rate_hz", std::to_string(telemetry::kTelemetrySampleHz)},
      {"seed", std::to_string(o.seed)},
      {"pushes", o.pushes ? "true" : "false"},
  };
  return std::make_unique<telemetry::RunMcap>(path, std::move(names), info);
}

void print_status(const StateSnapshot& s, const rt::LoopStats& st, double t0_s,
                  const std::string& pose) {
  const auto& r = s.record;
  std::printf("t %7.1f s  %-14s  support %-5s  y %+6.3f m  ydot %+6.3f m/s  steps %5u  "
              "pushes %3d  falls %2d  latency max %6.1f us  overruns %llu  log drops %llu  "
              "faults: %s%s%s\n",
              r.t_s - t0_s, activity_text(s.state, r.flags), r.support_sign > 0 ? "right" : "left",
              double{r.y_m}, double{r.ydot_m_s}, r.steps, s.pushes, s.falls,
              static_cast<double>(st.max_latency_ns) * 1e-3,
              static_cast<unsigned long long>(st.overrun_cycles),
              static_cast<unsigned long long>(s.log_dropped), fault_text(r.flags).c_str(),
              pose.empty() ? "" : "  ", pose.c_str());
  std::fflush(stdout);
}

}  // namespace

RobotProcessSummary run_robot_process(HardwareInterface& hw, control::RobotCycle& cycle,
                                      sim::Simulation* sim, const RobotProcessOptions& o) {
  const fs::path out(o.out_dir);
  fs::create_directories(out);
  // Preflight: every file the run writes at its end must be writable now, not found out after an
  // hour of running.
  if (!o.learner_table.empty()) preflight_writable(o.learner_table, "the learner table");
  if (!o.learner_table.empty() && fs::exists(o.learner_table)) {
    cycle.balance().learner().load(o.learner_table);
    std::printf("loaded the learned step corrections from %s\n", o.learner_table.c_str());
  }
  rt::LoopOptions loop_options = o.loop;
  if (o.lifecycle != nullptr) loop_options.stop_on_signal = false;  // the shutdown runs in it
  rt::validate_loop_options(loop_options);
  // Ground truth exists only on the embedded simulation; it feeds the step efficiency there.
  std::optional<sim::SupportSoleTruth> truth;
  if (sim != nullptr) truth.emplace(cycle.model(), *sim);
  auto ctx = std::make_unique<LoopContext>(hw, cycle, sim, truth ? &*truth : nullptr, o,
                                           loop_options.period_ns);
  std::unique_ptr<telemetry::RunMcap> mcap;
  if (o.mcap) mcap = open_run_mcap(o, out, cycle, loop_options.period_ns);
  RunLogger logger(ctx->log, out / "run_log.csv", cycle.balance().config(), truth.has_value(),
                   &ctx->samples, mcap.get(), &ctx->param_changes);
  std::unique_ptr<telemetry::ParamServer> params;
  if (!o.balance_file.empty()) {
    params = o.actuation_file.empty()
                 ? std::make_unique<telemetry::ParamServer>(o.balance_file, ctx->params,
                                                            ctx->param_changes)
                 : std::make_unique<telemetry::ParamServer>(o.balance_file, cycle.model(),
                                                            o.actuation_file, ctx->params,
                                                            ctx->param_changes);
    const std::string socket =
        o.param_socket.empty() ? (out / "param.sock").string() : o.param_socket;
    try {
      params->start(socket);
      std::printf("live parameters on %s (capstep param list --socket %s)\n", socket.c_str(),
                  socket.c_str());
    } catch (const std::runtime_error& e) {
      if (!o.param_socket.empty()) throw;  // asked for: an error
      // The default socket (a long --out path, another run on the same folder): run without.
      std::fprintf(stderr, "capstep run: warning: live parameters off: %s\n", e.what());
      params.reset();
    }
  }
  // Localization below the loop's priority, fed from its state mailbox (allocated here, before
  // the loop runs).
  std::optional<LocalizationThread> localization;
  if (o.localization != nullptr)
    localization.emplace(*o.localization, o.localization_run, ctx->state, o.camera);
  std::unique_ptr<telemetry::VizServer> viz = start_viz_stream(o, cycle.model(), params.get());
  logger.set_viz(viz.get());
  rt::PeriodicLoop loop(loop_options);
  rt::install_stop_signal_handlers();

  loop.start(*ctx);
  // The behaviour thread (stand, then step; in demo mode random pushes) drives the loop through
  // the commands mailbox and the push ring; this thread prints the status once a second, drains
  // the logger and watches the shutdown.
  control::DemoBehaviorConfig behavior;
  behavior.stand_s = o.stand_s;
  behavior.walk = o.walk;
  behavior.pushes = o.pushes && sim != nullptr;
  behavior.push_interval_min_s = o.push_interval_min_s;
  behavior.push_interval_max_s = o.push_interval_max_s;
  behavior.max_impulse_n_s = o.max_impulse_n_s;
  behavior.seed = o.seed;
  BehaviorThread behavior_thread(behavior, ctx->state, ctx->commands, ctx->push_requests);
  behavior_thread.start();
  if (localization) localization->start();
  const auto t0 = std::chrono::steady_clock::now();
  auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  double next_status = 1.0;
  double status_t0 = -1.0;  // robot clock at process start, for the status line
  ShutdownWatch shutdown(o.lifecycle, o.shutdown_timeout_s);
  for (;;) {
    const bool stop_wanted =
        rt::stop_signal_received() || (o.duration_s > 0.0 && elapsed() >= o.duration_s);
    if (o.lifecycle != nullptr) {
      StateSnapshot snap;
      if (ctx->state.read(snap) != 0) shutdown.observe(snap.state, snap.states_seen, elapsed());
      if (shutdown.done(stop_wanted, elapsed())) break;
    } else if (stop_wanted) {
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    const double now = elapsed();
    logger.drain();
    if (o.status_line && now >= next_status) {
      StateSnapshot s;
      if (ctx->state.read(s) != 0) {
        if (status_t0 < 0.0) status_t0 = s.record.t_s - now;
        control::LocalizationEstimate e;
        const bool has = localization && localization->estimates().read(e) != 0;
        print_status(s, loop.stats(), status_t0,
                     localization ? localization_status_text(has, e) : std::string());
      }
      next_status += 1.0;
    }
  }
  behavior_thread.stop();
  if (localization) localization->stop();
  if (params) params->stop();
  loop.request_stop();
  loop.join();
  logger.drain();
  hw.deactivate();
  if (viz) viz->stop();
  if (mcap) {
    mcap->write_event("run_end", std::to_string(loop.stats().cycles) + " cycles");
    mcap->close();
  }

  RobotProcessSummary s;
  const rt::LoopStats st = loop.stats();
  s.duration_s = elapsed();
  s.cycles = st.cycles;
  s.late_wakeups = st.late_wakeups;
  s.overruns = st.overrun_cycles;
  s.skipped_periods = st.skipped_periods;
  s.allocations_after_warmup = st.allocations_after_warmup;
  const rt::LatencySummary lat = loop.latency().summary();
  s.latency_p50_us = lat.p50_us;
  s.latency_p99_us = lat.p99_us;
  s.latency_max_us = lat.max_us;
  const rt::LatencySummary comp = ctx->compute.summary();
  s.compute_p50_us = comp.p50_us;
  s.compute_p99_us = comp.p99_us;
  s.compute_p99_9_us = comp.p99_9_us;
  s.compute_max_us = comp.max_us;
  s.overruns_io_read = ctx->overrun_causes.io_read;
  s.overruns_io_write = ctx->overrun_causes.io_write;
  s.overruns_late_wakeup = ctx->overrun_causes.late_wakeup;
  s.overruns_read_woke_late = ctx->overrun_causes.read_woke_late;
  s.overruns_compute = ctx->overrun_causes.compute;
  s.read_reserve_us = static_cast<double>(ctx->reserve_ns) * 1e-3;
  s.max_read_overshoot_us = static_cast<double>(ctx->overrun_causes.max_read_overshoot_ns) * 1e-3;
  s.after_read_p99_9_us = static_cast<double>(percentile_ns(ctx->after_read, 0.999)) * 1e-3;
  s.read_overshoot_p99_9_us = static_cast<double>(percentile_ns(ctx->read_overshoot, 0.999)) * 1e-3;
  s.log_records = logger.records();
  s.log_dropped = ctx->log.dropped();
  s.samples_dropped = ctx->samples.dropped();
  if (mcap) {
    s.mcap_path = mcap->path().string();
    s.mcap_messages = mcap->message_count();
    s.mcap_bytes = mcap->bytes_written();
  }
  if (viz) note_viz_stats(*viz, s);
  s.pushes = ctx->pushes;
  s.falls = ctx->falls;
  s.falls_seen_early = ctx->falls_seen_early;
  s.mean_fall_warning_s =
      ctx->falls_seen_early > 0 ? ctx->fall_warning_sum_s / ctx->falls_seen_early : 0.0;
  s.getup_attempts = ctx->getup_attempts;
  s.getups = ctx->getups;
  s.resets = ctx->resets;
  s.mean_getup_s = ctx->getups > 0 ? ctx->getup_time_sum_s / ctx->getups : 0.0;
  s.thermal_holds = ctx->thermal_holds;
  s.max_servo_temperature_c = ctx->max_servo_temperature_c;
  s.steps = static_cast<int>(logger.steps());
  const auto& rep = loop.realtime_report();
  s.realtime_ok = rep.sched_fifo && rep.memory_locked;
  const auto eff = sim::step_efficiency(logger.pushes(), sim::kCaptureStep);
  s.efficiency_pushes = eff.pushes;
  s.efficiency_on_ground_truth = truth.has_value();
  s.step_efficiency = eff.mean;
  s.step_efficiency_ci_lo = eff.ci_lo;
  s.step_efficiency_ci_hi = eff.ci_hi;
  if (localization) {
    s.localization.ran = true;
    control::LocalizationEstimate last;  // read into a whole object (GCC's stringop check)
    s.localization.has_estimate = localization->estimates().read(last) != 0;
    s.localization.estimate = last;
    s.localization.feed = localization->report();
    s.localization.compass = o.localization->config.compass;
  }

  RunSeries series{logger.lateral().column(0), logger.lateral().column(1),
                   logger.lateral().column(2), logger.push_t, logger.push_j, logger.fall_t};
  // The summary first: a table that cannot be saved must not cost the run's results.
  write_run_report(out, s, series, loop.latency(), ctx->compute, logger.pushes(),
                   cycle.balance().config(), o.png);
  if (!o.learner_table.empty()) cycle.balance().learner().save(o.learner_table);
  return s;
}

}  // namespace capstep::tools
