// Dynamixel Protocol 2.0 encoder and parser against every e-manual vector of protocols.md 1.3.
#include <gtest/gtest.h>

#include <array>
#include <cstring>

#include "drivers/dxl/crc.hpp"
#include "drivers/dxl/fast_status.hpp"
#include "drivers/dxl/packet.hpp"
#include "drivers/dxl/packet_parser.hpp"
#include "tests/drivers/dxl/hex.hpp"

using namespace capstep::dxl;
using capstep::test::hex;
using Vec = std::vector<std::uint8_t>;

namespace {
std::array<std::uint8_t, 512> g_buf;
Vec encoded(std::size_t n) { return Vec(g_buf.begin(), g_buf.begin() + static_cast<long>(n)); }
Buffer buf() { return {g_buf.data(), g_buf.size()}; }

Packet parse_one(PacketParser& p, const Vec& bytes) {
  p.feed(bytes.data(), bytes.size());
  Packet pkt;
  EXPECT_TRUE(p.next(pkt));
  return pkt;
}
}  // namespace

TEST(DxlCrc, CheckValueAndTable) {
  const char* s = "123456789";
  EXPECT_EQ(crc16(reinterpret_cast<const std::uint8_t*>(s), 9), 0xFEE8);
  EXPECT_EQ(kCrcTable[0], 0x0000);
  EXPECT_EQ(kCrcTable[1], 0x8005);
  EXPECT_EQ(kCrcTable[255], 0x0202);
}

TEST(DxlEncode, Ping) {
  EXPECT_EQ(encoded(encode_ping(buf(), 1)), hex("FF FF FD 00 01 03 00 01 19 4E"));
  EXPECT_EQ(encoded(encode_ping(buf(), kBroadcastId)), hex("FF FF FD 00 FE 03 00 01 31 42"));
}

TEST(DxlEncode, Read) {
  EXPECT_EQ(encoded(encode_read(buf(), 1, 132, 4)),
            hex("FF FF FD 00 01 07 00 02 84 00 04 00 1D 15"));
}

TEST(DxlEncode, Write) {
  const std::uint8_t v[] = {0x00, 0x02, 0x00, 0x00};
  EXPECT_EQ(encoded(encode_write(buf(), 1, 116, v)),
            hex("FF FF FD 00 01 09 00 03 74 00 00 02 00 00 CA 89"));
}

TEST(DxlEncode, RegWriteAction) {
  const std::uint8_t v[] = {0xC8, 0x00, 0x00, 0x00};
  EXPECT_EQ(encoded(encode_reg_write(buf(), 1, 104, v)),
            hex("FF FF FD 00 01 09 00 04 68 00 C8 00 00 00 AE 8E"));
  EXPECT_EQ(encoded(encode_action(buf(), 1)), hex("FF FF FD 00 01 03 00 05 02 CE"));
}

TEST(DxlEncode, FactoryResetRebootClear) {
  EXPECT_EQ(encoded(encode_factory_reset(buf(), 1, FactoryReset::all_but_id)),
            hex("FF FF FD 00 01 04 00 06 01 A1 E6"));
  EXPECT_EQ(encoded(encode_reboot(buf(), 1)), hex("FF FF FD 00 01 03 00 08 2F 4E"));
  EXPECT_EQ(encoded(encode_clear(buf(), 1)), hex("FF FF FD 00 01 08 00 10 01 44 58 4C 22 B1 DC"));
}

TEST(DxlEncode, SyncReadAndFastSyncRead) {
  const std::uint8_t ids[] = {1, 2};
  EXPECT_EQ(encoded(encode_sync_read(buf(), 132, 4, ids)),
            hex("FF FF FD 00 FE 09 00 82 84 00 04 00 01 02 CE FA"));
  const std::uint8_t fids[] = {3, 7, 4};
  EXPECT_EQ(encoded(encode_fast_sync_read(buf(), 132, 4, fids)),
            hex("FF FF FD 00 FE 0A 00 8A 84 00 04 00 03 07 04 20 F2"));
}

