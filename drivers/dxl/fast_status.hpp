#pragma once
/// The combined status packet that answers a Fast Sync Read (0x8A) or Fast Bulk Read (0x9A) on
/// X-series servos: ID 0xFE, not byte-stuffed, and per device `[ERR, ID, data..., CRC_L, CRC_H]`
/// where each embedded CRC is the running CRC from the packet's first byte through that device's
/// data (the last one is the packet CRC). See protocols.md section 1.3.
#include <cstddef>
#include <cstdint>
#include <span>

#include "drivers/dxl/packet_parser.hpp"

namespace capstep::dxl {

/// One device's part of a Fast status packet. `data` points into the parsed packet.
struct FastStatusEntry {
  std::uint8_t id = 0;
  std::uint8_t error = 0;
  const std::uint8_t* data = nullptr;
  std::uint16_t length = 0;
};

/// Splits a Fast Sync Read status with `length` data bytes per device into `out`.
/// Returns the number of leading entries whose running CRC checked (all of them for a good
/// packet); returns 0 for a packet that is not a Fast status or has the wrong size.
std::size_t split_fast_sync_status(const Packet& packet, std::uint16_t length,
                                   std::span<FastStatusEntry> out) noexcept;

/// Same for a Fast Bulk Read status, with the per-device data lengths in `lengths`
/// (in the order of the request).
std::size_t split_fast_bulk_status(const Packet& packet, std::span<const std::uint16_t> lengths,
                                   std::span<FastStatusEntry> out) noexcept;

/// Builds a Fast status packet (the emulator's side). `entries` give id, error and data.
/// Returns the size, or 0 if it does not fit.
std::size_t encode_fast_status(std::span<std::uint8_t> buffer,
                               std::span<const FastStatusEntry> entries) noexcept;

}  // namespace capstep::dxl
