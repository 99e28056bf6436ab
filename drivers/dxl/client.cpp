#include "drivers/dxl/client.hpp"

#include "drivers/dxl/packet.hpp"
#include "rt/clock.hpp"

namespace capstep::dxl {

TxResult Client::transact(std::size_t tx_size, std::uint8_t id, Packet& reply) {
  parser_.reset();
  port_.flush_input();
  const std::int64_t deadline = rt::monotonic_now_ns() + timeout_ns_;
  if (tx_size == 0 || !port_.write_all(tx_.data(), tx_size, deadline)) return TxResult::write_failed;
  std::uint8_t rx[512];
  for (;;) {
    const long r = port_.read_some(rx, sizeof rx, deadline);
    if (r <= 0) return TxResult::no_reply;
    parser_.feed(rx, static_cast<std::size_t>(r));
    while (parser_.next(reply)) {
      if (reply.id != id) continue;
      last_error_ = reply.error;
      return reply.error_number() != 0 ? TxResult::status_error : TxResult::ok;
    }
  }
}

TxResult Client::ping(std::uint8_t id, PingInfo& info) {
  Packet reply;
  const TxResult r = transact(encode_ping(tx_, id), id, reply);
  if (r == TxResult::ok && reply.data_size >= 3) {
    info.id = reply.id;
    info.model_number = get_u16(reply.data);
    info.firmware = reply.data[2];
    info.error = reply.error;
  }
  return r;
}

std::vector<PingInfo> Client::ping_all(std::int64_t window_ns) {
  std::vector<PingInfo> found;
  parser_.reset();
  port_.flush_input();
  const std::size_t n = encode_ping(tx_, kBroadcastId);
  if (!port_.write_all(tx_.data(), n, rt::monotonic_now_ns() + timeout_ns_)) return found;
  std::uint8_t rx[512];
  std::int64_t quiet_until = rt::monotonic_now_ns() + window_ns;
  for (;;) {
    const long r = port_.read_some(rx, sizeof rx, quiet_until);
    if (r <= 0) break;
    quiet_until = rt::monotonic_now_ns() + window_ns;  // more may follow
    parser_.feed(rx, static_cast<std::size_t>(r));
    Packet p;
    while (parser_.next(p)) {
      if (p.data_size < 3) continue;
      found.push_back(PingInfo{p.id, get_u16(p.data), p.data[2], p.error});
    }
  }
  return found;
}

TxResult Client::read(std::uint8_t id, std::uint16_t address, std::uint16_t length,
                      std::vector<std::uint8_t>& out) {
  Packet reply;
  const TxResult r = transact(encode_read(tx_, id, address, length), id, reply);
  if (r == TxResult::ok) {
    if (reply.data_size != length) return TxResult::no_reply;
    out.assign(reply.data, reply.data + reply.data_size);
  }
  return r;
}

TxResult Client::write(std::uint8_t id, std::uint16_t address, std::span<const std::uint8_t> data) {
  Packet reply;
  return transact(encode_write(tx_, id, address, data), id, reply);
}

TxResult Client::reboot(std::uint8_t id) {
  Packet reply;
  return transact(encode_reboot(tx_, id), id, reply);
}

TxResult Client::factory_reset(std::uint8_t id, FactoryReset option) {
  Packet reply;
  return transact(encode_factory_reset(tx_, id, option), id, reply);
}

}  // namespace capstep::dxl
