#include "sim/experiment/process_pool.hpp"

#include <gtest/gtest.h>

#include <csignal>
#include <filesystem>
#include <fstream>

namespace capstep::sim {
namespace {

TEST(ProcessPool, RunsEveryJobInItsOwnProcessAndKeepsOrder) {
  const auto dir = std::filesystem::temp_directory_path() / "capstep_pool_test";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  std::vector<PoolJob> jobs;
  for (int i = 0; i < 5; ++i)
    jobs.push_back({"job" + std::to_string(i), 3, [i, dir](const auto& report) {
                      for (std::uint64_t k = 1; k <= 3; ++k) report(k);
                      std::ofstream(dir / std::to_string(i)) << getpid();
                      return i == 3 ? 7 : 0;
                    }});
  const auto results = run_process_pool(jobs, 2, false);
  ASSERT_EQ(results.size(), 5u);
  for (int i = 0; i < 5; ++i) {
    EXPECT_EQ(results[i].name, "job" + std::to_string(i));
    EXPECT_EQ(results[i].exit_status, i == 3 ? 7 : 0);
    pid_t child = 0;
    std::ifstream(dir / std::to_string(i)) >> child;
    EXPECT_NE(child, getpid());  // ran in a worker process
  }
  std::filesystem::remove_all(dir);
}

TEST(ProcessPool, ReportsACrashedWorkerWithItsSignal) {
  std::vector<PoolJob> jobs{{"crash", 1, [](const auto&) {
                               std::raise(SIGABRT);
                               return 0;
                             }},
                            {"ok", 1, [](const auto&) { return 0; }}};
  const auto results = run_process_pool(jobs, 2, false);
  EXPECT_EQ(results[0].exit_status, 128 + SIGABRT);
  EXPECT_EQ(results[1].exit_status, 0);
}

}  // namespace
}  // namespace capstep::sim
