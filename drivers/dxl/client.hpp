#pragma once
/// Single-servo Protocol 2.0 transactions for tools and configuration (not the loop: these
/// wait up to `timeout_ns` per transaction and may be called with a generous timeout).
/// The bus master owns the loop's traffic; this is the `capstep dxl` side.
#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include "drivers/dxl/packet_parser.hpp"
#include "drivers/dxl/protocol.hpp"
#include "drivers/serial_port.hpp"

namespace capstep::dxl {

enum class TxResult : std::uint8_t { ok, no_reply, status_error, write_failed };

/// What a ping answers.
struct PingInfo {
  std::uint8_t id = 0;
  std::uint16_t model_number = 0;
  std::uint8_t firmware = 0;
  std::uint8_t error = 0;
};

class Client {
 public:
  explicit Client(drivers::SerialPort& port, std::int64_t timeout_ns = 50'000'000)
      : port_(port), timeout_ns_(timeout_ns) {}

  /// Pings one servo; `info` filled on ok.
  TxResult ping(std::uint8_t id, PingInfo& info);
  /// Broadcast ping: every servo answers; collects replies until `window_ns` passes quietly.
  std::vector<PingInfo> ping_all(std::int64_t window_ns);
  TxResult read(std::uint8_t id, std::uint16_t address, std::uint16_t length,
                std::vector<std::uint8_t>& out);
  TxResult write(std::uint8_t id, std::uint16_t address, std::span<const std::uint8_t> data);
  TxResult reboot(std::uint8_t id);
  TxResult factory_reset(std::uint8_t id, FactoryReset option);
  /// ERR byte of the last status (alert bit and error number).
  std::uint8_t last_error() const noexcept { return last_error_; }
  drivers::SerialPort& port() noexcept { return port_; }

 private:
  TxResult transact(std::size_t tx_size, std::uint8_t id, Packet& reply);
  drivers::SerialPort& port_;
  std::int64_t timeout_ns_;
  PacketParser parser_;
  std::uint8_t last_error_ = 0;
  std::vector<std::uint8_t> tx_ = std::vector<std::uint8_t>(512);
};

}  // namespace capstep::dxl
