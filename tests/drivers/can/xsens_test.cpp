// Xsens MTi-600 CAN decoding against the vectors of protocols.md 3.3.
#include <gtest/gtest.h>

#include <cmath>

#include "drivers/can/xsens.hpp"
#include "tests/drivers/dxl/hex.hpp"

using namespace capstep::can;

namespace {
Frame frame(std::uint32_t id, const std::string& hex) {
  const auto b = capstep::test::hex(hex);
  Frame f;
  f.can_id = id;
  f.len = static_cast<std::uint8_t>(b.size());
  for (std::size_t i = 0; i < b.size(); ++i) f.data[i] = b[i];
  return f;
}

XsensSample decode(std::uint32_t id, const std::string& hex) {
  XsensSample s;
  std::uint32_t bit = 0;
  EXPECT_TRUE(decode_into(XsensIds{}, frame(id, hex), s, bit)) << hex;
  return s;
}

double norm(const std::array<double, 4>& q) {
  return std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
}
}  // namespace

TEST(Xsens, QuaternionIdentity) {
  const auto s = decode(0x021, "7F FF 00 00 00 00 00 00");
  EXPECT_DOUBLE_EQ(s.quaternion_wxyz[0], 1.0);  // exactly 1 at the 1/32767 scale
  EXPECT_DOUBLE_EQ(s.quaternion_wxyz[3], 0.0);
}

TEST(Xsens, QuaternionYaw45At1Over32767) {
  const auto s = decode(0x021, "76 41 00 00 00 00 30 FB");
  EXPECT_NEAR(s.quaternion_wxyz[0], std::cos(M_PI / 8), 1e-4);
  EXPECT_NEAR(s.quaternion_wxyz[3], std::sin(M_PI / 8), 1e-4);
  EXPECT_NEAR(norm(s.quaternion_wxyz), 1.0, 1e-4);
}

TEST(Xsens, QuaternionYaw45EncodedAt2Pow15StillUnitWithinTolerance) {
  // The same rotation written with the DBC's 2^-15 scale: our 1/32767 reading stays within 1e-4.
  const auto s = decode(0x021, "76 42 00 00 00 00 30 FC");
  EXPECT_NEAR(s.quaternion_wxyz[0], std::cos(M_PI / 8), 1e-4);
  EXPECT_NEAR(s.quaternion_wxyz[3], std::sin(M_PI / 8), 1e-4);
  EXPECT_NEAR(norm(s.quaternion_wxyz), 1.0, 1e-4);
}

TEST(Xsens, QuaternionMinusOne) {
  const auto s = decode(0x021, "80 01 00 00 00 00 00 00");
  EXPECT_DOUBLE_EQ(s.quaternion_wxyz[0], -1.0);
}

TEST(Xsens, Euler) {
  const auto s = decode(0x022, "05 00 FD 80 2D 00");
  EXPECT_DOUBLE_EQ(s.euler_deg[0], 10.0);
  EXPECT_DOUBLE_EQ(s.euler_deg[1], -5.0);
  EXPECT_DOUBLE_EQ(s.euler_deg[2], 90.0);
}

TEST(Xsens, RateOfTurn) {
  const auto s = decode(0x032, "01 00 FE 00 04 00");
  EXPECT_DOUBLE_EQ(s.rate_of_turn_rad_s[0], 0.5);
  EXPECT_DOUBLE_EQ(s.rate_of_turn_rad_s[1], -1.0);
  EXPECT_DOUBLE_EQ(s.rate_of_turn_rad_s[2], 2.0);
}

TEST(Xsens, Acceleration) {
  const auto s = decode(0x034, "00 00 00 00 09 CF");
  EXPECT_DOUBLE_EQ(s.acceleration_m_s2[2], 9.80859375);
  EXPECT_DOUBLE_EQ(s.acceleration_m_s2[0], 0.0);
}

TEST(Xsens, MagneticField) {
  const auto s = decode(0x041, "01 00 FE 00 04 00");
  EXPECT_DOUBLE_EQ(s.magnetic_field_au[0], 0.25);
  EXPECT_DOUBLE_EQ(s.magnetic_field_au[1], -0.5);
  EXPECT_DOUBLE_EQ(s.magnetic_field_au[2], 1.0);
}

TEST(Xsens, Temperature) {
  EXPECT_DOUBLE_EQ(decode(0x051, "19 80").temperature_c, 25.5);
}

TEST(Xsens, ByteSwapProbeCatchesLittleEndian) {
  const auto s = decode(0x034, "00 00 00 00 CF 09");
  EXPECT_DOUBLE_EQ(s.acceleration_m_s2[2], -12535.0 / 256.0);  // -48.96: wrong for gravity
  EXPECT_NEAR(s.acceleration_m_s2[2], -48.96, 0.01);
}

