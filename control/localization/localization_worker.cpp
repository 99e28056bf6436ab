#include "control/localization/localization_worker.hpp"

#include "rt/allocation_counter.hpp"

namespace capstep::control {

LocalizationWorker::LocalizationWorker(const LocalizationModel& model, std::uint64_t seed,
                                       std::size_t capacity, std::chrono::microseconds idle_sleep)
    : model_(model), data_(model, seed), inputs_(capacity), idle_sleep_(idle_sleep) {}

LocalizationWorker::~LocalizationWorker() { stop(); }

void LocalizationWorker::start() {
  if (thread_.joinable()) return;
  stop_.store(false, std::memory_order_release);
  thread_ = std::thread([this] { run(); });
}

void LocalizationWorker::stop() {
  if (!thread_.joinable()) return;
  stop_.store(true, std::memory_order_release);
  thread_.join();
}

void LocalizationWorker::run() noexcept {
  bool warm = false;
  std::uint64_t allocations_at_warmup = 0;
  for (;;) {
    // Drain before honouring stop, so every queued input is processed.
    if (!inputs_.try_pop(current_)) {
      if (stop_.load(std::memory_order_acquire)) break;
      std::this_thread::sleep_for(idle_sleep_);
      continue;
    }
    update_localization(model_, data_, current_);
    estimates_.write(data_.estimate);
    if (!warm) {
      warm = true;
      allocations_at_warmup = rt::thread_allocation_count();
    } else {
      allocations_.store(rt::thread_allocation_count() - allocations_at_warmup,
                         std::memory_order_release);
    }
    updates_.fetch_add(1, std::memory_order_acq_rel);
  }
}

}  // namespace capstep::control
