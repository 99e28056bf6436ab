#pragma once
/// Bounded single-producer / single-consumer ring (after rigtorp/SPSCQueue).
///
/// Contract:
/// - Exactly one producer thread calls try_push/try_emplace and exactly one consumer thread calls
///   try_pop/front/pop. Any thread may call capacity(), size_approx() and dropped().
/// - Capacity is a power of two, fixed at construction (the only allocation); every slot is usable.
/// - try_push never blocks and never allocates: when the ring is full it returns false and counts
///   one drop (dropped()). try_pop returns false when empty. Both are wait-free.
/// - Ordering: the producer publishes a slot with a release store of its index and the consumer
///   acquires it (and vice versa for freeing slots), so the element is fully visible on weakly
///   ordered CPUs (ARM) too, not only on x86.
/// - Layout: producer and consumer indices live on separate cache lines, each beside a cached copy
///   of the opposite index, so the hot path touches the shared line only when the cache runs out.
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <new>
#include <stdexcept>
#include <type_traits>
#include <utility>

namespace capstep::rt {

/// Cache-line size assumed for padding (x86-64 and most ARMv8 cores).
inline constexpr std::size_t kCacheLine = 64;

template <typename T>
class SpscRing {
  static_assert(std::is_nothrow_destructible_v<T>);
  static_assert(std::atomic<std::size_t>::is_always_lock_free);
  static_assert(std::atomic<std::uint64_t>::is_always_lock_free);

 public:
  /// Allocates `capacity` slots; throws std::invalid_argument unless it is a power of two >= 1.
  explicit SpscRing(std::size_t capacity)
      : mask_(capacity - 1),
        slots_(static_cast<Slot*>(
            ::operator new[](storage_bytes(capacity), std::align_val_t{kAlign}))) {
    if (capacity == 0 || (capacity & (capacity - 1)) != 0) {
      ::operator delete[](slots_, std::align_val_t{kAlign});
      throw std::invalid_argument("SpscRing capacity must be a power of two >= 1");
    }
  }
  ~SpscRing() {
    while (try_pop_destroy()) {
    }
    ::operator delete[](slots_, std::align_val_t{kAlign});
  }
  SpscRing(const SpscRing&) = delete;
  SpscRing& operator=(const SpscRing&) = delete;

  /// Producer: constructs an element in place; false (and one counted drop) when full.
  template <typename... Args>
  bool try_emplace(Args&&... args) noexcept(std::is_nothrow_constructible_v<T, Args&&...>) {
    const std::size_t head = producer_.head.load(std::memory_order_relaxed);
    if (head - producer_.tail_cache > mask_) {
      producer_.tail_cache = consumer_.tail.load(std::memory_order_acquire);
      if (head - producer_.tail_cache > mask_) {
        producer_.drops.store(producer_.drops.load(std::memory_order_relaxed) + 1,
                              std::memory_order_relaxed);
        return false;
      }
    }
    ::new (static_cast<void*>(&slots_[head & mask_])) T(std::forward<Args>(args)...);
    producer_.head.store(head + 1, std::memory_order_release);
    return true;
  }
  bool try_push(const T& value) noexcept(std::is_nothrow_copy_constructible_v<T>) {
    return try_emplace(value);
  }
  bool try_push(T&& value) noexcept(std::is_nothrow_move_constructible_v<T>) {
    return try_emplace(std::move(value));
  }

  /// Consumer: the oldest element, or nullptr when empty. Valid until pop().
  T* front() noexcept {
    const std::size_t tail = consumer_.tail.load(std::memory_order_relaxed);
    if (tail == consumer_.head_cache) {
      consumer_.head_cache = producer_.head.load(std::memory_order_acquire);
      if (tail == consumer_.head_cache) return nullptr;
    }
    return std::launder(reinterpret_cast<T*>(&slots_[tail & mask_]));
  }
  /// Consumer: destroys the element returned by front(); precondition: front() != nullptr.
  void pop() noexcept {
    const std::size_t tail = consumer_.tail.load(std::memory_order_relaxed);
    std::launder(reinterpret_cast<T*>(&slots_[tail & mask_]))->~T();
    consumer_.tail.store(tail + 1, std::memory_order_release);
  }
  /// Consumer: moves the oldest element into `out`; false when empty.
  bool try_pop(T& out) noexcept(std::is_nothrow_move_assignable_v<T>) {
    T* item = front();
    if (item == nullptr) return false;
    out = std::move(*item);
    pop();
    return true;
  }

  std::size_t capacity() const noexcept { return mask_ + 1; }
  /// Elements queued right now as seen by the caller (exact only on the producer or consumer).
  std::size_t size_approx() const noexcept {
    const std::size_t tail = consumer_.tail.load(std::memory_order_acquire);
    const std::size_t head = producer_.head.load(std::memory_order_acquire);
    return head - tail;
  }
  /// Pushes refused because the ring was full (monotonic; readable from any thread).
  std::uint64_t dropped() const noexcept { return producer_.drops.load(std::memory_order_relaxed); }

 private:
  static constexpr std::size_t kAlign = alignof(T) > kCacheLine ? alignof(T) : kCacheLine;
  struct Slot {
    alignas(T) unsigned char bytes[sizeof(T)];
  };
  // Rounded up to whole cache lines so the last slot shares no line with a neighbour allocation.
  static std::size_t storage_bytes(std::size_t capacity) noexcept {
    const std::size_t bytes = (capacity == 0 ? 1 : capacity) * sizeof(Slot);
    return (bytes + kAlign - 1) / kAlign * kAlign;
  }
  bool try_pop_destroy() noexcept {
    if (front() == nullptr) return false;
    pop();
    return true;
  }

  // Producer line: written by the producer on every push; the consumer reads `head`.
  struct alignas(kCacheLine) Producer {
    std::atomic<std::size_t> head{0};
    std::size_t tail_cache = 0;
    std::atomic<std::uint64_t> drops{0};
  };
  // Consumer line: written by the consumer on every pop; the producer reads `tail`.
  struct alignas(kCacheLine) Consumer {
    std::atomic<std::size_t> tail{0};
    std::size_t head_cache = 0;
  };
  static_assert(sizeof(Producer) == kCacheLine && alignof(Producer) == kCacheLine);
  static_assert(sizeof(Consumer) == kCacheLine && alignof(Consumer) == kCacheLine);

  const std::size_t mask_;
  Slot* const slots_;
  Producer producer_;
  Consumer consumer_;  // alignas on both lines also pads the object to whole cache lines
};

}  // namespace capstep::rt
