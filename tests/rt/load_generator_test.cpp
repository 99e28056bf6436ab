// LoadGenerator: parses kinds with clear errors and really runs its threads.
#include "rt/load_generator.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <stdexcept>
#include <thread>

namespace capstep::rt {
namespace {

TEST(RtLoadGenerator, ParsesKindsAndRejectsUnknown) {
  const auto kinds = parse_load_kinds("busy,memory");
  ASSERT_EQ(kinds.size(), 2U);
  EXPECT_EQ(kinds[0], LoadKind::busy);
  EXPECT_EQ(kinds[1], LoadKind::memory);
  try {
    parse_load_kinds("busy,disk");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'disk'"), std::string::npos);
  }
}

TEST(RtLoadGenerator, ThreadsDoWorkAndStop) {
  LoadGenerator load(parse_load_kinds("busy,alloc"));
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(2);
  while (load.work_done() < 4 && std::chrono::steady_clock::now() < until)
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  load.stop();
  EXPECT_GE(load.work_done(), 4U);
}

}  // namespace
}  // namespace capstep::rt
