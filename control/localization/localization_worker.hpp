#pragma once
/// The localization's thread: a behaviour-priority thread (the default SCHED_OTHER policy, below
/// the loop's SCHED_FIFO) that takes LocalizationInputs from an SPSC ring and publishes each
/// update's LocalizationEstimate to a latest-value mailbox the behaviours read.
///
/// Contract:
/// - Exactly one producer thread calls try_submit (wait-free; false when the ring is full, and
///   the producer then chains its odometry into the next input, motion_model.hpp chain()).
/// - Any thread reads estimates() (rt::Mailbox: never blocks the worker).
/// - The worker drains the ring in order; while it is empty it sleeps `idle_sleep` (no busy wait
///   on a shared core). Nothing in its loop allocates after its first update: the count of its
///   allocations since then is published (allocations_since_warmup()).
#include <atomic>
#include <chrono>
#include <cstdint>
#include <thread>

#include "control/localization/particle_filter.hpp"
#include "rt/mailbox.hpp"
#include "rt/spsc_ring.hpp"

namespace capstep::control {

class LocalizationWorker {
 public:
  /// Allocates the filter's data and the ring (`capacity` inputs, a power of two).
  LocalizationWorker(const LocalizationModel& model, std::uint64_t seed, std::size_t capacity = 16,
                     std::chrono::microseconds idle_sleep = std::chrono::microseconds(1000));
  ~LocalizationWorker();
  LocalizationWorker(const LocalizationWorker&) = delete;
  LocalizationWorker& operator=(const LocalizationWorker&) = delete;

  /// Spreads the particles around `pose` (a known start; the constructor spreads them over the
  /// whole field). Only before start().
  void init_around(const FieldPose& pose, double sigma_xy_m, double sigma_theta_rad) noexcept {
    control::init_around(model_, data_, pose, sigma_xy_m, sigma_theta_rad);
  }
  /// Starts the thread (once).
  void start();
  /// Processes what is queued, then stops and joins (also done by the destructor).
  void stop();

  /// Producer: queues one input; false when the ring is full.
  bool try_submit(const LocalizationInput& input) noexcept { return inputs_.try_push(input); }
  /// The latest estimate.
  const rt::Mailbox<LocalizationEstimate>& estimates() const noexcept { return estimates_; }
  /// Updates done so far.
  std::uint64_t updates() const noexcept { return updates_.load(std::memory_order_acquire); }
  /// Heap allocations of the worker thread after its first update (0 is the promise).
  std::uint64_t allocations_since_warmup() const noexcept {
    return allocations_.load(std::memory_order_acquire);
  }
  /// Inputs the producer could not queue.
  std::uint64_t dropped() const noexcept { return inputs_.dropped(); }
  /// The filter's data: only while the worker is stopped.
  const LocalizationData& data() const noexcept { return data_; }

 private:
  void run() noexcept;

  const LocalizationModel& model_;
  LocalizationData data_;
  rt::SpscRing<LocalizationInput> inputs_;
  rt::Mailbox<LocalizationEstimate> estimates_;
  LocalizationInput current_{};
  std::chrono::microseconds idle_sleep_;
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> updates_{0};
  std::atomic<std::uint64_t> allocations_{0};
  std::thread thread_;
};

}  // namespace capstep::control
