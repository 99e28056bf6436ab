#include "tools/telemetry/viz_client.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>

namespace capstep::telemetry {
namespace {

constexpr std::size_t kMaxHandshakeBytes = 16384;

std::string peer_name(int fd) {
  sockaddr_storage a{};
  socklen_t n = sizeof a;
  if (::getpeername(fd, reinterpret_cast<sockaddr*>(&a), &n) != 0) return "?";
  char host[INET6_ADDRSTRLEN] = "?";
  int port = 0;
  if (a.ss_family == AF_INET) {
    const auto* v4 = reinterpret_cast<const sockaddr_in*>(&a);
    ::inet_ntop(AF_INET, &v4->sin_addr, host, sizeof host);
    port = ntohs(v4->sin_port);
  } else if (a.ss_family == AF_INET6) {
    const auto* v6 = reinterpret_cast<const sockaddr_in6*>(&a);
    ::inet_ntop(AF_INET6, &v6->sin6_addr, host, sizeof host);
    port = ntohs(v6->sin6_port);
  }
  return std::string(host) + ":" + std::to_string(port);
}

}  // namespace

VizClient::VizClient(int fd, std::size_t queue_bytes) : fd_(fd), bound_(queue_bytes) {
  ::fcntl(fd_, F_SETFL, ::fcntl(fd_, F_GETFL) | O_NONBLOCK);
  // A small kernel send buffer keeps what a stalled client holds up in our bounded queue, where
  // it is counted, rather than in the kernel.
  const int sndbuf = 256 * 1024;
  ::setsockopt(fd_, SOL_SOCKET, SO_SNDBUF, &sndbuf, sizeof sndbuf);
  peer_ = peer_name(fd_);
}

VizClient::~VizClient() {
  if (fd_ >= 0) ::close(fd_);
}

std::deque<std::string> VizClient::read(std::string_view subprotocol) {
  std::deque<std::string> requests;
  char buf[16384];
  for (;;) {
    const ssize_t n = ::recv(fd_, buf, sizeof buf, 0);
    if (n == 0 || (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR)) {
      closed_ = true;  // gone
      return requests;
    }
    if (n < 0) break;
    const std::string_view got(buf, static_cast<std::size_t>(n));
    if (open_) {
      parser_.feed(got);
      continue;
    }
    handshake_.append(got);
    const std::size_t end = handshake_.find("\r\n\r\n");
    if (end == std::string::npos) {
      if (handshake_.size() > kMaxHandshakeBytes) closed_ = true;
      continue;
    }
    const auto h =
        ws::parse_handshake(std::string_view(handshake_).substr(0, end + 4), subprotocol);
    if (!h || !h->offers_protocol) {
      const std::string why =
          !h ? "not a WebSocket upgrade request"
             : "this server speaks the subprotocol " + std::string(subprotocol) + " only";
      replies_.push_back(ws::handshake_refusal(why));
      flush();
      closed_ = true;
      return requests;
    }
    replies_.push_back(ws::handshake_reply(*h, subprotocol));
    open_ = true;
    parser_.feed(std::string_view(handshake_).substr(end + 4));
    handshake_.clear();
  }
  while (auto m = parser_.next()) {
    switch (m->op) {
      case ws::Opcode::text:
        requests.push_back(std::move(m->payload));
        break;
      case ws::Opcode::ping:
        queue(ws::Opcode::pong, m->payload);
        break;
      case ws::Opcode::close:
        close_with(1000);
        return requests;
      default:
        break;  // binary (client publishing) is not offered; pongs need nothing
    }
  }
  if (parser_.failed()) close_with(1002);
  return requests;
}

void VizClient::close_with(std::uint16_t code) {
  const char payload[2] = {static_cast<char>(code >> 8), static_cast<char>(code & 0xFFU)};
  queue(ws::Opcode::close, std::string_view(payload, 2));
  flush();
  closed_ = true;
}

void VizClient::queue(ws::Opcode op, std::string_view payload) {
  std::string frame;
  frame.reserve(payload.size() + 10);
  ws::append_frame(op, payload, frame);
  replies_.push_back(std::move(frame));
}

void VizClient::send_data(std::string_view frame_payload) {
  if (!open_ || closed_) return;
  if (data_bytes_ + frame_payload.size() > bound_) {
    ++dropped_;
    return;
  }
  std::string frame;
  frame.reserve(frame_payload.size() + 10);
  ws::append_frame(ws::Opcode::binary, frame_payload, frame);
  data_bytes_ += frame.size();
  data_.push_back(std::move(frame));
}

void VizClient::send_text(std::string_view json) {
  if (!open_ || closed_) return;
  queue(ws::Opcode::text, json);
}

void VizClient::flush() {
  for (;;) {
    if (offset_ == 0) {  // between frames: replies first
      if (!replies_.empty())
        current_is_reply_ = true;
      else if (!data_.empty())
        current_is_reply_ = false;
      else
        return;
    }
    std::deque<std::string>& q = current_is_reply_ ? replies_ : data_;
    const std::string& f = q.front();
    const ssize_t n =
        ::send(fd_, f.data() + offset_, f.size() - offset_, MSG_NOSIGNAL | MSG_DONTWAIT);
    if (n < 0) {
      if (errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR) closed_ = true;
      return;
    }
    offset_ += static_cast<std::size_t>(n);
    sent_bytes_ += static_cast<std::uint64_t>(n);
    if (offset_ < f.size()) return;  // the socket is full
    if (!current_is_reply_) data_bytes_ -= f.size();
    q.pop_front();
    offset_ = 0;
    ++sent_messages_;
  }
}

std::optional<std::uint32_t> VizClient::subscription(std::uint32_t channel) const {
  const auto it = subs_.find(channel);
  if (it == subs_.end()) return std::nullopt;
  return it->second;
}

}  // namespace capstep::telemetry
