#include "drivers/dxl/packet_parser.hpp"

#include <cstring>

#include "drivers/dxl/crc.hpp"

namespace capstep::dxl {

std::size_t unstuff(const std::uint8_t* in, std::size_t n, std::uint8_t* out) noexcept {
  std::size_t o = 0;
  for (std::size_t i = 0; i < n; ++i) {
    out[o++] = in[i];
    if (i + 1 < n && in[i] == 0xFD && i >= 2 && in[i - 1] == 0xFF && in[i - 2] == 0xFF &&
        in[i + 1] == 0xFD) {
      ++i;  // skip the stuffed FD
    }
  }
  return o;
}

std::size_t PacketParser::feed(const std::uint8_t* data, std::size_t n) noexcept {
  if (head_ > 0 && (head_ == tail_ || tail_ + n > kBufferSize)) {
    std::memmove(buf_.data(), buf_.data() + head_, tail_ - head_);
    tail_ -= head_;
    head_ = 0;
  }
  const std::size_t room = kBufferSize - tail_;
  const std::size_t take = n < room ? n : room;
  if (take > 0) std::memcpy(buf_.data() + tail_, data, take);
  tail_ += take;
  counters_.overflow_bytes += n - take;
  return take;
}

bool PacketParser::next(Packet& out) noexcept {
  while (tail_ - head_ >= 4) {
    const std::uint8_t* p = buf_.data() + head_;
    const std::size_t avail = tail_ - head_;
    // Header search: FF FF FD not followed by FD.
    if (!(p[0] == 0xFF && p[1] == 0xFF && p[2] == 0xFD) || p[3] == 0xFD) {
      ++counters_.garbage_bytes;
      drop(1);
      continue;
    }
    if (avail < kHeaderSize) return false;
    const std::uint8_t id = p[4];
    const std::size_t length = static_cast<std::size_t>(p[5] | (p[6] << 8));
    const bool id_ok = id <= kMaxId || id == kBroadcastId;
    if (p[3] != 0x00 || !id_ok || length < 3 || length > max_length_) {
      ++counters_.bad_headers;
      drop(1);
      continue;
    }
    const std::size_t total = packet_size(length);
    if (avail < total) return false;
    const std::uint8_t inst = p[7];
    const std::uint16_t crc_rx = static_cast<std::uint16_t>(p[total - 2] | (p[total - 1] << 8));
    if (crc16(p, total - 2) != crc_rx) {
      ++counters_.crc_errors;
      crc_error_ids_[id >> 6] |= std::uint64_t{1} << (id & 63);
      drop(1);
      continue;
    }
    const bool is_status = inst == static_cast<std::uint8_t>(Instruction::status);
    if (is_status != (mode_ == Mode::status)) {
      ++counters_.foreign_packets;
      drop(total);
      continue;
    }
    if (is_status && length < 4) {  // a status packet always carries ERR
      ++counters_.bad_headers;
      drop(total);
      continue;
    }
    // Parameters: bytes 8 .. total-3; the Fast status format is not stuffed.
    const std::size_t n_params = total - 2 - 8;
    std::size_t n_out = 0;
    if (is_status && id == kBroadcastId) {
      std::memcpy(unstuffed_.data(), p + 8, n_params);
      n_out = n_params;
    } else {
      // Unstuff from INST on so a triple straddling INST/param 0 is handled; INST is never FF.
      n_out = unstuff(p + 8, n_params, unstuffed_.data());
      // A triple ending inside the params but starting before them cannot occur (INST != FF).
    }
    out.id = id;
    out.instruction = inst;
    out.raw = p;
    out.raw_size = total;
    if (is_status) {
      out.error = unstuffed_[0];
      out.data = unstuffed_.data() + 1;
      out.data_size = n_out - 1;
    } else {
      out.error = 0;
      out.data = unstuffed_.data();
      out.data_size = n_out;
    }
    ++counters_.packets;
    drop(total);
    return true;
  }
  return false;
}

}  // namespace capstep::dxl
