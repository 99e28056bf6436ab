// RFC 6455 pieces against published vectors: SHA-1 (FIPS 180-4 examples), base64 (RFC 4648
// section 10), the accept key of RFC 6455 section 1.3; framing round trips through a masked
// client frame as a browser sends it.
#include "tools/telemetry/websocket.hpp"

#include <gtest/gtest.h>

#include <string>

namespace {

namespace ws = capstep::telemetry::ws;

std::string hex(const std::array<std::uint8_t, 20>& d) {
  static constexpr char k[] = "0123456789abcdef";
  std::string out;
  for (const auto b : d) {
    out += k[b >> 4];
    out += k[b & 15];
  }
  return out;
}

/// A client frame: FIN, masked with `mask`, payload under 126 bytes or 16-bit length.
std::string client_frame(ws::Opcode op, const std::string& payload, bool fin = true) {
  std::string f;
  f += static_cast<char>((fin ? 0x80 : 0x00) | static_cast<int>(op));
  const unsigned char mask[4] = {0x37, 0xfa, 0x21, 0x3d};
  if (payload.size() < 126) {
    f += static_cast<char>(0x80 | payload.size());
  } else {
    f += static_cast<char>(0x80 | 126);
    f += static_cast<char>(payload.size() >> 8);
    f += static_cast<char>(payload.size() & 0xff);
  }
  for (const unsigned char m : mask) f += static_cast<char>(m);
  for (std::size_t i = 0; i < payload.size(); ++i) f += static_cast<char>(payload[i] ^ mask[i % 4]);
  return f;
}

TEST(WebSocket, Sha1MatchesTheStandardsExamples) {
  EXPECT_EQ(hex(ws::sha1("abc")), "a9993e364706816aba3e25717850c26c9cd0d89d");
  EXPECT_EQ(hex(ws::sha1("")), "da39a3ee5e6b4b0d3255bfef95601890afd80709");
  EXPECT_EQ(hex(ws::sha1("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq")),
            "84983e441c3bd26ebaae4aa1f95129e5e54670f1");
  EXPECT_EQ(hex(ws::sha1(std::string(1000000, 'a'))), "34aa973cd4c4daa4f61eeb2bdbad27316534016f");
}

TEST(WebSocket, Base64MatchesRfc4648) {
  EXPECT_EQ(ws::base64(""), "");
  EXPECT_EQ(ws::base64("f"), "Zg==");
  EXPECT_EQ(ws::base64("fo"), "Zm8=");
  EXPECT_EQ(ws::base64("foo"), "Zm9v");
  EXPECT_EQ(ws::base64("foobar"), "Zm9vYmFy");
}

TEST(WebSocket, AcceptKeyOfTheRfcExample) {
  EXPECT_EQ(ws::accept_key("dGhlIHNhbXBsZSBub25jZQ=="), "s3pPLMBiTxaQ9kYGzzhZRbK+xOo=");
}

TEST(WebSocket, HandshakeNeedsAnUpgradeAndReportsTheSubprotocol) {
  const std::string req =
      "GET / HTTP/1.1\r\nHost: localhost\r\nupgrade: WebSocket\r\nConnection: Upgrade\r\n"
      "Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\n"
      "Sec-WebSocket-Protocol: other, foxglove.websocket.v1\r\n\r\n";
  const auto h = ws::parse_handshake(req, "foxglove.websocket.v1");
  ASSERT_TRUE(h);
  EXPECT_TRUE(h->offers_protocol);
  const std::string reply = ws::handshake_reply(*h, "foxglove.websocket.v1");
  EXPECT_NE(reply.find("101 Switching"), std::string::npos);
  EXPECT_NE(reply.find("Sec-WebSocket-Accept: s3pPLMBiTxaQ9kYGzzhZRbK+xOo=\r\n"),
            std::string::npos);
  EXPECT_FALSE(ws::parse_handshake("GET / HTTP/1.1\r\nHost: x\r\n\r\n", "foxglove.websocket.v1"));
  EXPECT_FALSE(ws::parse_handshake(req, "other.v2")->offers_protocol);
}

TEST(WebSocket, ServerFramesCarryTheirLengthInTheShortestForm) {
  std::string f;
  ws::append_frame(ws::Opcode::text, "hi", f);
  EXPECT_EQ(f, std::string("\x81\x02hi", 4));
  f.clear();
  ws::append_frame(ws::Opcode::binary, std::string(300, 'x'), f);
  EXPECT_EQ(f.size(), 4U + 300U);
  EXPECT_EQ(static_cast<unsigned char>(f[1]), 126U);
  f.clear();
  ws::append_frame(ws::Opcode::binary, std::string(70000, 'x'), f);
  EXPECT_EQ(f.size(), 10U + 70000U);
  EXPECT_EQ(static_cast<unsigned char>(f[1]), 127U);
}

TEST(WebSocket, ParserJoinsFragmentsAndSplitReadsAndPassesControlFrames) {
  ws::FrameParser p;
  const std::string bytes = client_frame(ws::Opcode::text, "{\"op\":", false) +
                            client_frame(ws::Opcode::ping, "p") +
                            client_frame(ws::Opcode::continuation, std::string(200, ' ') + "1}");
  // Fed one byte at a time: a read may end anywhere in a frame.
  std::vector<ws::Message> got;
  for (const char c : bytes) {
    p.feed(std::string_view(&c, 1));
    while (auto m = p.next()) got.push_back(*m);
  }
  ASSERT_EQ(got.size(), 2U);
  EXPECT_EQ(got[0].op, ws::Opcode::ping);
  EXPECT_EQ(got[1].op, ws::Opcode::text);
  EXPECT_EQ(got[1].payload, "{\"op\":" + std::string(200, ' ') + "1}");
  EXPECT_FALSE(p.failed());
}

TEST(WebSocket, ParserRefusesUnmaskedAndOversizedFrames) {
  ws::FrameParser unmasked;
  unmasked.feed(std::string("\x81\x02hi", 4));
  EXPECT_FALSE(unmasked.next());
  EXPECT_TRUE(unmasked.failed());
  ws::FrameParser small(100);
  small.feed(client_frame(ws::Opcode::text, std::string(101, 'x')));
  EXPECT_FALSE(small.next());
  EXPECT_TRUE(small.failed());
}

}  // namespace
