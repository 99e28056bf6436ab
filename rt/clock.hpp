#pragma once
/// CLOCK_MONOTONIC in integer nanoseconds: the one time base of the loop, the drivers' I/O
/// deadlines and the logs. Safe in the loop (vDSO call, no allocation).
#include <cerrno>
#include <cstdint>
#include <ctime>

namespace capstep::rt {

inline constexpr std::int64_t kNsPerSec = 1'000'000'000;
inline constexpr std::int64_t kNsPerMs = 1'000'000;
inline constexpr std::int64_t kNsPerUs = 1'000;

/// Current CLOCK_MONOTONIC time in ns.
inline std::int64_t monotonic_now_ns() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * kNsPerSec + ts.tv_nsec;
}

inline timespec to_timespec(std::int64_t t_ns) noexcept {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(t_ns / kNsPerSec);
  ts.tv_nsec = static_cast<long>(t_ns % kNsPerSec);
  return ts;
}

inline std::int64_t from_timespec(const timespec& ts) noexcept {
  return static_cast<std::int64_t>(ts.tv_sec) * kNsPerSec + ts.tv_nsec;
}

}  // namespace capstep::rt

namespace capstep::rt {

/// Sleeps until the absolute CLOCK_MONOTONIC time `t_ns` (clock_nanosleep TIMER_ABSTIME),
/// resuming after signal interruptions, so the deadline never shifts. Returns at once if `t_ns`
/// has passed. Safe in the loop.
inline void sleep_until_ns(std::int64_t t_ns) noexcept {
  const timespec ts = to_timespec(t_ns);
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

/// The real clock for rt::run_schedule (rt/deadline_schedule.hpp).
struct MonotonicClock {
  std::int64_t now() const noexcept { return monotonic_now_ns(); }
  void sleep_until(std::int64_t t_ns) const noexcept { sleep_until_ns(t_ns); }
};

}  // namespace capstep::rt
