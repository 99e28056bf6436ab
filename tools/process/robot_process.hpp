#pragma once
/// The robot process behind `capstep run`: one SCHED_FIFO loop thread at the servo rate doing
/// read -> estimate -> balance -> gait -> write on preallocated data, and lower-priority threads
/// that reach it only through lock-free channels:
///   behaviour  -> commands mailbox (walk/stop) and push ring (demo disturbances) -> loop
///   loop       -> log ring (one CycleRecord per cycle, with the simulation's ground truth of the
///                 lateral CoM state when there is one) -> logger thread -> run_log.csv, run.mcap
///   loop       -> sample ring (joints, servos, attitude, CoM at 100 Hz) -> logger -> run.mcap
///   loop       -> state mailbox (latest snapshot)        -> status thread (one line a second)
///   loop       -> state mailbox (heading, leg odometry)  -> localization thread -> worker ring
///                 -> particle filter -> estimate mailbox -> status line, summary
///                 (tools/process/localization_thread.hpp)
/// The loop never blocks on them: a full ring drops (and counts) a record, a mailbox write is
/// wait-free.
#include <atomic>
#include <cstdint>
#include <string>

#include "control/behavior/fall_config.hpp"
#include "control/behavior/fall_recovery.hpp"
#include "control/cycle/robot_cycle.hpp"
#include "control/motion/motion.hpp"
#include "drivers/hardware_interface.hpp"
#include "rt/periodic_loop.hpp"
#include "tools/process/lifecycle.hpp"
#include "tools/process/localization_report.hpp"

namespace capstep::sim {
class Simulation;
}

