#include "drivers/can/can_socket.hpp"

#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <sys/uio.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <string>
#include <utility>

#include "rt/clock.hpp"

namespace capstep::can {

static_assert(sizeof(can_frame) == 16 && CAN_MTU == 16);
static_assert(kErrFlag == CAN_ERR_FLAG && kEffFlag == CAN_EFF_FLAG && kRtrFlag == CAN_RTR_FLAG);

struct CanSocket::Buffers {
  static constexpr std::size_t kCmsgSize = CMSG_SPACE(sizeof(timespec)) + CMSG_SPACE(sizeof(std::uint32_t));
  std::array<mmsghdr, kBatch> msgs{};
  std::array<iovec, kBatch> iov{};
  std::array<std::array<std::uint8_t, CANFD_MTU>, kBatch> records{};
  std::array<std::array<std::uint8_t, kCmsgSize>, kBatch> cmsg{};
};

CanSocket::CanSocket(int fd, bool owns) : fd_(fd), owns_(owns) { init_buffers(); }

void CanSocket::init_buffers() {
  buffers_ = new Buffers();
  const int on = 1;
  // Receive timestamps; harmless where unsupported.
  setsockopt(fd_, SOL_SOCKET, SO_TIMESTAMPNS, &on, sizeof on);
  setsockopt(fd_, SOL_SOCKET, SO_RXQ_OVFL, &on, sizeof on);
}

CanSocket CanSocket::open_interface(const std::string& interface) {
  const int fd = ::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (fd < 0) {
    const int err = errno;
    if (err == EAFNOSUPPORT)
      throw std::runtime_error(
          "CAN interface " + interface +
          ": this kernel has no SocketCAN (socket(AF_CAN) failed with EAFNOSUPPORT); load the "
          "modules (`sudo modprobe can_raw`) or use a kernel built with CONFIG_CAN");
    throw std::runtime_error("CAN interface " + interface + ": socket(AF_CAN): " + std::strerror(err));
  }
  const unsigned index = if_nametoindex(interface.c_str());
  if (index == 0) {
    ::close(fd);
    throw std::runtime_error("CAN interface " + interface +
                             ": no such interface (check `ip link show`; bring it up with `sudo ip "
                             "link set " + interface + " up type can bitrate 1000000`, or for a "
                             "virtual bus `sudo ip link add dev vcan0 type vcan && sudo ip link "
                             "set up vcan0`)");
  }
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = static_cast<int>(index);
  if (::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
    const int err = errno;
    ::close(fd);
    throw std::runtime_error("CAN interface " + interface + ": bind: " + std::strerror(err));
  }
  return CanSocket(fd, true);
}

CanSocket CanSocket::open_unix(const std::string& path) {
  sockaddr_un addr{};
  if (path.empty() || path.size() >= sizeof addr.sun_path)
    throw std::runtime_error("CAN unix socket '" + path + "': the path must have 1.." +
                             std::to_string(sizeof addr.sun_path - 1) + " characters");
  const int fd = ::socket(AF_UNIX, SOCK_SEQPACKET | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd < 0)
    throw std::runtime_error("CAN unix socket " + path + ": socket: " + std::strerror(errno));
  addr.sun_family = AF_UNIX;
  std::memcpy(addr.sun_path, path.c_str(), path.size());
  // A non-blocking connect on a unix socket completes at once or fails (no EINPROGRESS).
  if (::connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
    const int err = errno;
    ::close(fd);
    if (err == ENOENT || err == ECONNREFUSED)
      throw std::runtime_error("CAN unix socket " + path + ": " + std::strerror(err) +
                               " (nothing serves it: start the emulator first, or give the "
                               "robot's `interface:` instead)");
    if (err == EACCES)
      throw std::runtime_error("CAN unix socket " + path +
                               ": permission denied (run as the user that owns the socket)");
    throw std::runtime_error("CAN unix socket " + path + ": connect: " + std::strerror(err));
  }
  return CanSocket(fd, true);
}

CanSocket CanSocket::adopt(int fd, bool owns_fd) { return CanSocket(fd, owns_fd); }

CanSocket::~CanSocket() { close(); }

void CanSocket::close() noexcept {
  if (fd_ >= 0 && owns_) ::close(fd_);
  fd_ = -1;
  delete buffers_;
  buffers_ = nullptr;
}

CanSocket::CanSocket(CanSocket&& o) noexcept
    : fd_(std::exchange(o.fd_, -1)),
      owns_(o.owns_),
      kernel_filtering_(o.kernel_filtering_),
      filters_(std::move(o.filters_)),
      counters_(o.counters_),
      state_(o.state_),
      last_rxq_drops_(o.last_rxq_drops_),
      buffers_(std::exchange(o.buffers_, nullptr)) {}

CanSocket& CanSocket::operator=(CanSocket&& o) noexcept {
  if (this != &o) {
    close();
    fd_ = std::exchange(o.fd_, -1);
    owns_ = o.owns_;
    kernel_filtering_ = o.kernel_filtering_;
    filters_ = std::move(o.filters_);
    counters_ = o.counters_;
    state_ = o.state_;
    last_rxq_drops_ = o.last_rxq_drops_;
    buffers_ = std::exchange(o.buffers_, nullptr);
  }
  return *this;
}

bool CanSocket::set_filters(std::span<const Filter> filters) {
  filters_.assign(filters.begin(), filters.end());
  std::vector<can_filter> k;
  for (const auto& f : filters) k.push_back(can_filter{f.id, f.mask});
  if (filters.empty()) k.push_back(can_filter{0, 0});  // the default catch-all
  const int r = setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_FILTER, k.data(),
                           static_cast<socklen_t>(k.size() * sizeof(can_filter)));
  kernel_filtering_ = r == 0 && !filters.empty();
  return kernel_filtering_;
}

