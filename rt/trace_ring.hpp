#pragma once
/// A fixed-capacity ring of trivially copyable records for timing traces: every slot is
/// allocated at construction, push() copies into the next slot and overwrites the oldest once
/// full, so recording is safe in the loop (no allocation, no lock, no I/O). Single writer; read
/// the records only after the writer has stopped (there is no synchronisation).
#include <cstdint>
#include <type_traits>
#include <vector>

namespace capstep::rt {

template <class Record>
class TraceRing {
  static_assert(std::is_trivially_copyable_v<Record>, "records are copied in the loop");

 public:
  /// Allocates `capacity` slots (at least one). Not loop-safe.
  explicit TraceRing(std::size_t capacity) : slots_(capacity > 0 ? capacity : 1) {}

  /// Stores a copy of `record`. Loop function.
  void push(const Record& record) noexcept {
    slots_[static_cast<std::size_t>(pushed_ % slots_.size())] = record;
    ++pushed_;
  }
  /// Records pushed so far (kept or overwritten).
  std::uint64_t pushed() const noexcept { return pushed_; }
  /// Records kept: min(pushed(), capacity).
  std::size_t size() const noexcept {
    return pushed_ < slots_.size() ? static_cast<std::size_t>(pushed_) : slots_.size();
  }
  /// The k-th oldest record kept (k < size()).
  const Record& at(std::size_t k) const noexcept {
    const std::uint64_t first = pushed_ - size();
    return slots_[static_cast<std::size_t>((first + k) % slots_.size())];
  }

 private:
  std::vector<Record> slots_;
  std::uint64_t pushed_ = 0;
};

}  // namespace capstep::rt
