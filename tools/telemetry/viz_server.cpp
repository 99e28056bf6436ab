#include "tools/telemetry/viz_server.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <pthread.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <stdexcept>
#include <thread>
#include <vector>

#include "rt/spsc_ring.hpp"
#include "tools/telemetry/run_messages.hpp"
#include "tools/telemetry/tf_channel.hpp"
#include "tools/telemetry/viz_client.hpp"
#include "tools/telemetry/viz_protocol.hpp"

namespace capstep::telemetry {
namespace {

constexpr std::string_view kSubprotocol = "foxglove.websocket.v1";

struct CycleFeed {
  control::CycleRecord record;
  double true_y_m, true_ydot_m_s;
};

struct EventFeed {
  std::array<char, 32> kind{};
  std::array<char, 160> detail{};
  double t_s = 0.0;
};

template <std::size_t N>
void copy_text(std::string_view from, std::array<char, N>& to) noexcept {
  const std::size_t n = std::min(from.size(), N - 1);
  std::memcpy(to.data(), from.data(), n);
  to[n] = '\0';
}

std::uint64_t wall_time_ns() {
  timespec t{};
  ::clock_gettime(CLOCK_REALTIME, &t);
  return static_cast<std::uint64_t>(t.tv_sec) * 1000000000U + static_cast<std::uint64_t>(t.tv_nsec);
}

std::vector<std::string> joint_names(const control::RobotModel& model) {
  std::vector<std::string> names;
  for (std::size_t j = 0; j < model.dof(); ++j) names.push_back(model.joint(j).name);
  return names;
}

}  // namespace

struct VizServer::Impl : MessageSink {
  Impl(const control::RobotModel& m, std::string urdf, ParamServer* p, VizOptions o)
      : options(std::move(o)),
        protocol(m, std::move(urdf), p),
        messages(joint_names(m), *this),
        tf(m),
        tf_every(std::max<std::uint64_t>(
            1, static_cast<std::uint64_t>(std::llround(kTelemetrySampleHz / options.tf_hz)))) {}

  // The run's messages, to every client subscribed to their channel.
  bool wants(RunChannel c) const override { return subscribed(channel_id(c)); }
  void message(RunChannel c, std::uint64_t log_time_ns, std::string_view text) override {
    publish(channel_id(c), log_time_ns, text);
  }

  bool subscribed(std::uint32_t channel) const {
    for (const auto& c : clients)
      if (c->subscription(channel)) return true;
    return false;
  }
  /// One message to every subscriber of `channel`: the binary frame's header carries each
  /// client's own subscription id.
  void publish(std::uint32_t channel, std::uint64_t log_time_ns, std::string_view text) {
    message_data_frame(0, log_time_ns, text, frame);
    for (const auto& c : clients) {
      if (const auto sub = c->subscription(channel)) {
        set_subscription_id(*sub, frame);
        c->send_data(frame);
      }
    }
  }

  void serve();
  void accept_clients();
  void drain_feed();
  void publish_totals();