TEST(DxlEncode, SyncWrite) {
  const std::uint8_t ids[] = {1, 2};
  const std::uint8_t data[] = {0x96, 0, 0, 0, 0xAA, 0, 0, 0};
  EXPECT_EQ(encoded(encode_sync_write(buf(), 116, 4, ids, data)),
            hex("FF FF FD 00 FE 11 00 83 74 00 04 00 01 96 00 00 00 02 AA 00 00 00 82 87"));
  // Data size must match ids * length.
  EXPECT_EQ(encode_sync_write(buf(), 116, 4, ids, std::span(data, 7)), 0u);
}

TEST(DxlEncode, BulkReadWrite) {
  const BulkReadItem r[] = {{1, 144, 2}, {2, 146, 1}};
  EXPECT_EQ(encoded(encode_bulk_read(buf(), r)),
            hex("FF FF FD 00 FE 0D 00 92 01 90 00 02 00 02 92 00 01 00 1A 05"));
  const std::uint8_t d1[] = {0xA0, 0x00};
  const std::uint8_t d2[] = {0x50};
  const BulkWriteItem w[] = {{1, 32, 2, d1}, {2, 31, 1, d2}};
  EXPECT_EQ(encoded(encode_bulk_write(buf(), w)),
            hex("FF FF FD 00 FE 10 00 93 01 20 00 02 00 A0 00 02 1F 00 01 00 50 B7 68"));
}

TEST(DxlEncode, FastBulkReadUsesCorrectedCrc) {
  // The e-manual prints 20 F2 here (copied from Fast Sync Read); the CRC of these bytes is DA 2D.
  const BulkReadItem r[] = {{3, 132, 4}, {7, 124, 2}, {4, 146, 1}};
  EXPECT_EQ(encoded(encode_fast_bulk_read(buf(), r)),
            hex("FF FF FD 00 FE 12 00 9A 03 84 00 04 00 07 7C 00 02 00 04 92 00 01 00 DA 2D"));
}

TEST(DxlEncode, ByteStuffing) {
  const std::uint8_t v[] = {0xFF, 0xFF, 0xFD, 0x00};
  EXPECT_EQ(encoded(encode_write(buf(), 1, 116, v)),
            hex("FF FF FD 00 01 0A 00 03 74 00 FF FF FD FD 00 21 E7"));
}

TEST(DxlEncode, StuffingTwoTriplesAndRoundTrip) {
  const std::uint8_t v[] = {0xFF, 0xFF, 0xFD, 0xFF, 0xFF, 0xFD, 0x01};
  const std::size_t n = encode_write(buf(), 5, 200, v);
  ASSERT_EQ(n, kMinPacketSize + 2 + 7 + 2);  // two FD inserted
  // Instruction packets parsed by the servo side come back unstuffed.
  PacketParser p(PacketParser::Mode::instruction);
  const Packet pkt = parse_one(p, encoded(n));
  ASSERT_EQ(pkt.data_size, 9u);
  EXPECT_EQ(get_u16(pkt.data), 200);
  EXPECT_EQ(0, std::memcmp(pkt.data + 2, v, sizeof v));
}

TEST(DxlEncode, OverflowReturnsZero) {
  std::array<std::uint8_t, 12> small{};
  const std::uint8_t v[] = {1, 2, 3, 4};
  EXPECT_EQ(encode_write(small, 1, 116, v), 0u);
  EXPECT_EQ(encode_ping(small, 1), 10u);
}

TEST(DxlParse, PingStatus) {
  PacketParser p;
  Packet pkt = parse_one(p, hex("FF FF FD 00 01 07 00 55 00 06 04 26 65 5D"));
  EXPECT_EQ(pkt.id, 1);
  EXPECT_EQ(pkt.error, 0);
  ASSERT_EQ(pkt.data_size, 3u);
  EXPECT_EQ(get_u16(pkt.data), 1030);
  EXPECT_EQ(pkt.data[2], 38);
  pkt = parse_one(p, hex("FF FF FD 00 02 07 00 55 00 06 04 26 6F 6D"));
  EXPECT_EQ(pkt.id, 2);
}

