#pragma once
/// Per-thread heap allocation counter: proves that a loop allocates nothing after warm-up.
///
/// How it counts (chosen at compile time of rt/allocation_counter.cpp):
/// - Normal builds on glibc: the global operator new/delete (every variant: plain, array,
///   nothrow, aligned, sized) are replaced, and malloc, calloc, realloc, reallocarray, free,
///   posix_memalign, aligned_alloc, memalign, valloc and pvalloc are interposed and forwarded to
///   glibc's __libc_* entry points. Every allocation made by any code in the process (libstdc++,
///   Eigen, yaml-cpp, glibc itself) is counted on the calling thread.
/// - ASan/TSan builds: the sanitizer owns malloc and operator new, so nothing is replaced; the
///   counter registers the sanitizer allocator hooks (__sanitizer_install_malloc_and_free_hooks),
///   which see the same calls (operator new and the malloc family alike).
/// The replacements live in the same translation unit as the accessors below, so any binary that
/// calls them links the replacements out of the static library too.
///
/// Because the archive member also defines operator new, every binary that links capstep_rt and
/// allocates gets these replacements, process-wide.
/// Cost: one thread-local increment per allocation; no locks, no allocation, safe in signal
/// handlers and in the loop.
#include <cstdint>

namespace capstep::rt {

/// Heap allocations (new, new[], malloc, calloc, realloc, aligned variants) made by this thread.
std::uint64_t thread_allocation_count() noexcept;
/// Heap releases (delete, free of a non-null pointer) made by this thread.
std::uint64_t thread_deallocation_count() noexcept;
/// True when counting is active in this build (false only on a platform without either method).
bool allocation_counting_active() noexcept;
/// "operator new + malloc interposition" or "sanitizer allocator hooks": for reports.
const char* allocation_counting_method() noexcept;

/// Counts the calling thread's allocations between construction and the query.
/// Use: `AllocationScope scope; loop_body(); EXPECT_EQ(scope.allocations(), 0);`
class AllocationScope {
 public:
  AllocationScope() noexcept
      : allocations_at_start_(thread_allocation_count()),
        deallocations_at_start_(thread_deallocation_count()) {}
  /// Allocations by this thread since construction.
  std::uint64_t allocations() const noexcept {
    return thread_allocation_count() - allocations_at_start_;
  }
  /// Deallocations by this thread since construction.
  std::uint64_t deallocations() const noexcept {
    return thread_deallocation_count() - deallocations_at_start_;
  }
  /// Restarts the count from now.
  void reset() noexcept { *this = AllocationScope(); }

 private:
  std::uint64_t allocations_at_start_;
  std::uint64_t deallocations_at_start_;
};

}  // namespace capstep::rt
