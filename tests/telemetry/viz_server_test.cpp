// The live stream's server over a real loopback socket (port 0): the handshake, serverInfo and
// advertise, a /tf subscription fed through offer_sample, parameters without a parameter server,
// and a client that stops reading losing data messages into the count instead of holding the
// producer. Each test is well under a second.
#include "tools/telemetry/viz_server.hpp"

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <thread>

#include "control/model/robot_model.hpp"
#include "tools/telemetry/websocket.hpp"

namespace {

using namespace capstep;
namespace ws = telemetry::ws;

const control::RobotModel& model() {
  static const control::RobotModel m =
      control::RobotModel::load(std::string(CAPSTEP_SOURCE_DIR) + "/models/teensize.urdf",
                                std::string(CAPSTEP_SOURCE_DIR) + "/config/robot.yaml");
  return m;
}

/// A minimal client: blocking socket, masked text frames out, frames in.
struct Client {
  int fd = -1;
  std::string buf;
  explicit Client(int port) {
    fd = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<std::uint16_t>(port));
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    EXPECT_EQ(::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
  }
  ~Client() { ::close(fd); }
  void write(const std::string& s) const {
    ASSERT_EQ(::send(fd, s.data(), s.size(), 0), static_cast<ssize_t>(s.size()));
  }
  bool fill(int timeout_ms) {
    pollfd p{fd, POLLIN, 0};
    if (::poll(&p, 1, timeout_ms) <= 0) return false;
    char tmp[65536];
    const ssize_t n = ::recv(fd, tmp, sizeof tmp, 0);
    if (n <= 0) return false;
    buf.append(tmp, static_cast<std::size_t>(n));
    return true;
  }
  std::string handshake(const std::string& protocol) {
    write(
        "GET / HTTP/1.1\r\nHost: x\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
        "Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\nSec-WebSocket-Protocol: " +
        protocol + "\r\n\r\n");
    while (buf.find("\r\n\r\n") == std::string::npos && fill(2000)) {
    }
    const std::size_t end = buf.find("\r\n\r\n");
    std::string head = buf.substr(0, end + 4);
    buf.erase(0, end + 4);
    return head;
  }
  void send_text(const std::string& s) const {
    std::string f;
    f += static_cast<char>(0x81);
    f += static_cast<char>(0x80 | 126);
    f += static_cast<char>(s.size() >> 8);
    f += static_cast<char>(s.size() & 0xff);
    f += std::string(4, '\0');  // mask 0: the payload as is
    write(f + s);
  }
  /// The next server frame (opcode, payload); opcode 0 on timeout.
  std::pair<int, std::string> frame(int timeout_ms = 2000) {
    for (;;) {
      if (buf.size() >= 2) {
        std::size_t at = 2;
        std::uint64_t n = static_cast<std::uint8_t>(buf[1]) & 0x7F;
        if (n == 126 && buf.size() >= 4) {
          n = (std::uint64_t{static_cast<std::uint8_t>(buf[2])} << 8) |
              static_cast<std::uint8_t>(buf[3]);
          at = 4;
        } else if (n == 127 && buf.size() >= 10) {
          n = 0;
          for (int i = 0; i < 8; ++i)
            n = (n << 8) | static_cast<std::uint8_t>(buf[2 + static_cast<std::size_t>(i)]);
          at = 10;
        }
        if (n < 126 || at > 2) {
          if (buf.size() >= at + n) {
            const int op = static_cast<std::uint8_t>(buf[0]) & 0x0F;
            std::string p = buf.substr(at, static_cast<std::size_t>(n));
            buf.erase(0, at + static_cast<std::size_t>(n));
            return {op, p};
          }
        }
      }
      if (!fill(timeout_ms)) return {0, ""};
    }
  }
  /// The next text frame (binary data frames before it skipped).
  nlohmann::json text() {
    for (;;) {
      const auto [op, p] = frame();
      if (op == 2) continue;
      EXPECT_EQ(op, 1);
      return nlohmann::json::parse(p);
    }
  }
};

telemetry::TelemetrySample sample(std::int64_t t_ns) {
  telemetry::TelemetrySample s;
  s.stamp_ns = t_ns;
  s.joint_count = static_cast<std::uint32_t>(model().dof());
  return s;
}

/// A server on a free loopback port, without live parameters.
telemetry::VizOptions any_port(std::size_t queue_bytes = 1u << 20) {
  telemetry::VizOptions o;
  o.port = 0;
  o.client_queue_bytes = queue_bytes;
  return o;
}

TEST(VizServer, AdvertisesTheRunsChannelsAndStreamsTfToASubscriber) {
  telemetry::VizServer server(model(), "<robot name=\"r\"/>", nullptr, any_port());
  Client c(server.start());
  const std::string head = c.handshake("foxglove.websocket.v1");
  EXPECT_NE(head.find("101"), std::string::npos) << head;
  EXPECT_NE(head.find("Sec-WebSocket-Protocol: foxglove.websocket.v1"), std::string::npos);
  const auto info = c.text();
  EXPECT_EQ(info["op"], "serverInfo");
  const auto adv = c.text();
  ASSERT_EQ(adv["op"], "advertise");
  std::uint32_t tf = 0;
  std::set<std::string> topics;
  for (const auto& ch : adv["channels"]) {
    topics.insert(ch["topic"].get<std::string>());
    if (ch["topic"] == "/tf") tf = ch["id"];
  }
  for (const char* t : {"/cycle", "/joint_states", "/attitude", "/com", "/servos", "/pushes",
                        "/falls", "/events", "/tf", "/robot_description"})
    EXPECT_EQ(topics.count(t), 1U) << t;
  c.send_text(
      nlohmann::json{{"op", "subscribe"}, {"subscriptions", {{{"id", 7}, {"channelId", tf}}}}}
          .dump());
  std::this_thread::sleep_for(std::chrono::milliseconds(50));  // the server takes the request
  for (int i = 0; i < 4; ++i) server.offer_sample(sample(1'000'000'000 + i * 10'000'000));
  const auto [op, p] = c.frame();
  ASSERT_EQ(op, 2);
  ASSERT_GT(p.size(), 13U);
  EXPECT_EQ(p[0], 1);
  EXPECT_EQ(static_cast<std::uint8_t>(p[1]), 7U);  // our subscription id
  const auto msg = nlohmann::json::parse(p.substr(13));
  EXPECT_EQ(msg["transforms"].size(), model().link_count());
  EXPECT_EQ(msg["transforms"][0]["parent_frame_id"], "world");
  // Parameters without a parameter server: the URDF only, and a refused set.
  c.send_text(R"({"op":"getParameters","parameterNames":[],"id":"g"})");
  auto vals = c.text();
  while (vals["op"] != "parameterValues") vals = c.text();
  ASSERT_EQ(vals["parameters"].size(), 1U);
  EXPECT_EQ(vals["parameters"][0]["value"], "<robot name=\"r\"/>");
  c.send_text(
      R"({"op":"setParameters","parameters":[{"name":"gait.step_height","value":1}],"id":"s"})");
  auto st = c.text();
  while (st["op"] != "status") st = c.text();
  EXPECT_EQ(st["level"], 2);
  EXPECT_EQ(st["id"], "s");
}

TEST(VizServer, AVanishedClientIsDroppedAndTheNextOneServed) {
  telemetry::VizServer server(model(), "<robot/>", nullptr, any_port());
  const int port = server.start();
  {
    Client gone(port);
    gone.handshake("foxglove.websocket.v1");
    gone.send_text(R"({"op":"subscribe","subscriptions":[{"id":1,"channelId":8}]})");
  }  // closed without a close frame
  for (int i = 0; i < 20; ++i) server.offer_event("parameter", "x = 1 (was 0)", 1.0 + i);
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  Client next(port);
  next.handshake("foxglove.websocket.v1");
  EXPECT_EQ(next.text()["op"], "serverInfo");
  next.text();  // advertise
  next.send_text(R"({"op":"subscribe","subscriptions":[{"id":5,"channelId":8}]})");
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  server.offer_event("parameter", "gait.step_height = 0.04 (was 0.03)", 2.0);
  const auto [op, p] = next.frame();
  ASSERT_EQ(op, 2);
  EXPECT_EQ(nlohmann::json::parse(p.substr(13))["detail"], "gait.step_height = 0.04 (was 0.03)");
  EXPECT_EQ(server.stats().clients, 2U);
}

TEST(VizServer, RefusesAClientWithoutTheSubprotocol) {
  telemetry::VizServer server(model(), "<robot/>", nullptr, any_port());
  Client c(server.start());
  EXPECT_NE(c.handshake("other").find("400 Bad Request"), std::string::npos);
}

TEST(VizServer, AStalledClientLosesMessagesAndTheProducerNeverWaits) {
  telemetry::VizServer server(model(), "<robot/>", nullptr, any_port(64 * 1024));
  Client c(server.start());
  c.handshake("foxglove.websocket.v1");
  c.text();
  c.text();
  int rcvbuf = 4096;  // our side buffers little: the server's queue fills soon
  ::setsockopt(c.fd, SOL_SOCKET, SO_RCVBUF, &rcvbuf, sizeof rcvbuf);
  nlohmann::json subs = nlohmann::json::array();
  for (int ch = 1; ch <= 10; ++ch) subs.push_back({{"id", ch}, {"channelId", ch}});
  c.send_text(nlohmann::json{{"op", "subscribe"}, {"subscriptions", subs}}.dump());
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  // 5 s of a run's samples and cycles offered as fast as possible, the client reading nothing.
  control::CycleRecord r;
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < 5000; ++i) {
    r.t_s = 1.0 + i * 1e-3;
    r.cycle = static_cast<std::uint64_t>(i);
    server.offer_cycle(r, 0.0, 0.0);
    if (i % 10 == 0) server.offer_sample(sample(1'000'000'000 + std::int64_t{i} * 1'000'000));
    if (i % 100 == 0) std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  const double offer_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  const auto st = server.stats();
  EXPECT_GT(st.dropped, 0U);
  EXPECT_LT(offer_s, 1.0);  // 50 sleeps of 2 ms: the offers themselves never wait
  server.stop();
}

}  // namespace
