#pragma once
/// Xsens MTi-600 series CAN output (protocols.md section 3): message IDs, big-endian signed
/// fixed-point payloads, and a decoder that groups one sample's burst of frames.
///
/// Scales: Euler 2^-7 deg, rate of turn 2^-9 rad/s, acceleration 2^-8 m/s^2, magnetic field
/// 2^-10 a.u., temperature 2^-8 degC, Delta V raw * 2^-e m/s. Quaternion: the sources disagree
/// (DBC 2^-15, Xsens' own parser 1/32767); capstep uses **1/32767**, so 0x7FFF is exactly 1 and
/// 0x8001 exactly -1; the other choice differs by 3e-5 relative, below the i16 resolution.
/// SampleTime is kept in raw counts: its unit (us or 100 us) differs between sources.
///
/// Grouping: a sample starts at SampleTime or GroupCounter (whichever the device sends first);
/// it is delivered once every required field has arrived, and dropped (counted incomplete) when
/// the next sample starts first. A repeated field also starts a new sample (no markers
/// configured, or a marker frame lost), so fields of two samples are never mixed.
#include <array>
#include <cstdint>

#include "drivers/can/can_socket.hpp"

namespace capstep::can {

/// CAN IDs of the messages (the device defaults; configurable on the device via Xbus).
struct XsensIds {
  std::uint32_t error = 0x001;
  std::uint32_t warning = 0x002;
  std::uint32_t sample_time = 0x005;
  std::uint32_t group_counter = 0x006;
  std::uint32_t utc = 0x007;
  std::uint32_t status_word = 0x011;
  std::uint32_t quaternion = 0x021;
  std::uint32_t euler = 0x022;
  std::uint32_t delta_v = 0x031;
  std::uint32_t rate_of_turn = 0x032;
  std::uint32_t delta_q = 0x033;
  std::uint32_t acceleration = 0x034;
  std::uint32_t free_acceleration = 0x035;
  std::uint32_t magnetic_field = 0x041;
  std::uint32_t temperature = 0x051;
  std::uint32_t rate_of_turn_hr = 0x061;
  std::uint32_t acceleration_hr = 0x062;
};

/// Field bits of a sample.
namespace field {
inline constexpr std::uint32_t kQuaternion = 1u << 0;
inline constexpr std::uint32_t kEuler = 1u << 1;
inline constexpr std::uint32_t kRateOfTurn = 1u << 2;
inline constexpr std::uint32_t kAcceleration = 1u << 3;
inline constexpr std::uint32_t kFreeAcceleration = 1u << 4;
inline constexpr std::uint32_t kMagneticField = 1u << 5;
inline constexpr std::uint32_t kTemperature = 1u << 6;
inline constexpr std::uint32_t kStatusWord = 1u << 7;
inline constexpr std::uint32_t kDeltaV = 1u << 8;
inline constexpr std::uint32_t kDeltaQ = 1u << 9;
inline constexpr std::uint32_t kDefaultRequired = kQuaternion | kRateOfTurn | kAcceleration | kMagneticField;
}  // namespace field

inline constexpr double kQuaternionScale = 1.0 / 32767.0;
inline constexpr double kEulerScaleDeg = 1.0 / 128.0;
inline constexpr double kRateScale = 1.0 / 512.0;
inline constexpr double kAccScale = 1.0 / 256.0;
inline constexpr double kMagScale = 1.0 / 1024.0;
inline constexpr double kTemperatureScale = 1.0 / 256.0;

/// One decoded sample.
struct XsensSample {
  std::uint32_t fields = 0;
  bool has_sample_time = false;
  bool has_group_counter = false;
  std::uint32_t sample_time_raw = 0;
  std::uint16_t group_counter = 0;
  std::array<double, 4> quaternion_wxyz{1.0, 0.0, 0.0, 0.0};
  std::array<double, 3> euler_deg{};  ///< roll, pitch, yaw
  std::array<double, 3> rate_of_turn_rad_s{};
  std::array<double, 3> acceleration_m_s2{};
  std::array<double, 3> free_acceleration_m_s2{};
  std::array<double, 3> magnetic_field_au{};
  std::array<double, 3> delta_v_m_s{};
  std::array<double, 4> delta_q{};
  double temperature_c = 0.0;
  std::uint32_t status_word = 0;
  std::int64_t rx_monotonic_ns = 0;  ///< read time of the frame that completed it
  std::int64_t rx_realtime_ns = 0;
};

struct XsensCounters {
  std::uint64_t frames = 0;
  std::uint64_t unknown_ids = 0;
  std::uint64_t length_errors = 0;
  std::uint64_t samples = 0;  ///< complete samples delivered
  std::uint64_t incomplete_samples = 0;
  std::uint64_t error_messages = 0;  ///< the device's Error message (0x001)
  std::uint64_t warning_messages = 0;
  std::uint8_t last_error_code = 0;
  std::uint8_t last_warning_code = 0;
};

/// Decodes a frame's payload into the field it carries; false if the ID is not an Xsens data
/// message or the length is short. Stateless; safe in the loop.
bool decode_into(const XsensIds& ids, const Frame& frame, XsensSample& sample,
                 std::uint32_t& field_bit) noexcept;

class XsensDecoder {
 public:
  explicit XsensDecoder(const XsensIds& ids = {},
                        std::uint32_t required_fields = field::kDefaultRequired) noexcept
      : ids_(ids), required_(required_fields) {}

  /// Feeds one frame; returns true when it completed a sample (then read sample()). Loop function.
  bool on_frame(const Frame& frame) noexcept;
  const XsensSample& sample() const noexcept { return ready_; }
  const XsensCounters& counters() const noexcept { return counters_; }
  std::uint32_t required_fields() const noexcept { return required_; }
  const XsensIds& ids() const noexcept { return ids_; }

 private:
  void start_group() noexcept;
  XsensIds ids_;
  std::uint32_t required_;
  XsensSample pending_{};
  XsensSample ready_{};
  bool delivered_ = false;
  bool marker_time_seen_ = false;
  bool marker_counter_seen_ = false;
  XsensCounters counters_{};
};

/// Encoders (the emulator's side; tests). Each writes the payload into `out` and returns its
/// length. Values are rounded to the nearest count and saturated to i16.
std::uint8_t encode_quaternion(const std::array<double, 4>& q_wxyz, std::uint8_t* out) noexcept;
std::uint8_t encode_euler(const std::array<double, 3>& euler_deg, std::uint8_t* out) noexcept;
std::uint8_t encode_vector3(const std::array<double, 3>& v, double scale, std::uint8_t* out) noexcept;
std::uint8_t encode_temperature(double c, std::uint8_t* out) noexcept;
std::uint8_t encode_u32(std::uint32_t v, std::uint8_t* out) noexcept;
std::uint8_t encode_u16(std::uint16_t v, std::uint8_t* out) noexcept;

}  // namespace capstep::can
