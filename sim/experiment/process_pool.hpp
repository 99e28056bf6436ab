#pragma once
/// Runs independent jobs in forked worker processes, at most `workers` at a time, with a live
/// progress bar and ETA on stderr.
///
/// Why processes and not threads: libode's QuickStep draws its constraint reordering from one
/// process-wide generator (dRandInt). sim/ode_random.hpp gives each world its own stream, so
/// threads would now reproduce too, but only while libode resolves dRand* to ours (a shared
/// libode without -Bsymbolic); one job per process keeps every job bit-identical to a serial run
/// whatever libode does, and a crashing job cannot take the campaign down.
/// A job reports progress by calling `report(done_units)`; its return value is its exit status.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace capstep::sim {

struct PoolJob {
  std::string name;
  std::uint64_t units = 1;  ///< work units, for the progress bar (e.g. pushes)
  /// Runs in the child process. `report(n)` says n units are done so far. Returns 0 on success.
  std::function<int(const std::function<void(std::uint64_t)>& report)> run;
};

struct PoolResult {
  std::string name;
  int exit_status = 0;  ///< the job's return value, or 128 + signal when it crashed
  double seconds = 0.0;
};

/// Runs every job; returns one result per job in input order. `workers` < 1 means one per core.
/// With `workers` == 1 and `in_process`, jobs run in this process (for debugging).
std::vector<PoolResult> run_process_pool(const std::vector<PoolJob>& jobs, int workers,
                                         bool show_progress = true, bool in_process = false);

}  // namespace capstep::sim
