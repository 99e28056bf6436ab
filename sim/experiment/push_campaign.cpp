#include "sim/experiment/push_campaign.hpp"

#include <algorithm>
#include <charconv>
#include <stdexcept>

#include "sim/experiment/push_report.hpp"

namespace capstep::sim {

Shard parse_shard(const std::string& text) {
  const auto slash = text.find('/');
  int i = 0, n = 0;
  const bool ok =
      slash != std::string::npos &&
      std::from_chars(text.data(), text.data() + slash, i).ptr == text.data() + slash &&
      std::from_chars(text.data() + slash + 1, text.data() + text.size(), n).ptr ==
          text.data() + text.size();
  if (!ok || n < 1 || i < 1 || i > n)
    throw std::invalid_argument("--shard '" + text +
                                "': expected i/N with 1 <= i <= N, e.g. --shard 2/4");
  return {i - 1, n};
}

std::uint64_t job_seed(std::uint64_t campaign_seed, std::size_t controller_index, int run) {
  auto mix = [](std::uint64_t z) {
    z += 0x9e3779b97f4a7c15ULL;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  };
  return mix(mix(mix(campaign_seed) ^ (controller_index + 1)) ^ static_cast<std::uint64_t>(run + 1));
}

std::vector<PushJobSpec> plan_push_jobs(const std::vector<std::string>& controllers, int runs,
                                        int pushes, std::uint64_t campaign_seed, Shard shard) {
  const auto& canon = canonical_controllers();
  std::vector<std::size_t> indices;
  for (const auto& c : controllers) {
    const auto it = std::find(canon.begin(), canon.end(), c);
    if (it == canon.end())
      throw std::invalid_argument("unknown controller '" + c +
                                  "': use open_loop, timing, timing_step or timing_step_learning");
    indices.push_back(static_cast<std::size_t>(it - canon.begin()));
  }
  std::sort(indices.begin(), indices.end());
  indices.erase(std::unique(indices.begin(), indices.end()), indices.end());
  std::vector<PushJobSpec> jobs;
  int k = 0;
  for (int run = 0; run < runs; ++run)
    for (std::size_t ci : indices) {
      if (k++ % shard.count != shard.index) continue;
      jobs.push_back({canon[ci], run, job_seed(campaign_seed, ci, run), pushes});
    }
  return jobs;
}

std::vector<std::filesystem::path> find_job_folders(const std::vector<std::filesystem::path>& roots) {
  std::vector<std::filesystem::path> out;
  for (const auto& root : roots) {
    if (!std::filesystem::exists(root))
      throw std::runtime_error(root.string() + ": no such directory (pass campaign output folders)");
    if (std::filesystem::exists(root / "pushes.csv")) out.push_back(root);
    for (const auto& e : std::filesystem::recursive_directory_iterator(root))
      if (e.is_directory() && std::filesystem::exists(e.path() / "pushes.csv")) out.push_back(e.path());
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

}  // namespace capstep::sim
