#pragma once
// Message counts for the two-thread stress tests: 1e7 everywhere (ThreadSanitizer included); only
// the SensorFrame-size mailbox test scales down under TSan, where each 8-byte word is a tracked
// atomic access.
#include <cstdint>

#if defined(__has_feature)
#if __has_feature(thread_sanitizer)
#define CAPSTEP_TEST_TSAN 1
#endif
#endif
#if defined(__SANITIZE_THREAD__)
#define CAPSTEP_TEST_TSAN 1
#endif

namespace capstep::rt::test {

inline constexpr std::uint64_t kStressMessages = 10'000'000;
#ifdef CAPSTEP_TEST_TSAN
inline constexpr std::uint64_t kLargePayloadMessages = 500'000;
#else
inline constexpr std::uint64_t kLargePayloadMessages = 2'000'000;
#endif

/// Payload word `i` of message `n`: a mix no torn copy of two messages can reproduce.
constexpr std::uint64_t payload_word(std::uint64_t n, std::uint64_t i) noexcept {
  std::uint64_t x = n * 0x9E3779B97F4A7C15ULL + i * 0xBF58476D1CE4E5B9ULL + 1;
  x ^= x >> 31;
  return x * 0x94D049BB133111EBULL;
}

}  // namespace capstep::rt::test
