// Duration parsing for command lines: units, plain numbers in the caller's unit, clear errors.
#include "rt/duration.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

namespace capstep::rt {
namespace {

TEST(RtDuration, ParsesUnitsAndPlainNumbers) {
  EXPECT_EQ(parse_duration_ns("1ms", 1000, "--period"), 1'000'000);
  EXPECT_EQ(parse_duration_ns("500us", 1000, "--period"), 500'000);
  EXPECT_EQ(parse_duration_ns("1000", 1000, "--period"), 1'000'000);  // plain: us
  EXPECT_EQ(parse_duration_ns("30s", 1'000'000'000, "--duration"), 30'000'000'000);
  EXPECT_EQ(parse_duration_ns("2.5s", 1'000'000'000, "--duration"), 2'500'000'000);
  EXPECT_EQ(parse_duration_ns("30", 1'000'000'000, "--duration"), 30'000'000'000);
  EXPECT_EQ(parse_duration_ns("250ns", 1, "x"), 250);
  EXPECT_EQ(parse_duration_ns("1min", 1, "x"), 60'000'000'000);
  EXPECT_EQ(parse_duration_ns("0", 1000, "--period"), 0);  // zero is parsed; callers reject it
}

TEST(RtDuration, RejectsGarbageNamingTheOption) {
  for (const char* bad : {"", "ms", "1xs", "-5ms", "1 ms", "1.2.3s", "abc"}) {
    try {
      parse_duration_ns(bad, 1000, "--period");
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("--period"), std::string::npos);
      EXPECT_NE(std::string(e.what()).find("e.g. 1ms"), std::string::npos);
    }
  }
}

TEST(RtDuration, FormatsForReports) {
  EXPECT_EQ(format_duration(1'000'000), "1 ms");
  EXPECT_EQ(format_duration(500'000), "500 us");
  EXPECT_EQ(format_duration(30'000'000'000), "30 s");
  EXPECT_EQ(format_duration(250), "250 ns");
}

}  // namespace
}  // namespace capstep::rt