TEST(DxlParse, ReadSyncReadBulkReadStatus) {
  PacketParser p;
  Packet pkt = parse_one(p, hex("FF FF FD 00 01 08 00 55 00 A6 00 00 00 8C C0"));
  EXPECT_EQ(get_u32(pkt.data), 166u);
  pkt = parse_one(p, hex("FF FF FD 00 02 08 00 55 00 1F 08 00 00 BA BE"));
  EXPECT_EQ(pkt.id, 2);
  EXPECT_EQ(get_u32(pkt.data), 2079u);
  pkt = parse_one(p, hex("FF FF FD 00 01 06 00 55 00 77 00 C3 69"));
  EXPECT_EQ(get_u16(pkt.data), 119);  // 11.9 V
  pkt = parse_one(p, hex("FF FF FD 00 02 05 00 55 00 24 8B A9"));
  ASSERT_EQ(pkt.data_size, 1u);
  EXPECT_EQ(pkt.data[0], 36);  // degC
  pkt = parse_one(p, hex("FF FF FD 00 01 04 00 55 00 A1 0C"));
  EXPECT_EQ(pkt.data_size, 0u);
  EXPECT_EQ(encoded(encode_status(buf(), 1, 0, {})), hex("FF FF FD 00 01 04 00 55 00 A1 0C"));
}

TEST(DxlParse, FastSyncReadStatusRunningCrc) {
  const Vec bytes = hex(
      "FF FF FD 00 FE 19 00 55 00 03 A6 00 00 00 84 08 00 07 1F 08 00 00 16 CA 00 04 FF 03 00 00 "
      "D1 9E");
  PacketParser p;
  const Packet pkt = parse_one(p, bytes);
  EXPECT_TRUE(pkt.is_fast_status());
  std::array<FastStatusEntry, 4> e{};
  ASSERT_EQ(split_fast_sync_status(pkt, 4, e), 3u);
  EXPECT_EQ(e[0].id, 3);
  EXPECT_EQ(get_u32(e[0].data), 166u);
  EXPECT_EQ(e[1].id, 7);
  EXPECT_EQ(get_u32(e[1].data), 2079u);
  EXPECT_EQ(e[2].id, 4);
  EXPECT_EQ(get_u32(e[2].data), 1023u);
  // The emulator's encoder reproduces the manual's bytes exactly.
  std::array<std::uint8_t, 64> out{};
  const std::size_t n = encode_fast_status(out, std::span<const FastStatusEntry>(e.data(), 3));
  EXPECT_EQ(Vec(out.begin(), out.begin() + static_cast<long>(n)), bytes);
  // A corrupted embedded CRC stops the split at that device.
  std::array<std::uint8_t, 32> bad{};
  ASSERT_EQ(bytes.size(), bad.size());
  std::copy(bytes.begin(), bytes.end(), bad.begin());
  bad[15] ^= 0x01;  // first device's CRC_H
  PacketParser p2;
  p2.feed(bad.data(), bad.size());
  Packet pkt2;
  // The packet CRC covers the embedded CRCs too, so the parser already rejects it.
  EXPECT_FALSE(p2.next(pkt2));
  EXPECT_EQ(p2.counters().crc_errors, 1u);
}