namespace capstep::tools {

struct RobotProcessOptions {
  double duration_s = 60.0;      ///< 0: until SIGINT/SIGTERM
  double stand_s = 1.0;          ///< standing before stepping starts (and after a fall)
  bool walk = true;
  bool pushes = false;           ///< demo: random lateral pushes (simulation only)
  double push_interval_min_s = 3.0, push_interval_max_s = 5.0;
  double max_impulse_n_s = 9.0;
  std::uint64_t seed = 1;
  rt::LoopOptions loop;          ///< period from the servo rate, priority, CPU, memory locking
  std::string out_dir = "run-results";
  std::string learner_table;     ///< load at start if present, save at exit ("" = none)
  bool status_line = true;
  bool png = true;
  std::size_t log_capacity = 1u << 14;  ///< records buffered between loop and logger
  /// The MCAP log (docs/telemetry.md): "" = <out_dir>/run.mcap; its folder must exist (checked
  /// before the loop starts). Off with `mcap` false.
  std::string mcap_path;
  bool mcap = true;
  /// Live parameters (tools/telemetry/param_server.hpp): the balance config the cycle was built
  /// from, served on a unix socket ("" = <out_dir>/param.sock) for `capstep param`. Off when
  /// balance_file is empty.
  std::string balance_file;
  std::string param_socket;
  /// With balance_file: the actuation config the cycle was built from, whose compliance scales
  /// are live too ("" = none).
  std::string actuation_file;
  /// The live stream for Foxglove (tools/telemetry/viz_server.hpp): listens on
  /// viz_address:viz_port (0: a free port; -1: off) and carries the URDF at `urdf_path`.
  int viz_port = -1;
  std::string viz_address = "127.0.0.1";
  std::string urdf_path;
  /// Falls of a world that resets the robot itself (hil: the world behind the emulated
  /// devices): each one resets the controller and stands before walking again, as after a
  /// simulated fall. Null: none.
  const std::atomic<std::uint64_t>* world_falls = nullptr;
  /// The robot's start-up and shutdown states in the loop (--hw real): stand up before the
  /// controller runs; SIGINT/SIGTERM or the end of `duration_s` finish the step, stand, sit down
  /// and disable torque, and the process ends when that is done; a second signal disables torque
  /// at once. Null: none (sim, hil: a signal stops the loop).
  Lifecycle* lifecycle = nullptr;
  double shutdown_timeout_s = 30.0;  ///< with `lifecycle`: torque off if shutdown takes longer
  /// Falls seen early (simulation, `capstep run --fall-protect`): the fall monitor
  /// (control/behavior/fall_monitor.hpp) watches the estimated attitude; once it says falling,
  /// `protect_motion` replaces the controller's command, its stiffness capped at
  /// fall_config->protect_stiffness, until the fall reset. Both null: off. Must outlive the run.
  const control::FallConfig* fall_config = nullptr;
  const control::Motion* protect_motion = nullptr;
  /// With fall protection (simulation): the get-ups. Once the protected robot lies still prone
  /// or supine, that side's get-up plays (control/behavior/fall_recovery.hpp); upright after it,
  /// the controller takes over and walks again after stand_s, without a reset. A side without a
  /// get-up, a get-up that did not stand the robot up, or lying on a side: the reset as before.
  /// Null: no get-up from that side. Must outlive the run.
  const control::Motion* getup_prone = nullptr;
  const control::Motion* getup_supine = nullptr;
  /// The localization (tools/process/localization_thread.hpp) with this model, started at
  /// localization_run.start_pose; null: off. `camera`: simulated detections (the embedded
  /// simulation only); null: odometry and compass only. Both must outlive the run.
  const control::LocalizationModel* localization = nullptr;
  control::LocalizationRunConfig localization_run;
  const SimulatedCamera* camera = nullptr;
};

struct RobotProcessSummary {
  double duration_s = 0.0;
  std::uint64_t cycles = 0, late_wakeups = 0, overruns = 0, skipped_periods = 0;
  std::uint64_t allocations_after_warmup = 0;
  /// Overrun cycles by cause: I/O (the read returned past its deadline though its waits woke on
  /// time, or the write was slow); the host (the loop woke after the read deadline, or a wait of
  /// the read slept past its deadline: the scheduler); or compute + write outgrew the reserve.
  std::uint64_t overruns_io_read = 0, overruns_io_write = 0, overruns_late_wakeup = 0,
                overruns_read_woke_late = 0, overruns_compute = 0;
  double read_reserve_us = 0.0;  ///< time the read left for compute + write (last estimate)
  double max_read_overshoot_us = 0.0;  ///< worst read return past its deadline in an overrun
  double after_read_p99_9_us = 0.0;  ///< compute + write, read end -> cycle end
  double read_overshoot_p99_9_us = 0.0;  ///< read return past its deadline
  double latency_p50_us = 0.0, latency_p99_us = 0.0, latency_max_us = 0.0;
  double compute_p50_us = 0.0, compute_p99_us = 0.0, compute_p99_9_us = 0.0, compute_max_us = 0.0;
  std::uint64_t log_records = 0, log_dropped = 0;
  std::uint64_t samples_dropped = 0;      ///< telemetry samples the full sample ring dropped
  std::string mcap_path;                  ///< "" without an MCAP log
  std::uint64_t mcap_messages = 0, mcap_bytes = 0;
  /// The live stream (viz_port >= 0): its port, connections, what it sent, the data messages
  /// slow clients' full queues dropped, and the records the logger could not hand it.
  int viz_port = -1;
  std::uint64_t viz_clients = 0, viz_messages = 0, viz_bytes = 0, viz_dropped = 0,
                viz_feed_dropped = 0;
  int pushes = 0, falls = 0, steps = 0;
  /// With fall protection: falls the monitor saw before the simulation's fall detection, and the
  /// mean time it saw them earlier (detection -> the simulation's fall flag).
  int falls_seen_early = 0;
  double mean_fall_warning_s = 0.0;
  /// With get-ups: attempts, the ones that stood the robot up, their mean time (get-up start to
  /// upright), and the resets (falls that ended in the reset to standing).
  int getup_attempts = 0, getups = 0, resets = 0;
  double mean_getup_s = 0.0;
  int thermal_holds = 0;                ///< walks stopped by the servo temperature guard
  double max_servo_temperature_c = 0.0; ///< hottest servo reading of the run
  double step_efficiency = 0.0, step_efficiency_ci_lo = 0.0, step_efficiency_ci_hi = 0.0;
  int efficiency_pushes = 0;
  /// The pushes were segmented on the simulation's ground truth of the lateral CoM state in the
  /// support-sole frame (as `capstep push`); false: on the controller's estimate (hil, real).
  bool efficiency_on_ground_truth = false;
  bool realtime_ok = false;      ///< SCHED_FIFO and memory locking were granted
  LocalizationSummary localization;
};

/// Runs the process on `hw` (configured and activated by the caller). `sim`, when given, is the
/// simulation behind `hw`, stepped by `hw` in the loop thread: demo pushes and fall resets act on
/// it, and the step efficiency is measured on its ground truth. Writes run_log.csv, plots and
/// summary.json into options.out_dir and returns the summary. Throws on set-up errors only.
RobotProcessSummary run_robot_process(HardwareInterface& hw, control::RobotCycle& cycle,
                                      sim::Simulation* sim, const RobotProcessOptions& options);

/// Prints the summary in the form the README quotes.
void print_summary(const RobotProcessSummary& s, const std::string& hw_name);

}  // namespace capstep::tools
