#pragma once
/// The server side of RFC 6455 (WebSocket) on a byte stream: the opening handshake (section 4.2)
/// and framing (section 5), without sockets, so the live stream's server (viz_server.hpp) and its
/// tests share them. SHA-1 (FIPS 180-4) and base64 (RFC 4648) only serve the accept key.
/// Stream thread, not the loop.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace capstep::telemetry::ws {

/// SHA-1 of `data` (20 bytes).
std::array<std::uint8_t, 20> sha1(std::string_view data) noexcept;
/// Base64 with padding.
std::string base64(std::string_view bytes);
/// Sec-WebSocket-Accept for a client's Sec-WebSocket-Key (RFC 6455 section 4.2.2, item 5.4).
std::string accept_key(std::string_view client_key);

/// What a client's opening request asked for.
struct Handshake {
  std::string key;               ///< Sec-WebSocket-Key
  bool offers_protocol = false;  ///< Sec-WebSocket-Protocol lists the wanted subprotocol
};

/// Parses an HTTP upgrade request (all of it, up to and including the blank line). nullopt when
/// it is not a WebSocket upgrade (no GET, no Upgrade: websocket or no key).
std::optional<Handshake> parse_handshake(std::string_view request, std::string_view subprotocol);
/// The server's 101 reply choosing `subprotocol`.
std::string handshake_reply(const Handshake& h, std::string_view subprotocol);
/// The reply to a request that is not a usable upgrade.
std::string handshake_refusal(std::string_view why);

/// Frame opcodes (RFC 6455 section 5.2): data frames below 0x8, control frames from it.
// clang-format off
enum class Opcode : std::uint8_t { continuation = 0x0, text = 0x1, binary = 0x2,
                                   close = 0x8, ping = 0x9, pong = 0xA };
// clang-format on

/// Appends one unmasked, unfragmented frame (a server never masks) to `out`.
void append_frame(Opcode op, std::string_view payload, std::string& out);

/// One complete client message (fragments joined, unmasked).
struct Message {
  Opcode op = Opcode::text;
  std::string payload;
};

/// Parses client frames from the bytes received so far. Client frames must be masked
/// (section 5.1); a violation or a message over the size limit is a protocol error.
class FrameParser {
 public:
  explicit FrameParser(std::size_t max_message_bytes = 1 << 20) : max_(max_message_bytes) {}
  /// Adds received bytes.
  void feed(std::string_view bytes) { buf_.append(bytes); }
  /// The next complete message, if one is buffered. Control frames come out as they arrive.
  std::optional<Message> next();
  /// Set once the peer broke the protocol; the connection must close (code 1002).
  bool failed() const noexcept { return failed_; }

 private:
  std::string buf_;
  std::string partial_;  // payload of a fragmented message so far
  Opcode partial_op_ = Opcode::text;
  bool in_fragment_ = false;
  bool failed_ = false;
  std::size_t max_;
};

}  // namespace capstep::telemetry::ws
