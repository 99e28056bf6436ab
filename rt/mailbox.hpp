#pragma once
/// Latest-value mailbox: one writer publishes snapshots of a trivially copyable T, any number of
/// readers copy the newest one (a seqlock whose payload is copied through relaxed atomics).
///
/// Contract:
/// - Exactly one writer thread calls write(). write() is wait-free: it never waits for readers
///   and never fails; a newer write simply replaces the older value.
/// - Any thread may call try_read()/read()/version(). A reader never sees a torn value: it
///   retries while a write overlaps its copy. try_read() bounds the retries (use it on the loop
///   thread); read() retries until it succeeds (use it off the loop).
/// - Suited to a writer that publishes once per cycle: against a writer that rewrites back to
///   back (no gap between writes), a reader may fail every bounded attempt (measured in
///   tests/bench/rt_channels_bench.cpp); use SpscRing when every value must arrive.
/// - No allocation, no lock, no syscall. Storage is inline (sizeof(T) rounded up to 8 bytes).
/// - Memory ordering follows Boehm, "Can seqlocks get along with programming language memory
///   models?" (MSPC 2012): every payload word is a relaxed std::atomic, the writer's odd sequence
///   store is ordered before its payload stores by a release fence, the reader's payload loads are
///   ordered before its second sequence load by an acquire fence. This is correct on ARM and free
///   of data races in the C++ model, so ThreadSanitizer stays clean.
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <type_traits>

#include "rt/spsc_ring.hpp"  // kCacheLine

namespace capstep::rt {

/// Spin-wait hint (x86 PAUSE, ARM YIELD): lets the sibling hyperthread run and saves power.
inline void cpu_relax() noexcept {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#elif defined(__aarch64__) || defined(__arm__)
  asm volatile("yield" ::: "memory");
#endif
}

template <typename T>
class Mailbox {
  static_assert(std::is_trivially_copyable_v<T>, "Mailbox<T> copies T bytewise");
  static_assert(std::atomic<std::uint64_t>::is_always_lock_free);

 public:
  Mailbox() noexcept = default;
  Mailbox(const Mailbox&) = delete;
  Mailbox& operator=(const Mailbox&) = delete;

  /// Writer: publishes `value` (wait-free).
  void write(const T& value) noexcept {
    const std::uint64_t seq = seq_.load(std::memory_order_relaxed);
    seq_.store(seq + 1, std::memory_order_relaxed);  // odd: write in progress
    std::atomic_thread_fence(std::memory_order_release);
    const auto* bytes = reinterpret_cast<const unsigned char*>(&value);
    for (std::size_t i = 0; i < kWords; ++i) {
      std::uint64_t word = 0;
      std::memcpy(&word, bytes + i * 8, chunk(i));
      words_[i].store(word, std::memory_order_relaxed);
    }
    seq_.store(seq + 2, std::memory_order_release);  // even: value complete
  }

  /// Reader: copies the newest value into `out` and returns its version (1 for the first write,
  /// 2 for the second, ...); returns 0 when nothing was written yet (then `out` is untouched) or
  /// when `max_attempts` copies all overlapped a write.
  std::uint64_t try_read(T& out, int max_attempts = 16) const noexcept {
    std::uint64_t buffer[kWords];
    for (int attempt = 0; attempt < max_attempts; ++attempt) {
      const std::uint64_t seq0 = seq_.load(std::memory_order_acquire);
      if (seq0 == 0) return 0;
      if (seq0 & 1U) {
        cpu_relax();
        continue;
      }
      for (std::size_t i = 0; i < kWords; ++i)
        buffer[i] = words_[i].load(std::memory_order_relaxed);
      std::atomic_thread_fence(std::memory_order_acquire);
      if (seq_.load(std::memory_order_relaxed) == seq0) {
        std::memcpy(&out, buffer, sizeof(T));
        return seq0 / 2;
      }
    }
    return 0;
  }

  /// Reader: like try_read but retries until a consistent copy is made (returns 0 only when
  /// nothing was written yet). Not for the loop thread: a busy writer could delay it.
  std::uint64_t read(T& out) const noexcept {
    for (;;) {
      if (version() == 0) return 0;
      if (const std::uint64_t v = try_read(out, 64); v != 0) return v;
    }
  }

  /// Number of completed writes so far (readers use it to tell whether a value is new).
  std::uint64_t version() const noexcept { return seq_.load(std::memory_order_acquire) / 2; }

 private:
  static constexpr std::size_t kWords = (sizeof(T) + 7) / 8;
  static constexpr std::size_t chunk(std::size_t i) noexcept {
    return (i + 1) * 8 <= sizeof(T) ? 8 : sizeof(T) - i * 8;
  }

  alignas(kCacheLine) std::atomic<std::uint64_t> seq_{0};
  alignas(kCacheLine) std::atomic<std::uint64_t> words_[kWords]{};
};

}  // namespace capstep::rt
