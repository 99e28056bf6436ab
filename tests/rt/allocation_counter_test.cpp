// The allocation counter must catch an allocation planted in a loop body, whatever its source
// (std::vector growth, a std::string beyond the small-string buffer, malloc, aligned new), count
// per thread, and stay at zero for a body that allocates nothing.
#include "rt/allocation_counter.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <new>
#include <string>
#include <thread>
#include <vector>

namespace capstep::rt {
namespace {

// Keeps the optimizer from eliding an allocation whose result is otherwise unused.
template <typename T>
void escape(T* p) {
  asm volatile("" : : "g"(p) : "memory");
}

TEST(RtAllocationCounter, CountingIsActive) {
  EXPECT_TRUE(allocation_counting_active()) << allocation_counting_method();
}

TEST(RtAllocationCounter, CatchesVectorPushBackInLoopBody) {
  std::vector<int> v;
  AllocationScope scope;
  for (int i = 0; i < 100; ++i) {
    v.push_back(i);  // planted: growth reallocates
    escape(v.data());
  }
  EXPECT_GT(scope.allocations(), 0U);
  EXPECT_GT(scope.deallocations(), 0U);
}

TEST(RtAllocationCounter, CatchesLongStringInLoopBody) {
  AllocationScope scope;
  for (int i = 0; i < 10; ++i) {
    std::string name = "left_hip_pitch_joint_position_goal";  // > 15 chars: heap
    name += std::to_string(i);
    escape(name.data());
  }
  EXPECT_GE(scope.allocations(), 10U);
}

TEST(RtAllocationCounter, CatchesMallocCallocRealloc) {
  AllocationScope scope;
  void* a = std::malloc(64);
  escape(a);
  void* b = std::calloc(4, 16);
  escape(b);
  a = std::realloc(a, 4096);
  escape(a);
  std::free(a);
  std::free(b);
  EXPECT_GE(scope.allocations(), 3U);
  EXPECT_GE(scope.deallocations(), 2U);
}

TEST(RtAllocationCounter, CatchesAlignedAndNothrowNew) {
  struct alignas(128) Wide {
    std::array<char, 128> bytes;
  };
  AllocationScope scope;
  auto wide = std::make_unique<Wide>();
  escape(wide.get());
  int* n = new (std::nothrow) int[8];
  escape(n);
  delete[] n;
  wide.reset();
  EXPECT_GE(scope.allocations(), 2U);
  EXPECT_GE(scope.deallocations(), 2U);
}

TEST(RtAllocationCounter, PreallocatedLoopBodyCountsZero) {
  std::vector<double> buffer;
  buffer.reserve(1000);
  AllocationScope scope;
  for (int i = 0; i < 1000; ++i) {
    buffer.push_back(i * 0.5);  // within reserved capacity
    escape(buffer.data());
  }
  buffer.clear();
  EXPECT_EQ(scope.allocations(), 0U);
  EXPECT_EQ(scope.deallocations(), 0U);
}

TEST(RtAllocationCounter, CountsArePerThread) {
  AllocationScope scope;
  std::uint64_t other_thread_allocations = 0;
  std::thread t([&] {
    AllocationScope inner;
    for (int i = 0; i < 50; ++i) {
      auto p = std::make_unique<std::array<char, 256>>();
      escape(p.get());
    }
    other_thread_allocations = inner.allocations();
  });
  const std::uint64_t before_join = scope.allocations();
  t.join();
  EXPECT_GE(other_thread_allocations, 50U);
  // Starting a thread may allocate on this thread (its state), but not the other thread's 50.
  EXPECT_LT(before_join, 50U);
}

}  // namespace
}  // namespace capstep::rt
