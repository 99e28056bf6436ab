// Fuzzes the Dynamixel streaming parser (both directions) and the Fast status splitter with
// arbitrary bytes fed in arbitrary chunk sizes. Invariants: every packet returned has a valid
// CRC and sizes within its raw bytes; nothing reads or writes out of bounds (ASan/UBSan).
#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include "drivers/dxl/crc.hpp"
#include "drivers/dxl/fast_status.hpp"
#include "drivers/dxl/packet.hpp"
#include "drivers/dxl/packet_parser.hpp"

using namespace capstep::dxl;

namespace {
void check(const Packet& p) {
  if (p.raw_size < kMinPacketSize || p.raw_size > kMaxPacketSize) std::abort();
  const std::uint16_t crc = static_cast<std::uint16_t>(p.raw[p.raw_size - 2] | (p.raw[p.raw_size - 1] << 8));
  if (crc16(p.raw, p.raw_size - 2) != crc) std::abort();
  if (p.data_size + 10 > p.raw_size) std::abort();
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const std::size_t chunk = 1 + data[0] % 64;
  const std::uint16_t fast_len = data[0] % 12;
  PacketParser status(PacketParser::Mode::status);
  PacketParser instr(PacketParser::Mode::instruction);
  if (data[0] & 0x80) status.set_max_length(14 + (data[0] & 0x1F));
  Packet p;
  static FastStatusEntry entries[256];
  for (std::size_t off = 1; off < size; off += chunk) {
    const std::size_t n = off + chunk <= size ? chunk : size - off;
    status.feed(data + off, n);
    instr.feed(data + off, n);
    while (status.next(p)) {
      check(p);
      if (p.is_fast_status()) {
        split_fast_sync_status(p, fast_len, entries);
        const std::uint16_t lens[] = {fast_len, 2, 1};
        split_fast_bulk_status(p, lens, entries);
      }
      // Re-encode what was parsed and parse it again: the round trip must be exact.
      static std::uint8_t buf[2 * kMaxPacketSize];
      const std::size_t m = encode_status({buf, sizeof buf}, p.id, p.error, {p.data, p.data_size});
      if (m > 0 && !p.is_fast_status()) {
        PacketParser again;
        again.feed(buf, m);
        Packet q;
        if (!again.next(q) || q.data_size != p.data_size || q.id != p.id) std::abort();
      }
    }
    while (instr.next(p)) check(p);
  }
  return 0;
}
