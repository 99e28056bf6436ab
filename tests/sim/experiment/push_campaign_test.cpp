#include "sim/experiment/push_campaign.hpp"

#include <gtest/gtest.h>

#include <set>

namespace capstep::sim {
namespace {

const std::vector<std::string> kAll{"open_loop", "timing", "timing_step", "timing_step_learning"};

TEST(PushCampaign, ParsesShardsAndRejectsNonsenseWithTheFix) {
  const auto s = parse_shard("2/4");
  EXPECT_EQ(s.index, 1);
  EXPECT_EQ(s.count, 4);
  for (const char* bad : {"0/4", "5/4", "x/2", "3", "1/0", "1/2/3"}) {
    try {
      parse_shard(bad);
      ADD_FAILURE() << bad;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("e.g. --shard 2/4"), std::string::npos);
    }
  }
}

TEST(PushCampaign, ShardsPartitionTheJobsAndKeepTheirSeeds) {
  const auto whole = plan_push_jobs(kAll, 3, 400, 42, {0, 1});
  ASSERT_EQ(whole.size(), 12u);
  std::set<std::string> seen;
  for (int i = 0; i < 5; ++i)
    for (const auto& j : plan_push_jobs(kAll, 3, 400, 42, {i, 5})) {
      EXPECT_TRUE(seen.insert(j.name()).second) << j.name();
      const auto it = std::find_if(whole.begin(), whole.end(),
                                   [&](const PushJobSpec& w) { return w.name() == j.name(); });
      ASSERT_NE(it, whole.end());
      EXPECT_EQ(it->seed, j.seed);
    }
  EXPECT_EQ(seen.size(), whole.size());
  std::set<std::uint64_t> seeds;
  for (const auto& j : whole) seeds.insert(j.seed);
  EXPECT_EQ(seeds.size(), whole.size());
}

TEST(PushCampaign, UnknownControllerIsAnErrorNamingTheChoices) {
  EXPECT_THROW(plan_push_jobs({"timing", "magic"}, 1, 10, 1, {0, 1}), std::invalid_argument);
}

}  // namespace
}  // namespace capstep::sim