bool CanSocket::set_error_mask(std::uint32_t mask) {
  const can_err_mask_t m = mask;
  return setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &m, sizeof m) == 0;
}

bool CanSocket::set_loopback(bool on) {
  const int v = on ? 1 : 0;
  return setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_LOOPBACK, &v, sizeof v) == 0;
}

bool CanSocket::set_recv_own_messages(bool on) {
  const int v = on ? 1 : 0;
  return setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_RECV_OWN_MSGS, &v, sizeof v) == 0;
}

bool CanSocket::passes(std::uint32_t can_id) const noexcept {
  if (filters_.empty()) return true;
  for (const auto& f : filters_) {
    const bool inv = (f.id & kInvFilter) != 0;
    const std::uint32_t fid = f.id & ~kInvFilter;
    const bool match = (can_id & f.mask) == (fid & f.mask);
    if (match != inv) return true;
  }
  return false;
}

void CanSocket::on_error_frame(const Frame& f) noexcept {
  ++counters_.error_frames;
  const std::uint32_t cls = f.can_id & CAN_ERR_MASK;
  if (cls & CAN_ERR_TX_TIMEOUT) ++counters_.tx_timeouts;
  if (cls & CAN_ERR_LOSTARB) ++counters_.lost_arbitration;
  if (cls & CAN_ERR_CRTL) {
    const std::uint8_t c = f.data[1];
    if (c & CAN_ERR_CRTL_RX_OVERFLOW) ++counters_.rx_overflow;
    if (c & CAN_ERR_CRTL_TX_OVERFLOW) ++counters_.tx_overflow;
    if (c & (CAN_ERR_CRTL_RX_WARNING | CAN_ERR_CRTL_TX_WARNING)) {
      ++counters_.error_warning;
      state_.error_warning = true;
    }
    if (c & (CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_PASSIVE)) {
      ++counters_.error_passive;
      state_.error_passive = true;
    }
    if (c & CAN_ERR_CRTL_ACTIVE) {
      state_.error_passive = false;
      state_.error_warning = false;
    }
  }
  if (cls & CAN_ERR_PROT) ++counters_.protocol_errors;
  if (cls & CAN_ERR_ACK) ++counters_.ack_errors;
  if (cls & CAN_ERR_BUSERROR) ++counters_.bus_errors;
  if (cls & CAN_ERR_BUSOFF) {
    ++counters_.bus_off;
    state_.bus_off = true;
  }
  if (cls & CAN_ERR_RESTARTED) {
    ++counters_.restarted;
    state_.bus_off = false;
    state_.error_passive = false;
    state_.error_warning = false;
  }
  if (cls & CAN_ERR_CNT) {
    state_.tx_error_count = f.data[6];
    state_.rx_error_count = f.data[7];
  }
}