TEST(Xsens, EncodersInvertTheVectors) {
  std::uint8_t out[8];
  ASSERT_EQ(encode_euler({10, -5, 90}, out), 6);
  EXPECT_EQ(std::vector<std::uint8_t>(out, out + 6), capstep::test::hex("05 00 FD 80 2D 00"));
  ASSERT_EQ(encode_vector3({0, 0, 9.80859375}, kAccScale, out), 6);
  EXPECT_EQ(std::vector<std::uint8_t>(out, out + 6), capstep::test::hex("00 00 00 00 09 CF"));
  encode_quaternion({std::cos(M_PI / 8), 0, 0, std::sin(M_PI / 8)}, out);
  EXPECT_EQ(std::vector<std::uint8_t>(out, out + 8), capstep::test::hex("76 41 00 00 00 00 30 FB"));
  encode_temperature(25.5, out);
  EXPECT_EQ(std::vector<std::uint8_t>(out, out + 2), capstep::test::hex("19 80"));
}

TEST(Xsens, ShortFramesRejected) {
  XsensSample s;
  std::uint32_t bit = 0;
  EXPECT_FALSE(decode_into(XsensIds{}, frame(0x021, "7F FF 00 00 00 00 00"), s, bit));
  EXPECT_EQ(bit, field::kQuaternion);  // known ID, too short
  EXPECT_FALSE(decode_into(XsensIds{}, frame(0x032, "01 00 FE 00 04"), s, bit));
  EXPECT_FALSE(decode_into(XsensIds{}, frame(0x051, "19"), s, bit));
  EXPECT_FALSE(decode_into(XsensIds{}, frame(0x7AB, "00"), s, bit));
  EXPECT_EQ(bit, 0u);  // unknown ID
  XsensDecoder d;
  d.on_frame(frame(0x034, "00 00"));
  EXPECT_EQ(d.counters().length_errors, 1u);
}

TEST(XsensDecoder, DeliversOnlyCompleteSamples) {
  XsensDecoder d;
  EXPECT_FALSE(d.on_frame(frame(0x005, "00 00 00 64")));
  EXPECT_FALSE(d.on_frame(frame(0x021, "7F FF 00 00 00 00 00 00")));
  EXPECT_FALSE(d.on_frame(frame(0x032, "01 00 FE 00 04 00")));
  EXPECT_FALSE(d.on_frame(frame(0x034, "00 00 00 00 09 CF")));
  EXPECT_TRUE(d.on_frame(frame(0x041, "01 00 FE 00 04 00")));
  EXPECT_EQ(d.sample().sample_time_raw, 100u);
  EXPECT_DOUBLE_EQ(d.sample().acceleration_m_s2[2], 9.80859375);
  EXPECT_FALSE(d.on_frame(frame(0x051, "19 80")));  // after delivery: extra fields are fine
  // Next sample misses its magnetic field: it is never delivered, and counted.
  EXPECT_FALSE(d.on_frame(frame(0x005, "00 00 00 6E")));
  EXPECT_FALSE(d.on_frame(frame(0x021, "7F FF 00 00 00 00 00 00")));
  EXPECT_FALSE(d.on_frame(frame(0x032, "01 00 FE 00 04 00")));
  EXPECT_FALSE(d.on_frame(frame(0x034, "00 00 00 00 09 CF")));
  EXPECT_FALSE(d.on_frame(frame(0x005, "00 00 00 78")));
  EXPECT_EQ(d.counters().incomplete_samples, 1u);
  EXPECT_EQ(d.counters().samples, 1u);
}

TEST(XsensDecoder, SampleTimeAndGroupCounterTogetherFormOneSample) {
  XsensDecoder d({}, field::kRateOfTurn);
  EXPECT_FALSE(d.on_frame(frame(0x005, "00 00 00 01")));
  EXPECT_FALSE(d.on_frame(frame(0x006, "00 07")));
  EXPECT_TRUE(d.on_frame(frame(0x032, "01 00 FE 00 04 00")));
  EXPECT_TRUE(d.sample().has_sample_time);
  EXPECT_TRUE(d.sample().has_group_counter);
  EXPECT_EQ(d.sample().group_counter, 7);
  EXPECT_EQ(d.counters().incomplete_samples, 0u);
}

TEST(XsensDecoder, WithoutMarkersARepeatedFieldStartsTheNextSample) {
  XsensDecoder d({}, field::kRateOfTurn | field::kAcceleration);
  EXPECT_FALSE(d.on_frame(frame(0x032, "01 00 FE 00 04 00")));
  EXPECT_FALSE(d.on_frame(frame(0x032, "02 00 FE 00 04 00")));  // previous one incomplete
  EXPECT_TRUE(d.on_frame(frame(0x034, "00 00 00 00 09 CF")));
  EXPECT_DOUBLE_EQ(d.sample().rate_of_turn_rad_s[0], 1.0);
  EXPECT_EQ(d.counters().incomplete_samples, 1u);
}

TEST(XsensDecoder, ErrorAndWarningMessagesCounted) {
  XsensDecoder d;
  d.on_frame(frame(0x001, "01"));
  d.on_frame(frame(0x002, "05"));
  EXPECT_EQ(d.counters().error_messages, 1u);
  EXPECT_EQ(d.counters().last_error_code, 1);
  EXPECT_EQ(d.counters().last_warning_code, 5);
}
