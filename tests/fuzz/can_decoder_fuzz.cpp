// Fuzzes the CAN receive path: arbitrary records (any size up to CANFD_MTU, any ID and flags)
// go through a SOCK_SEQPACKET pair into CanSocket::drain (record checks, error-frame
// classification, user-space filters) and then into the Xsens decoder.
#include <sys/socket.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include "drivers/can/can_socket.hpp"
#include "drivers/can/xsens.hpp"

using namespace capstep::can;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static int fds[2] = {-1, -1};
  static CanSocket* sock = nullptr;
  if (sock == nullptr) {
    if (socketpair(AF_UNIX, SOCK_SEQPACKET | SOCK_NONBLOCK, 0, fds) != 0) std::abort();
    sock = new CanSocket(CanSocket::adopt(fds[0]));
    const Filter f[] = {{0x000, 0x700}, {0x123 | kInvFilter, kExactSffMask}};
    sock->set_filters(f);
  }
  XsensDecoder decoder;
  std::array<Frame, 64> out{};
  std::size_t off = 0;
  int queued = 0;
  while (off < size) {
    const std::size_t len = data[off] % 73;  // 0..72: short, classic and FD-sized records
    ++off;
    std::uint8_t rec[72] = {};
    for (std::size_t i = 0; i < len && off < size; ++i) rec[i] = data[off++];
    if (::send(fds[1], rec, len, MSG_DONTWAIT) >= 0) ++queued;
    if (queued >= 48 || off >= size) {
      const std::size_t n = sock->drain(out);
      for (std::size_t k = 0; k < n; ++k) {
        if (out[k].len > 8) std::abort();
        if (decoder.on_frame(out[k])) {
          const auto& s = decoder.sample();
          for (double v : s.acceleration_m_s2)
            if (!std::isfinite(v) || std::fabs(v) > 128.1) std::abort();
          for (double v : s.quaternion_wxyz)
            if (std::fabs(v) > 1.0001) std::abort();
        }
      }
      queued = 0;
    }
  }
  while (sock->drain(out) > 0) {
  }
  return 0;
}
