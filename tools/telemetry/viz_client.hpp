#pragma once
/// One connection of the live stream (viz_server.hpp): the WebSocket handshake, the received
/// frames, its subscriptions and a bounded queue of frames to send. Data messages that do not
/// fit in the queue are dropped and counted, so a slow or stalled client costs memory up to its
/// bound and nothing else; replies to its requests are always queued, ahead of the data.
/// Non-blocking socket, stream thread only.
#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <string_view>

#include "tools/telemetry/websocket.hpp"

namespace capstep::telemetry {

class VizClient {
 public:
  /// Takes ownership of the connected socket `fd` (made non-blocking here).
  VizClient(int fd, std::size_t queue_bytes);
  ~VizClient();
  VizClient(const VizClient&) = delete;
  VizClient& operator=(const VizClient&) = delete;

  int fd() const noexcept { return fd_; }
  bool open() const noexcept { return open_; }      ///< handshake done
  bool closed() const noexcept { return closed_; }  ///< to be removed
  bool wants_write() const noexcept { return !replies_.empty() || !data_.empty(); }

  /// Reads what the socket has. Returns the complete text messages received (requests); answers
  /// the handshake, pings and close frames itself. `subprotocol`: the one the server speaks.
  std::deque<std::string> read(std::string_view subprotocol);
  /// Sends as much of the queue as the socket takes now.
  void flush();

  /// Queues a data frame (binary) unless the queue is over its bound: then drops and counts it.
  void send_data(std::string_view frame_payload);
  /// Queues a reply (text) whatever the bound.
  void send_text(std::string_view json);

  /// Subscription id of `channel`, if subscribed.
  std::optional<std::uint32_t> subscription(std::uint32_t channel) const;
  std::map<std::uint32_t, std::uint32_t>& subscriptions() noexcept { return subs_; }
  /// The parameters whose changes it asked to be told of (subscribeParameterUpdates).
  std::set<std::string>& parameter_subscriptions() noexcept { return param_subs_; }

  std::uint64_t dropped() const noexcept { return dropped_; }
  std::uint64_t sent_messages() const noexcept { return sent_messages_; }
  std::uint64_t sent_bytes() const noexcept { return sent_bytes_; }
  /// A human-readable peer name for the log (address:port).
  const std::string& peer() const noexcept { return peer_; }

 private:
  void queue(ws::Opcode op, std::string_view payload);
  void close_with(std::uint16_t code);

  int fd_;
  std::size_t bound_;
  std::string peer_;
  std::string handshake_;
  bool open_ = false, closed_ = false;
  ws::FrameParser parser_;
  // Frames to send: replies (handshake, answers, pongs) go before data between frames, so a
  // parameter's answer does not wait behind a second of a busy channel.
  std::deque<std::string> replies_, data_;
  bool current_is_reply_ = false;                // which queue's front is being sent
  std::size_t offset_ = 0;                       // bytes of that frame sent
  std::size_t data_bytes_ = 0;                   // queued data, held under the bound
  std::map<std::uint32_t, std::uint32_t> subs_;  // channel id -> subscription id
  std::set<std::string> param_subs_;
  std::uint64_t dropped_ = 0, sent_messages_ = 0, sent_bytes_ = 0;
};

}  // namespace capstep::telemetry
