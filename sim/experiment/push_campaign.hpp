#pragma once
/// The push campaign: which jobs make up an experiment, how they are seeded, and how a campaign is
/// split into shards (`--shard i/N`) and merged again, so a Slurm array or GNU parallel can spread
/// it over machines and the merge gives exactly the figures of one run.
///
/// A job is one controller's sequence of pushes in one run: pushes of a learning controller depend
/// on all the pushes before them, so a job is never split. Job k of the campaign belongs to shard
/// k mod N. Seeds depend only on (campaign seed, controller, run), never on the shard layout.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace capstep::sim {

struct PushJobSpec {
  std::string controller;   ///< open_loop, timing, timing_step, timing_step_learning
  std::int32_t run = 0;
  std::uint64_t seed = 0;   ///< derived from the campaign seed, controller and run
  std::int32_t pushes = 400;
  /// Folder name of the job's records inside a campaign's output (`jobs/<name>`).
  std::string name() const { return controller + "-run" + std::to_string(run); }
};

struct Shard {
  int index = 0, count = 1;  ///< shard `index` of `count`, 0-based
};

/// Parses "i/N" (1-based i as users write it, e.g. "2/4"); throws std::invalid_argument with the fix.
Shard parse_shard(const std::string& text);

/// Seed of one job: a SplitMix64 hash of the campaign seed, controller index and run.
std::uint64_t job_seed(std::uint64_t campaign_seed, std::size_t controller_index, int run);

/// All jobs of a campaign (controllers x runs, in canonical controller order, run-major),
/// restricted to `shard`. Throws std::invalid_argument for an unknown controller name.
std::vector<PushJobSpec> plan_push_jobs(const std::vector<std::string>& controllers, int runs,
                                        int pushes, std::uint64_t campaign_seed, Shard shard);

/// Finds every job folder (one holding pushes.csv) below each of `roots`.
std::vector<std::filesystem::path> find_job_folders(const std::vector<std::filesystem::path>& roots);

}  // namespace capstep::sim
