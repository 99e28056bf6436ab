// The plot series of a long run: bounded, evenly spaced over the whole run, the first row kept.
#include "tools/process/decimating_series.hpp"

#include <gtest/gtest.h>

#include <algorithm>

namespace capstep::tools {
namespace {

TEST(DecimatingSeries, KeepsEveryRowUntilFull) {
  DecimatingSeries<2> s(10);
  for (int i = 0; i < 10; ++i) s.push({double(i), 2.0 * i});
  ASSERT_EQ(s.size(), 10u);
  EXPECT_EQ(s.stride(), 1u);
  for (std::size_t i = 0; i < 10; ++i) {
    EXPECT_EQ(s.column(0)[i], double(i));
    EXPECT_EQ(s.column(1)[i], 2.0 * double(i));
  }
}

TEST(DecimatingSeries, StaysBoundedAndEvenlySpacedOverAnyLength) {
  for (const std::size_t capacity : {4u, 10u, 1000u}) {
    for (const int n : {11, 1000, 123457}) {
      DecimatingSeries<1> s(capacity);
      for (int i = 0; i < n; ++i) s.push({double(i)});
      ASSERT_LE(s.size(), capacity);
      ASSERT_GE(s.size(), std::min<std::size_t>(std::size_t(n), capacity / 2)) << capacity << " " << n;
      const auto& t = s.column(0);
      EXPECT_EQ(t.front(), 0.0);
      for (std::size_t i = 1; i < t.size(); ++i)
        EXPECT_EQ(t[i] - t[i - 1], double(s.stride())) << "capacity " << capacity << " n " << n;
      EXPECT_GT(t.back() + double(s.stride()), double(n - 1));  // reaches the end of the run
    }
  }
}

TEST(DecimatingSeries, OddCapacityIsRoundedUp) {
  DecimatingSeries<1> s(5);
  for (int i = 0; i < 100; ++i) s.push({double(i)});
  EXPECT_LE(s.size(), 6u);
  for (std::size_t i = 1; i < s.size(); ++i)
    EXPECT_EQ(s.column(0)[i] - s.column(0)[i - 1], double(s.stride()));
}

}  // namespace
}  // namespace capstep::tools
