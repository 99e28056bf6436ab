#include "tools/telemetry/websocket.hpp"

#include <algorithm>
#include <cctype>
#include <cstring>

namespace capstep::telemetry::ws {
namespace {

std::uint32_t rotl(std::uint32_t x, int n) noexcept { return (x << n) | (x >> (32 - n)); }

/// One 64-byte block into the state (FIPS 180-4 section 6.1.2).
void sha1_block(const std::uint8_t* p, std::array<std::uint32_t, 5>& h) noexcept {
  std::uint32_t w[80];
  for (int t = 0; t < 16; ++t)
    w[t] = (std::uint32_t{p[4 * t]} << 24) | (std::uint32_t{p[4 * t + 1]} << 16) |
           (std::uint32_t{p[4 * t + 2]} << 8) | std::uint32_t{p[4 * t + 3]};
  for (int t = 16; t < 80; ++t) w[t] = rotl(w[t - 3] ^ w[t - 8] ^ w[t - 14] ^ w[t - 16], 1);
  std::uint32_t a = h[0], b = h[1], c = h[2], d = h[3], e = h[4];
  for (int t = 0; t < 80; ++t) {
    std::uint32_t f = 0, k = 0;
    if (t < 20) {
      f = (b & c) | (~b & d);
      k = 0x5A827999U;
    } else if (t < 40) {
      f = b ^ c ^ d;
      k = 0x6ED9EBA1U;
    } else if (t < 60) {
      f = (b & c) | (b & d) | (c & d);
      k = 0x8F1BBCDCU;
    } else {
      f = b ^ c ^ d;
      k = 0xCA62C1D6U;
    }
    const std::uint32_t temp = rotl(a, 5) + f + e + k + w[t];
    e = d;
    d = c;
    c = rotl(b, 30);
    b = a;
    a = temp;
  }
  h[0] += a;
  h[1] += b;
  h[2] += c;
  h[3] += d;
  h[4] += e;
}

/// The value of header `name` (case-insensitive) in an HTTP request, or "".
std::string_view header(std::string_view req, std::string_view name) {
  std::size_t pos = req.find("\r\n");
  while (pos != std::string_view::npos && pos + 2 < req.size()) {
    const std::size_t start = pos + 2;
    const std::size_t end = req.find("\r\n", start);
    const std::string_view line = req.substr(start, end - start);
    const std::size_t colon = line.find(':');
    if (colon == name.size() &&
        std::equal(name.begin(), name.end(), line.begin(), [](char x, char y) {
          return std::tolower(static_cast<unsigned char>(x)) ==
                 std::tolower(static_cast<unsigned char>(y));
        })) {
      std::string_view v = line.substr(colon + 1);
      while (!v.empty() && (v.front() == ' ' || v.front() == '\t')) v.remove_prefix(1);
      while (!v.empty() && (v.back() == ' ' || v.back() == '\t')) v.remove_suffix(1);
      return v;
    }
    pos = end;
  }
  return {};
}

/// Whether the comma-separated `list` holds `token` (case-insensitive when `fold`).
bool lists(std::string_view list, std::string_view token, bool fold) {
  while (!list.empty()) {
    const std::size_t comma = list.find(',');
    std::string_view item = list.substr(0, comma);
    while (!item.empty() && item.front() == ' ') item.remove_prefix(1);
    while (!item.empty() && item.back() == ' ') item.remove_suffix(1);
    const bool same = item.size() == token.size() &&
                      std::equal(item.begin(), item.end(), token.begin(), [&](char x, char y) {
                        return fold ? std::tolower(static_cast<unsigned char>(x)) ==
                                          std::tolower(static_cast<unsigned char>(y))
                                    : x == y;
                      });
    if (same) return true;
    if (comma == std::string_view::npos) break;
    list.remove_prefix(comma + 1);
  }
  return false;
}

}  // namespace

std::array<std::uint8_t, 20> sha1(std::string_view data) noexcept {
  std::array<std::uint32_t, 5> h = {0x67452301U, 0xEFCDAB89U, 0x98BADCFEU, 0x10325476U,
                                    0xC3D2E1F0U};
  const auto* p = reinterpret_cast<const std::uint8_t*>(data.data());
  std::size_t n = data.size();
  while (n >= 64) {
    sha1_block(p, h);
    p += 64;
    n -= 64;
  }
  // Padding: 0x80, zeros, the message length in bits (big-endian) in the last 8 bytes.
  std::uint8_t tail[128] = {};
  std::memcpy(tail, p, n);
  tail[n] = 0x80;
  const std::size_t blocks = n + 9 > 64 ? 2 : 1;
  const std::uint64_t bits = static_cast<std::uint64_t>(data.size()) * 8;
  for (int i = 0; i < 8; ++i)
    tail[blocks * 64 - 1 - static_cast<std::size_t>(i)] =
        static_cast<std::uint8_t>(bits >> (8 * i));
  for (std::size_t b = 0; b < blocks; ++b) sha1_block(tail + 64 * b, h);
  std::array<std::uint8_t, 20> out{};
  for (std::size_t i = 0; i < 20; ++i)
    out[i] = static_cast<std::uint8_t>(h[i / 4] >> (24 - 8 * (i % 4)));
  return out;
}

std::string base64(std::string_view bytes) {
  static constexpr char kAlphabet[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    const std::size_t n = std::min<std::size_t>(3, bytes.size() - i);
    std::uint32_t v = 0;
    for (std::size_t k = 0; k < 3; ++k)
      v = (v << 8) | (k < n ? static_cast<std::uint8_t>(bytes[i + k]) : 0U);
    for (std::size_t k = 0; k < 4; ++k)
      out += k <= n ? kAlphabet[(v >> (18 - 6 * k)) & 0x3FU] : '=';
  }
  return out;
}

std::string accept_key(std::string_view client_key) {
  const auto digest = sha1(std::string(client_key) + "258EAFA5-E914-47DA-95CA-C5AB0DC85B11");
  return base64(std::string_view(reinterpret_cast<const char*>(digest.data()), digest.size()));
}

std::optional<Handshake> parse_handshake(std::string_view request, std::string_view subprotocol) {
  if (request.substr(0, 4) != "GET ") return std::nullopt;
  if (!lists(header(request, "Upgrade"), "websocket", true)) return std::nullopt;
  Handshake h;
  h.key = std::string(header(request, "Sec-WebSocket-Key"));
  if (h.key.empty()) return std::nullopt;
  h.offers_protocol = lists(header(request, "Sec-WebSocket-Protocol"), subprotocol, false);
  return h;
}

std::string handshake_reply(const Handshake& h, std::string_view subprotocol) {
  return "HTTP/1.1 101 Switching Protocols\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
         "Sec-WebSocket-Accept: " +
         accept_key(h.key) + "\r\nSec-WebSocket-Protocol: " + std::string(subprotocol) + "\r\n\r\n";
}

std::string handshake_refusal(std::string_view why) {
  return "HTTP/1.1 400 Bad Request\r\nContent-Type: text/plain\r\nConnection: close\r\n"
         "Content-Length: " +
         std::to_string(why.size() + 1) + "\r\n\r\n" + std::string(why) + "\n";
}

void append_frame(Opcode op, std::string_view payload, std::string& out) {
  out += static_cast<char>(0x80U | static_cast<unsigned>(op));  // FIN, no extensions
  const std::uint64_t n = payload.size();
  if (n < 126) {
    out += static_cast<char>(n);
  } else if (n <= 0xFFFF) {
    out += static_cast<char>(126);
    out += static_cast<char>(n >> 8);
    out += static_cast<char>(n & 0xFFU);
  } else {
    out += static_cast<char>(127);
    for (int i = 7; i >= 0; --i) out += static_cast<char>((n >> (8 * i)) & 0xFFU);
  }
  out.append(payload);
}

std::optional<Message> FrameParser::next() {
  while (!failed_) {
    if (buf_.size() < 2) return std::nullopt;
    const auto b0 = static_cast<std::uint8_t>(buf_[0]);
    const auto b1 = static_cast<std::uint8_t>(buf_[1]);
    const bool fin = (b0 & 0x80U) != 0;
    const auto op = static_cast<Opcode>(b0 & 0x0FU);
    if ((b0 & 0x70U) != 0 || (b1 & 0x80U) == 0) {  // extensions unnegotiated, or unmasked
      failed_ = true;
      return std::nullopt;
    }
    std::size_t at = 2;
    std::uint64_t n = b1 & 0x7FU;
    if (n >= 126) {
      const std::size_t len_bytes = n == 126 ? 2 : 8;
      if (buf_.size() < at + len_bytes) return std::nullopt;
      n = 0;
      for (std::size_t i = 0; i < len_bytes; ++i)
        n = (n << 8) | static_cast<std::uint8_t>(buf_[at + i]);
      at += len_bytes;
    }
    if (n + partial_.size() > max_) {
      failed_ = true;
      return std::nullopt;
    }
    if (buf_.size() < at + 4 + n) return std::nullopt;
    const char* mask = buf_.data() + at;
    std::string payload(buf_, at + 4, static_cast<std::size_t>(n));
    for (std::size_t i = 0; i < payload.size(); ++i) payload[i] ^= mask[i % 4];
    buf_.erase(0, at + 4 + static_cast<std::size_t>(n));
    const bool control = (static_cast<unsigned>(op) & 0x8U) != 0;
    if (control) {
      if (!fin || n > 125) {
        failed_ = true;
        return std::nullopt;
      }
      return Message{op, std::move(payload)};
    }
    if (op == Opcode::continuation) {
      if (!in_fragment_) {
        failed_ = true;
        return std::nullopt;
      }
      partial_ += payload;
    } else {
      if (in_fragment_) {
        failed_ = true;
        return std::nullopt;
      }
      partial_op_ = op;
      partial_ = std::move(payload);
    }
    in_fragment_ = !fin;
    if (fin) return Message{partial_op_, std::move(partial_)};
  }
  return std::nullopt;
}

}  // namespace capstep::telemetry::ws
