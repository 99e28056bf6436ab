#pragma once
// Per-thread allocation counting for the loop-function tests. Uses rt/allocation_counter.hpp when
// the rt library provides it; otherwise allocation_probe_test.cpp replaces the global operator new
// for this test binary (the replacement switches itself off once rt's counter exists, so the two
// never collide).
#include <cstdint>

#if __has_include("rt/allocation_counter.hpp")
#include "rt/allocation_counter.hpp"
namespace capstep::test {
using AllocationScope = rt::AllocationScope;
}
#else
#define CAPSTEP_LOCAL_ALLOCATION_PROBE 1
namespace capstep::test {
std::uint64_t local_allocation_count() noexcept;
class AllocationScope {
 public:
  std::uint64_t allocations() const noexcept { return local_allocation_count() - start_; }

 private:
  std::uint64_t start_ = local_allocation_count();
};
}  // namespace capstep::test
#endif
