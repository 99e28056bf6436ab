// Fallback allocation counter for this test binary (see allocation_probe.hpp).
#include "tests/control/balance/allocation_probe.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <memory>
#include <new>

#ifdef CAPSTEP_LOCAL_ALLOCATION_PROBE
namespace {
thread_local std::uint64_t g_allocations = 0;

void* counted_alloc(std::size_t n) {
  ++g_allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* counted_aligned(std::size_t n, std::align_val_t a) {
  ++g_allocations;
  const auto al = static_cast<std::size_t>(a);
  if (void* p = std::aligned_alloc(al, (n + al - 1) / al * al)) return p;
  throw std::bad_alloc();
}
}  // namespace

std::uint64_t capstep::test::local_allocation_count() noexcept { return g_allocations; }

void* operator new(std::size_t n) { return counted_alloc(n); }
void* operator new[](std::size_t n) { return counted_alloc(n); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  ++g_allocations;
  return std::malloc(n ? n : 1);
}
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept {
  ++g_allocations;
  return std::malloc(n ? n : 1);
}
void* operator new(std::size_t n, std::align_val_t a) { return counted_aligned(n, a); }
void* operator new[](std::size_t n, std::align_val_t a) { return counted_aligned(n, a); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
#endif

namespace {

// The probe itself must see allocations, or every "0 allocations" test would pass vacuously.
TEST(AllocationProbe, CountsHeapAllocations) {
  capstep::test::AllocationScope scope;
  auto p = std::make_unique<int>(3);
  EXPECT_GE(scope.allocations(), 1u);
  EXPECT_EQ(*p, 3);
}

}  // namespace
