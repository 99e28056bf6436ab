#include "drivers/dxl/packet.hpp"

#include <cstring>

#include "drivers/dxl/crc.hpp"

namespace capstep::dxl {

const char* status_error_name(std::uint8_t error_number) noexcept {
  switch (static_cast<StatusError>(error_number & kErrorNumberMask)) {
    case StatusError::none: return "none";
    case StatusError::result_fail: return "result fail";
    case StatusError::instruction: return "instruction error";
    case StatusError::crc: return "CRC error";
    case StatusError::data_range: return "data range error";
    case StatusError::data_length: return "data length error";
    case StatusError::data_limit: return "data limit error";
    case StatusError::access: return "access error";
  }
  return "unknown error";
}

void PacketBuilder::begin(std::uint8_t id, std::uint8_t inst) noexcept {
  size_ = 0;
  overflow_ = cap_ < kHeaderSize + 1;
  if (overflow_) return;
  buf_[0] = 0xFF;
  buf_[1] = 0xFF;
  buf_[2] = 0xFD;
  buf_[3] = 0x00;
  buf_[4] = id;
  buf_[5] = 0;
  buf_[6] = 0;
  buf_[7] = inst;
  size_ = kHeaderSize + 1;
}

void PacketBuilder::u8(std::uint8_t v) noexcept {
  if (size_ + 1 > cap_) {
    overflow_ = true;
    return;
  }
  buf_[size_++] = v;
}

void PacketBuilder::u16(std::uint16_t v) noexcept {
  u8(static_cast<std::uint8_t>(v & 0xFF));
  u8(static_cast<std::uint8_t>(v >> 8));
}

void PacketBuilder::u32(std::uint32_t v) noexcept {
  u16(static_cast<std::uint16_t>(v & 0xFFFF));
  u16(static_cast<std::uint16_t>(v >> 16));
}

void PacketBuilder::bytes(const std::uint8_t* data, std::size_t n) noexcept {
  if (size_ + n > cap_) {
    overflow_ = true;
    return;
  }
  if (n > 0) std::memcpy(buf_ + size_, data, n);
  size_ += n;
}

std::uint16_t PacketBuilder::running_crc() const noexcept { return crc16(buf_, size_); }

std::size_t PacketBuilder::finish(bool stuff) noexcept {
  if (overflow_ || size_ < kHeaderSize + 1) return 0;
  // Count the FF FF FD triples from the instruction byte to the last parameter.
  std::size_t extra = 0;
  if (stuff) {
    for (std::size_t i = kHeaderSize; i + 2 < size_; ++i) {
      if (buf_[i] == 0xFF && buf_[i + 1] == 0xFF && buf_[i + 2] == 0xFD) {
        ++extra;
        i += 2;
      }
    }
  }
  const std::size_t stuffed = size_ + extra;
  if (stuffed + 2 > cap_ || stuffed + 2 - kHeaderSize > kMaxLength) {
    overflow_ = true;
    return 0;
  }
  if (extra > 0) {
    // Walk backwards so each byte moves once, in place: FF FF FD cannot overlap itself, so a
    // backward match finds the same triples as the forward scan above.
    std::size_t dst = stuffed;
    for (std::size_t j = size_; j-- > kHeaderSize && dst > j;) {
      const bool triple_end =
          j >= kHeaderSize + 2 && buf_[j] == 0xFD && buf_[j - 1] == 0xFF && buf_[j - 2] == 0xFF;
      if (triple_end) buf_[--dst] = 0xFD;
      buf_[--dst] = buf_[j];
    }
  }
  size_ = stuffed;
  const std::size_t length_field = size_ + 2 - kHeaderSize;
  buf_[5] = static_cast<std::uint8_t>(length_field & 0xFF);
  buf_[6] = static_cast<std::uint8_t>(length_field >> 8);
  const std::uint16_t crc = crc16(buf_, size_);
  buf_[size_++] = static_cast<std::uint8_t>(crc & 0xFF);
  buf_[size_++] = static_cast<std::uint8_t>(crc >> 8);
  return size_;
}

namespace {
std::size_t simple(Buffer out, std::uint8_t id, Instruction inst) noexcept {
  PacketBuilder b(out.data(), out.size());
  b.begin(id, inst);
  return b.finish();
}

std::size_t addressed(Buffer out, std::uint8_t id, Instruction inst, std::uint16_t address,
                      Bytes data) noexcept {
  PacketBuilder b(out.data(), out.size());
  b.begin(id, inst);
  b.u16(address);
  b.bytes(data.data(), data.size());
  return b.finish();
}

std::size_t sync_read(Buffer out, Instruction inst, std::uint16_t address, std::uint16_t length,
                      Bytes ids) noexcept {
  PacketBuilder b(out.data(), out.size());
  b.begin(kBroadcastId, inst);
  b.u16(address);
  b.u16(length);
  b.bytes(ids.data(), ids.size());
  return b.finish();
}

std::size_t bulk_read(Buffer out, Instruction inst, std::span<const BulkReadItem> items) noexcept {
  PacketBuilder b(out.data(), out.size());
  b.begin(kBroadcastId, inst);
  for (const auto& it : items) {
    b.u8(it.id);
    b.u16(it.address);
    b.u16(it.length);
  }
  return b.finish();
}
}  // namespace

std::size_t encode_ping(Buffer out, std::uint8_t id) noexcept {
  return simple(out, id, Instruction::ping);
}

std::size_t encode_read(Buffer out, std::uint8_t id, std::uint16_t address,
                        std::uint16_t length) noexcept {
  PacketBuilder b(out.data(), out.size());
  b.begin(id, Instruction::read);
  b.u16(address);
  b.u16(length);
  return b.finish();
}

std::size_t encode_write(Buffer out, std::uint8_t id, std::uint16_t address, Bytes data) noexcept {
  return addressed(out, id, Instruction::write, address, data);
}

std::size_t encode_reg_write(Buffer out, std::uint8_t id, std::uint16_t address,
                             Bytes data) noexcept {
  return addressed(out, id, Instruction::reg_write, address, data);
}

std::size_t encode_action(Buffer out, std::uint8_t id) noexcept {
  return simple(out, id, Instruction::action);
}

std::size_t encode_reboot(Buffer out, std::uint8_t id) noexcept {
  return simple(out, id, Instruction::reboot);
}

std::size_t encode_clear(Buffer out, std::uint8_t id) noexcept {
  static constexpr std::uint8_t kKey[] = {0x01, 0x44, 0x58, 0x4C, 0x22};
  PacketBuilder b(out.data(), out.size());
  b.begin(id, Instruction::clear);
  b.bytes(kKey, sizeof kKey);
  return b.finish();
}

std::size_t encode_factory_reset(Buffer out, std::uint8_t id, FactoryReset option) noexcept {
  PacketBuilder b(out.data(), out.size());
  b.begin(id, Instruction::factory_reset);
  b.u8(static_cast<std::uint8_t>(option));
  return b.finish();
}

std::size_t encode_sync_read(Buffer out, std::uint16_t address, std::uint16_t length,
                             Bytes ids) noexcept {
  return sync_read(out, Instruction::sync_read, address, length, ids);
}

std::size_t encode_fast_sync_read(Buffer out, std::uint16_t address, std::uint16_t length,
                                  Bytes ids) noexcept {
  return sync_read(out, Instruction::fast_sync_read, address, length, ids);
}

std::size_t encode_sync_write(Buffer out, std::uint16_t address, std::uint16_t length, Bytes ids,
                              Bytes data) noexcept {
  if (data.size() != ids.size() * length) return 0;
  PacketBuilder b(out.data(), out.size());
  b.begin(kBroadcastId, Instruction::sync_write);
  b.u16(address);
  b.u16(length);
  for (std::size_t k = 0; k < ids.size(); ++k) {
    b.u8(ids[k]);
    b.bytes(data.data() + k * length, length);
  }
  return b.finish();
}

std::size_t encode_bulk_read(Buffer out, std::span<const BulkReadItem> items) noexcept {
  return bulk_read(out, Instruction::bulk_read, items);
}

std::size_t encode_fast_bulk_read(Buffer out, std::span<const BulkReadItem> items) noexcept {
  return bulk_read(out, Instruction::fast_bulk_read, items);
}

std::size_t encode_bulk_write(Buffer out, std::span<const BulkWriteItem> items) noexcept {
  PacketBuilder b(out.data(), out.size());
  b.begin(kBroadcastId, Instruction::bulk_write);
  for (const auto& it : items) {
    b.u8(it.id);
    b.u16(it.address);
    b.u16(it.length);
    b.bytes(it.data, it.length);
  }
  return b.finish();
}

std::size_t encode_status(Buffer out, std::uint8_t id, std::uint8_t error, Bytes data) noexcept {
  PacketBuilder b(out.data(), out.size());
  b.begin(id, Instruction::status);
  b.u8(error);
  b.bytes(data.data(), data.size());
  return b.finish();
}

}  // namespace capstep::dxl
