// CRC-32 against the check value of its catalogue entry (CRC-32/ISO-HDLC: "123456789" ->
// 0xCBF43926) and incremental updates against one pass.
#include "tools/telemetry/crc32.hpp"

#include <gtest/gtest.h>

namespace {

using capstep::telemetry::Crc32;
using capstep::telemetry::crc32;

TEST(Crc32, MatchesTheCatalogueCheckValue) {
  EXPECT_EQ(crc32("123456789"), 0xCBF43926U);
  EXPECT_EQ(crc32(""), 0U);
}

TEST(Crc32, PiecesGiveTheSameValueAsOnePass) {
  Crc32 c;
  c.update("1234");
  c.update("");
  c.update("56789");
  EXPECT_EQ(c.value(), 0xCBF43926U);
}

}  // namespace