  VizOptions options;
  VizProtocol protocol;
  RunMessages messages;
  TfEncoder tf;
  JsonWriter json;
  std::string frame;
  std::uint64_t tf_every, samples = 0, polls = 0;
  rt::SpscRing<CycleFeed> cycles{4096};            // 4 s at 1 kHz
  rt::SpscRing<TelemetrySample> sample_feed{512};  // 5 s at 100 Hz
  rt::SpscRing<EventFeed> event_feed{64};          // parameter changes, seldom
  std::vector<std::unique_ptr<VizClient>> clients;
  int listen_fd = -1, port = -1;
  std::thread thread;
  std::atomic<bool> stop{false};
  std::atomic<std::uint64_t> accepted{0}, sent_messages{0}, sent_bytes{0}, dropped{0};
  std::uint64_t gone_messages = 0, gone_bytes = 0, gone_dropped = 0;  // of closed clients
};

VizServer::VizServer(const control::RobotModel& model, std::string urdf_text, ParamServer* params,
                     VizOptions options)
    : impl_(std::make_unique<Impl>(model, std::move(urdf_text), params, std::move(options))) {}

VizServer::~VizServer() { stop(); }

int VizServer::start() {
  Impl& s = *impl_;
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<std::uint16_t>(s.options.port));
  const std::string where = s.options.address + ":" + std::to_string(s.options.port);
  if (s.options.port < 0 || s.options.port > 65535 ||
      ::inet_pton(AF_INET, s.options.address.c_str(), &addr.sin_addr) != 1)
    throw std::runtime_error("the live stream " + where +
                             ": not an IPv4 address and port; use e.g. --viz 8765");
  s.listen_fd = ::socket(AF_INET, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  const int one = 1;
  ::setsockopt(s.listen_fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  if (s.listen_fd < 0 ||
      ::bind(s.listen_fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0 ||
      ::listen(s.listen_fd, 8) != 0) {
    const std::string why = std::strerror(errno);
    if (s.listen_fd >= 0) ::close(s.listen_fd);
    s.listen_fd = -1;
    throw std::runtime_error("the live stream " + where + ": cannot listen (" + why +
                             "); choose another port (--viz PORT, 0: any free one)");
  }
  socklen_t n = sizeof addr;
  ::getsockname(s.listen_fd, reinterpret_cast<sockaddr*>(&addr), &n);
  s.port = ntohs(addr.sin_port);
  s.stop.store(false);
  s.thread = std::thread([&s] { s.serve(); });
  return s.port;
}

int VizServer::port() const noexcept { return impl_->port; }

void VizServer::stop() {
  Impl& s = *impl_;
  s.stop.store(true);
  if (s.thread.joinable()) s.thread.join();
  s.clients.clear();
  if (s.listen_fd >= 0) ::close(s.listen_fd);
  s.listen_fd = -1;
}

void VizServer::offer_cycle(const control::CycleRecord& r, double true_y_m,
                            double true_ydot_m_s) noexcept {
  impl_->cycles.try_push(CycleFeed{r, true_y_m, true_ydot_m_s});
}

void VizServer::offer_sample(const TelemetrySample& s) noexcept { impl_->sample_feed.try_push(s); }

void VizServer::offer_event(std::string_view kind, std::string_view detail, double t_s) noexcept {
  EventFeed e;
  copy_text(kind, e.kind);
  copy_text(detail, e.detail);
  e.t_s = t_s;
  impl_->event_feed.try_push(e);
}

VizStats VizServer::stats() const noexcept {
  const Impl& s = *impl_;
  VizStats out;
  out.clients = s.accepted.load();
  out.messages = s.sent_messages.load();
  out.bytes = s.sent_bytes.load();
  out.dropped = s.dropped.load();
  out.feed_dropped = s.cycles.dropped() + s.sample_feed.dropped() + s.event_feed.dropped();
  return out;
}

void VizServer::Impl::accept_clients() {
  for (;;) {
    const int fd = ::accept4(listen_fd, nullptr, nullptr, SOCK_CLOEXEC);
    if (fd < 0) return;
    if (clients.size() >= options.max_clients) {
      ::close(fd);
      continue;
    }
    clients.push_back(std::make_unique<VizClient>(fd, options.client_queue_bytes));
    accepted.fetch_add(1);
  }
}

void VizServer::Impl::drain_feed() {
  CycleFeed c;
  while (cycles.try_pop(c)) messages.write_cycle(c.record, c.true_y_m, c.true_ydot_m_s);
  EventFeed e;
  while (event_feed.try_pop(e)) messages.write_event(e.kind.data(), e.detail.data(), e.t_s);
  while (const TelemetrySample* s = sample_feed.front()) {
    messages.write_sample(*s);
    if (samples++ % tf_every == 0 && subscribed(protocol.tf_channel())) {
      tf.encode(*s, messages.log_time(s->stamp_ns), json);
      publish(protocol.tf_channel(), messages.log_time(s->stamp_ns), json.view());
    }
    sample_feed.pop();
  }
}

void VizServer::Impl::serve() {
  // Below the logger: the stream is the first thing to give way when the CPU is short.
  ::setpriority(PRIO_PROCESS, static_cast<id_t>(::syscall(SYS_gettid)), 10);
  ::pthread_setname_np(::pthread_self(), "capstep-viz");  // for top -H and ps -L
  std::vector<pollfd> fds;
  while (!stop.load()) {
    fds.assign(1, pollfd{listen_fd, POLLIN, 0});
    for (const auto& c : clients)
      fds.push_back({c->fd(), static_cast<short>(POLLIN | (c->wants_write() ? POLLOUT : 0)), 0});
    ::poll(fds.data(), fds.size(), 10);  // 10 ms: the feed is drained at 100 Hz
    if ((fds[0].revents & POLLIN) != 0) accept_clients();
    for (auto& c : clients) {
      const bool was_open = c->open();
      const auto requests = c->read(kSubprotocol);
      if (!was_open && c->open()) protocol.greet(*c);
      for (const std::string& request : requests) {
        if (const auto latched = protocol.handle(request, *c)) {
          // A new subscriber to /robot_description gets the URDF at once (it never changes).
          encode_robot_description(protocol.urdf(), json);
          message_data_frame(*latched, wall_time_ns(), json.view(), frame);
          c->send_data(frame);
        }
      }
    }
    drain_feed();
    // Parameter changes from any path (the stream, `capstep param`): every 10th pass.
    if (++polls % 10 == 0) protocol.push_parameter_updates(clients);
    for (auto it = clients.begin(); it != clients.end();) {
      VizClient& c = **it;
      c.flush();
      if (!c.closed()) {
        ++it;
        continue;
      }
      gone_messages += c.sent_messages();
      gone_bytes += c.sent_bytes();
      gone_dropped += c.dropped();
      it = clients.erase(it);
    }
    publish_totals();
  }
  for (const auto& c : clients) c->flush();
  publish_totals();
}

void VizServer::Impl::publish_totals() {
  std::uint64_t m = gone_messages, b = gone_bytes, d = gone_dropped;
  for (const auto& c : clients) {
    m += c->sent_messages();
    b += c->sent_bytes();
    d += c->dropped();
  }
  sent_messages.store(m);
  sent_bytes.store(b);
  dropped.store(d);
}

}  // namespace capstep::telemetry