TEST(DxlParse, FastBulkReadStatusRoundTrip) {
  // Device data of different lengths (4, 2, 1) as a Fast Bulk Read answers them.
  const std::uint8_t d0[] = {0xA6, 0, 0, 0};
  const std::uint8_t d1[] = {0x10, 0x00};
  const std::uint8_t d2[] = {0x24};
  const FastStatusEntry in[] = {{3, 0, d0, 4}, {7, 0, d1, 2}, {4, 0x80, d2, 1}};
  std::array<std::uint8_t, 64> out{};
  const std::size_t n = encode_fast_status(out, in);
  ASSERT_EQ(n, 8u + 8u + 6u + 5u);
  PacketParser p;
  p.feed(out.data(), n);
  Packet pkt;
  ASSERT_TRUE(p.next(pkt));
  const std::uint16_t lens[] = {4, 2, 1};
  std::array<FastStatusEntry, 3> e{};
  ASSERT_EQ(split_fast_bulk_status(pkt, lens, e), 3u);
  EXPECT_EQ(e[1].id, 7);
  EXPECT_EQ(e[2].id, 4);
  EXPECT_EQ(e[2].error, 0x80);
  const std::uint8_t* last = e[2].data;
  ASSERT_NE(last, nullptr);
  if (last != nullptr) {
    EXPECT_EQ(last[0], 0x24);
  }
  // Wrong length list: rejected as a whole.
  const std::uint16_t wrong[] = {4, 2, 2};
  EXPECT_EQ(split_fast_bulk_status(pkt, wrong, e), 0u);
}

TEST(DxlParse, ErrorNumberAndAlert) {
  std::array<std::uint8_t, 32> out{};
  const std::size_t n = encode_status(out, 9, kAlertBit | 7, {});
  PacketParser p;
  p.feed(out.data(), n);
  Packet pkt;
  ASSERT_TRUE(p.next(pkt));
  EXPECT_TRUE(pkt.alert());
  EXPECT_EQ(pkt.error_number(), 7);
  EXPECT_STREQ(status_error_name(pkt.error_number()), "access error");
}

TEST(DxlParse, ResyncOnGarbageAndCrcError) {
  Vec stream = hex("00 FF 12 FF FF FD 00");  // garbage incl. a partial header
  Vec bad = hex("FF FF FD 00 01 08 00 55 00 A6 00 00 00 8C C1");  // CRC wrong
  Vec good = hex("FF FF FD 00 02 08 00 55 00 1F 08 00 00 BA BE");
  stream.insert(stream.end(), bad.begin(), bad.end());
  stream.insert(stream.end(), good.begin(), good.end());
  PacketParser p;
  // Byte by byte, as from a slow wire.
  Packet pkt;
  int found = 0;
  for (std::uint8_t b : stream) {
    p.feed(&b, 1);
    while (p.next(pkt)) {
      ++found;
      EXPECT_EQ(pkt.id, 2);
      EXPECT_EQ(get_u32(pkt.data), 2079u);
    }
  }
  EXPECT_EQ(found, 1);
  EXPECT_EQ(p.counters().crc_errors, 1u);
  EXPECT_GT(p.counters().garbage_bytes, 0u);
}

TEST(DxlParse, StuffedHeaderInsideDataIsNotAPacketStart) {
  // A status whose data contain FF FF FD: stuffed on the wire, unstuffed by the parser.
  const std::uint8_t data[] = {0xFF, 0xFF, 0xFD, 0x00};
  std::array<std::uint8_t, 32> out{};
  const std::size_t n = encode_status(out, 3, 0, data);
  EXPECT_EQ(n, 16u);
  PacketParser p;
  p.feed(out.data(), n);
  Packet pkt;
  ASSERT_TRUE(p.next(pkt));
  ASSERT_EQ(pkt.data_size, 4u);
  EXPECT_EQ(0, std::memcmp(pkt.data, data, 4));
  EXPECT_FALSE(p.next(pkt));
  // Resync starting inside that packet never yields a phantom packet from the FF FF FD FD.
  PacketParser q;
  q.feed(out.data() + 1, n - 1);
  EXPECT_FALSE(q.next(pkt));
}

TEST(DxlParse, EchoedInstructionIsSkippedWhole) {
  Vec stream = hex("FF FF FD 00 FE 09 00 82 84 00 04 00 01 02 CE FA");
  Vec st = hex("FF FF FD 00 02 08 00 55 00 1F 08 00 00 BA BE");
  stream.insert(stream.end(), st.begin(), st.end());
  PacketParser p;
  const Packet pkt = parse_one(p, stream);
  EXPECT_EQ(pkt.id, 2);
  EXPECT_EQ(p.counters().foreign_packets, 1u);
}
