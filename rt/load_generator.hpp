#pragma once
/// Background load for latency measurements (cyclictest's "run it under stress"): threads at the
/// default scheduler beside the loop. Kinds: busy (pure ALU spin), alloc (malloc/free churn of
/// mixed sizes), memory (streams a 64 MiB buffer to evict caches and load the memory bus).
#include <atomic>
#include <memory>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

namespace capstep::rt {

enum class LoadKind { busy, alloc, memory };

/// Parses "busy", "alloc", "memory" (comma separated, e.g. "busy,memory"); throws
/// std::invalid_argument naming the unknown word and the valid ones.
std::vector<LoadKind> parse_load_kinds(std::string_view text);
const char* to_string(LoadKind kind) noexcept;

class LoadGenerator {
 public:
  /// Starts one thread per kind, `threads_per_kind` times.
  explicit LoadGenerator(const std::vector<LoadKind>& kinds, int threads_per_kind = 1);
  ~LoadGenerator();  ///< stops and joins
  LoadGenerator(const LoadGenerator&) = delete;
  LoadGenerator& operator=(const LoadGenerator&) = delete;
  void stop() noexcept;
  /// Work units done so far (proof the load actually ran).
  std::uint64_t work_done() const noexcept { return work_.load(std::memory_order_relaxed); }

 private:
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> work_{0};
  std::vector<std::thread> threads_;
};

}  // namespace capstep::rt
