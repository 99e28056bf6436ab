#include "drivers/can/xsens.hpp"

#include <algorithm>
#include <cmath>

namespace capstep::can {

namespace {
std::int16_t be_i16(const std::uint8_t* p) noexcept {
  return static_cast<std::int16_t>(static_cast<std::uint16_t>((p[0] << 8) | p[1]));
}
std::uint16_t be_u16(const std::uint8_t* p) noexcept {
  return static_cast<std::uint16_t>((p[0] << 8) | p[1]);
}
std::uint32_t be_u32(const std::uint8_t* p) noexcept {
  return (static_cast<std::uint32_t>(p[0]) << 24) | (static_cast<std::uint32_t>(p[1]) << 16) |
         (static_cast<std::uint32_t>(p[2]) << 8) | p[3];
}
void vec3(const std::uint8_t* p, double scale, std::array<double, 3>& v) noexcept {
  for (int i = 0; i < 3; ++i) v[static_cast<std::size_t>(i)] = be_i16(p + 2 * i) * scale;
}
void put_i16(double counts, std::uint8_t* out) noexcept {
  const double c = std::clamp(std::round(counts), -32768.0, 32767.0);
  const auto v = static_cast<std::uint16_t>(static_cast<std::int16_t>(c));
  out[0] = static_cast<std::uint8_t>(v >> 8);
  out[1] = static_cast<std::uint8_t>(v & 0xFF);
}
}  // namespace

bool decode_into(const XsensIds& ids, const Frame& f, XsensSample& s,
                 std::uint32_t& bit) noexcept {
  if (f.can_id & (kErrFlag | kRtrFlag)) return false;
  const std::uint32_t id = f.can_id & ((f.can_id & kEffFlag) ? kEffMask : kSffMask);
  const std::uint8_t* d = f.data.data();
  const std::uint8_t n = f.len;
  auto need = [&](std::uint8_t len, std::uint32_t b) {
    bit = b;
    return n >= len;
  };
  if (id == ids.quaternion) {
    if (!need(8, field::kQuaternion)) return false;
    for (int i = 0; i < 4; ++i) s.quaternion_wxyz[static_cast<std::size_t>(i)] = be_i16(d + 2 * i) * kQuaternionScale;
  } else if (id == ids.euler) {
    if (!need(6, field::kEuler)) return false;
    vec3(d, kEulerScaleDeg, s.euler_deg);
  } else if (id == ids.rate_of_turn || id == ids.rate_of_turn_hr) {
    if (!need(6, field::kRateOfTurn)) return false;
    vec3(d, kRateScale, s.rate_of_turn_rad_s);
  } else if (id == ids.acceleration || id == ids.acceleration_hr) {
    if (!need(6, field::kAcceleration)) return false;
    vec3(d, kAccScale, s.acceleration_m_s2);
  } else if (id == ids.free_acceleration) {
    if (!need(6, field::kFreeAcceleration)) return false;
    vec3(d, kAccScale, s.free_acceleration_m_s2);
  } else if (id == ids.magnetic_field) {
    if (!need(6, field::kMagneticField)) return false;
    vec3(d, kMagScale, s.magnetic_field_au);
  } else if (id == ids.temperature) {
    if (!need(2, field::kTemperature)) return false;
    s.temperature_c = be_i16(d) * kTemperatureScale;
  } else if (id == ids.status_word) {
    if (!need(4, field::kStatusWord)) return false;
    s.status_word = be_u32(d);
  } else if (id == ids.delta_v) {
    if (!need(7, field::kDeltaV)) return false;
    const double scale = std::ldexp(1.0, -static_cast<int>(d[6]));
    vec3(d, scale, s.delta_v_m_s);
  } else if (id == ids.delta_q) {
    if (!need(8, field::kDeltaQ)) return false;
    for (int i = 0; i < 4; ++i) s.delta_q[static_cast<std::size_t>(i)] = be_i16(d + 2 * i) * kQuaternionScale;
  } else {
    bit = 0;
    return false;
  }
  return true;
}

void XsensDecoder::start_group() noexcept {
  if (pending_.fields != 0 && !delivered_) ++counters_.incomplete_samples;
  pending_.fields = 0;
  pending_.has_sample_time = false;
  pending_.has_group_counter = false;
  delivered_ = false;
  marker_time_seen_ = false;
  marker_counter_seen_ = false;
}

bool XsensDecoder::on_frame(const Frame& f) noexcept {
  ++counters_.frames;
  if (f.can_id & (kErrFlag | kRtrFlag)) return false;
  const std::uint32_t id = f.can_id & ((f.can_id & kEffFlag) ? kEffMask : kSffMask);
  const std::uint8_t* d = f.data.data();
  if (id == ids_.sample_time || id == ids_.group_counter) {
    const bool is_time = id == ids_.sample_time;
    if (f.len < (is_time ? 4 : 2)) {
      ++counters_.length_errors;
      return false;
    }
    // A marker starts a new sample unless it is the other marker of the same sample.
    const bool same_kind_seen = is_time ? marker_time_seen_ : marker_counter_seen_;
    if (pending_.fields != 0 || same_kind_seen) start_group();
    if (is_time) {
      pending_.sample_time_raw = be_u32(d);
      pending_.has_sample_time = true;
      marker_time_seen_ = true;
    } else {
      pending_.group_counter = be_u16(d);
      pending_.has_group_counter = true;
      marker_counter_seen_ = true;
    }
    return false;
  }
  if (id == ids_.error || id == ids_.warning) {
    if (f.len < 1) {
      ++counters_.length_errors;
      return false;
    }
    if (id == ids_.error) {
      ++counters_.error_messages;
      counters_.last_error_code = d[0];
    } else {
      ++counters_.warning_messages;
      counters_.last_warning_code = d[0];
    }
    return false;
  }
  if (id == ids_.utc) return false;  // not used by the loop
  std::uint32_t bit = 0;
  XsensSample scratch = pending_;
  if (!decode_into(ids_, f, scratch, bit)) {
    if (bit != 0)
      ++counters_.length_errors;
    else
      ++counters_.unknown_ids;
    return false;
  }
  if (pending_.fields & bit) {
    // A repeated field means the next sample began without (or after a lost) marker: never
    // mix two samples' fields into one.
    start_group();
    scratch.fields = 0;
  }
  pending_ = scratch;
  pending_.fields |= bit;
  pending_.rx_monotonic_ns = f.rx_monotonic_ns;
  pending_.rx_realtime_ns = f.rx_realtime_ns;
  if (!delivered_ && (pending_.fields & required_) == required_) {
    delivered_ = true;
    ready_ = pending_;
    ++counters_.samples;
    return true;
  }
  return false;
}

std::uint8_t encode_quaternion(const std::array<double, 4>& q, std::uint8_t* out) noexcept {
  for (int i = 0; i < 4; ++i) put_i16(q[static_cast<std::size_t>(i)] / kQuaternionScale, out + 2 * i);
  return 8;
}

std::uint8_t encode_euler(const std::array<double, 3>& e, std::uint8_t* out) noexcept {
  return encode_vector3(e, kEulerScaleDeg, out);
}

std::uint8_t encode_vector3(const std::array<double, 3>& v, double scale, std::uint8_t* out) noexcept {
  for (int i = 0; i < 3; ++i) put_i16(v[static_cast<std::size_t>(i)] / scale, out + 2 * i);
  return 6;
}

std::uint8_t encode_temperature(double c, std::uint8_t* out) noexcept {
  put_i16(c / kTemperatureScale, out);
  return 2;
}

std::uint8_t encode_u32(std::uint32_t v, std::uint8_t* out) noexcept {
  for (int i = 0; i < 4; ++i) out[i] = static_cast<std::uint8_t>(v >> (24 - 8 * i));
  return 4;
}

std::uint8_t encode_u16(std::uint16_t v, std::uint8_t* out) noexcept {
  out[0] = static_cast<std::uint8_t>(v >> 8);
  out[1] = static_cast<std::uint8_t>(v & 0xFF);
  return 2;
}

}  // namespace capstep::can