std::size_t CanSocket::drain(std::span<Frame> out) noexcept {
  if (fd_ < 0 || buffers_ == nullptr) return 0;
  Buffers& b = *buffers_;
  std::size_t stored = 0;
  for (;;) {
    // Never read more than the caller can take: the rest stays queued for the next call.
    const std::size_t want = std::min(kBatch, out.size() - stored);
    if (want == 0) break;
    for (std::size_t i = 0; i < want; ++i) {
      b.iov[i] = iovec{b.records[i].data(), b.records[i].size()};
      msghdr& h = b.msgs[i].msg_hdr;
      h = msghdr{};
      h.msg_iov = &b.iov[i];
      h.msg_iovlen = 1;
      h.msg_control = b.cmsg[i].data();
      h.msg_controllen = b.cmsg[i].size();
      b.msgs[i].msg_len = 0;
    }
    const int n = recvmmsg(fd_, b.msgs.data(), static_cast<unsigned>(want), MSG_DONTWAIT, nullptr);
    if (n <= 0) break;  // EAGAIN: drained (or an error: try again next cycle)
    const std::int64_t now = rt::monotonic_now_ns();
    for (int i = 0; i < n; ++i) {
      const auto& m = b.msgs[static_cast<std::size_t>(i)];
      if (m.msg_len != CAN_MTU || (m.msg_hdr.msg_flags & MSG_TRUNC)) {
        ++counters_.bad_records;
        continue;
      }
      can_frame cf;
      std::memcpy(&cf, b.records[static_cast<std::size_t>(i)].data(), sizeof cf);
      Frame f;
      f.can_id = cf.can_id;
      f.len = cf.len > 8 ? 8 : cf.len;
      std::memcpy(f.data.data(), cf.data, 8);
      f.rx_monotonic_ns = now;
      for (cmsghdr* c = CMSG_FIRSTHDR(&m.msg_hdr); c != nullptr;
           c = CMSG_NXTHDR(const_cast<msghdr*>(&m.msg_hdr), c)) {
        if (c->cmsg_level != SOL_SOCKET) continue;
        if (c->cmsg_type == SCM_TIMESTAMPNS) {
          timespec ts;
          std::memcpy(&ts, CMSG_DATA(c), sizeof ts);
          f.rx_realtime_ns = rt::from_timespec(ts);
        } else if (c->cmsg_type == SO_RXQ_OVFL) {
          std::uint32_t drops;
          std::memcpy(&drops, CMSG_DATA(c), sizeof drops);
          if (drops > last_rxq_drops_) counters_.rx_queue_dropped += drops - last_rxq_drops_;
          last_rxq_drops_ = drops;
        }
      }
      if (f.can_id & kErrFlag) {
        on_error_frame(f);
        continue;
      }
      if (!passes(f.can_id)) {
        ++counters_.filtered_out;
        continue;
      }
      out[stored++] = f;
      ++counters_.frames;
    }
    if (static_cast<std::size_t>(n) < want) break;
  }
  return stored;
}

bool CanSocket::send(std::uint32_t can_id, const std::uint8_t* data, std::uint8_t len) noexcept {
  can_frame cf{};
  cf.can_id = can_id;
  cf.len = len > 8 ? 8 : len;
  if (cf.len > 0) std::memcpy(cf.data, data, cf.len);
  const ssize_t w = ::send(fd_, &cf, sizeof cf, MSG_DONTWAIT | MSG_NOSIGNAL);
  if (w != static_cast<ssize_t>(sizeof cf)) {
    ++counters_.send_failures;
    return false;
  }
  return true;
}

std::string describe_error_frame(const Frame& f) {
  std::string s;
  const std::uint32_t cls = f.can_id & CAN_ERR_MASK;
  auto add = [&](const char* t) { s += (s.empty() ? "" : ", ") + std::string(t); };
  if (cls & CAN_ERR_TX_TIMEOUT) add("tx timeout");
  if (cls & CAN_ERR_LOSTARB) add("lost arbitration");
  if (cls & CAN_ERR_CRTL) add("controller");
  if (cls & CAN_ERR_PROT) add("protocol violation");
  if (cls & CAN_ERR_TRX) add("transceiver");
  if (cls & CAN_ERR_ACK) add("no ack");
  if (cls & CAN_ERR_BUSOFF) add("bus off");
  if (cls & CAN_ERR_BUSERROR) add("bus error");
  if (cls & CAN_ERR_RESTARTED) add("restarted");
  return s.empty() ? "none" : s;
}

}  // namespace capstep::can
