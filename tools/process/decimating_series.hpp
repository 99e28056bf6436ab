#pragma once
/// Time series for the run's plots with bounded memory: rows of a fixed number of columns are
/// kept at a stride; when `capacity` rows are held, every other row is dropped and the stride
/// doubles. So a run of any length keeps between capacity/2 and capacity rows spread evenly over
/// the whole run (a 1 h run at 100 Hz and 20000 rows plots at 0.2-0.4 s). Logger thread only,
/// not the loop: push() may allocate up to the capacity, reserved in the constructor.
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace capstep::tools {

template <std::size_t Columns>
class DecimatingSeries {
 public:
  /// `capacity` is rounded up to an even number of rows (at least 2).
  explicit DecimatingSeries(std::size_t capacity)
      : capacity_(capacity < 2 ? 2 : capacity + capacity % 2) {
    for (auto& c : columns_) c.reserve(capacity_);
  }

  /// Offers one row; kept when it falls on the current stride.
  void push(const std::array<double, Columns>& row) {
    if (offered_++ % stride_ != 0) return;
    if (columns_[0].size() == capacity_) halve();
    if ((offered_ - 1) % stride_ != 0) return;
    for (std::size_t c = 0; c < Columns; ++c) columns_[c].push_back(row[c]);
  }

  const std::vector<double>& column(std::size_t c) const noexcept { return columns_[c]; }
  std::size_t size() const noexcept { return columns_[0].size(); }
  std::uint64_t stride() const noexcept { return stride_; }  ///< offered rows per kept row

 private:
  void halve() {
    for (auto& col : columns_) {
      std::size_t w = 0;
      for (std::size_t r = 0; r < col.size(); r += 2) col[w++] = col[r];
      col.resize(w);
    }
    // The rows kept are now those at multiples of twice the stride; with an even capacity the
    // row being pushed is one of them.
    stride_ *= 2;
  }

  std::size_t capacity_;
  std::array<std::vector<double>, Columns> columns_;
  std::uint64_t stride_ = 1;
  std::uint64_t offered_ = 0;
};

}  // namespace capstep::tools
