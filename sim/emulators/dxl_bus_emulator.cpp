#include "sim/emulators/dxl_bus_emulator.hpp"

#include <poll.h>
#include <unistd.h>

#include <sys/socket.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstring>
#include <stdexcept>

#include "drivers/dxl/control_table.hpp"
#include "drivers/dxl/fast_status.hpp"
#include "drivers/dxl/packet.hpp"
#include "rt/clock.hpp"
#include "rt/realtime_setup.hpp"
#include "sim/emulators/pty_util.hpp"

namespace capstep::sim {

namespace {
using dxl::Instruction;
constexpr auto u8 = [](Instruction i) { return static_cast<std::uint8_t>(i); };

/// Wire time of `bytes` at `baud`, 10 bits per byte (8N1), in ns.
std::int64_t wire_ns(std::size_t bytes, std::uint32_t baud) {
  return static_cast<std::int64_t>(bytes) * 10 * rt::kNsPerSec / baud;
}
}  // namespace

DxlBusEmulator::DxlBusEmulator(std::vector<EmulatedServoConfig> servos, ServoBackend& backend,
                               const DxlBusEmulatorOptions& options)
    : options_(options), rng_(options.faults.seed) {
  // Served in ID order, but servo i of the caller's list stays the backend's servo i (a robot
  // lists its servos in joint order, and a joint's second servo has a higher ID).
  std::vector<std::size_t> order(servos.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return servos[a].id < servos[b].id; });
  for (const std::size_t i : order) servos_.emplace_back(servos[i], backend, i);
  removed_.assign(servos_.size(), false);
  if (options_.transport == DxlTransport::socket) {
    int fds[2];
    if (socketpair(AF_UNIX, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0, fds) != 0)
      throw std::runtime_error(std::string("socketpair(AF_UNIX, SOCK_STREAM): ") +
                               std::strerror(errno));
    master_ = fds[0];
    slave_hold_ = fds[1];
    slave_path_ = "socketpair";
  } else {
    const PtyPair pty = open_raw_pty();
    master_ = pty.master;
    slave_hold_ = pty.slave;
    slave_path_ = pty.slave_path;
  }
  out_.resize(dxl::kMaxPacketSize * 2);
  held_.reserve(dxl::kMaxPacketSize * 2);
  replies_.reserve(dxl::kMaxPacketSize * 2);
}

DxlBusEmulator::~DxlBusEmulator() {
  stop();
  if (master_ >= 0) ::close(master_);
  if (slave_hold_ >= 0) ::close(slave_hold_);
}

int DxlBusEmulator::take_client_fd() noexcept {
  if (options_.transport != DxlTransport::socket) return -1;
  const int fd = slave_hold_;
  slave_hold_ = -1;
  return fd;
}

void DxlBusEmulator::start() {
  if (running_.exchange(true)) return;
  thread_ = std::thread([this] {
    // Best effort: without the right the emulator runs at normal priority (rt reports it).
    rt::RealtimeReport report;
    rt::apply_thread_settings(rt::RealtimeOptions{options_.rt_priority, options_.rt_cpu}, report);
    run();
  });
}

void DxlBusEmulator::stop() {
  if (!running_.exchange(false)) return;
  if (thread_.joinable()) thread_.join();
}

void DxlBusEmulator::set_faults(const DxlFaults& faults) {
  std::lock_guard lock(mutex_);
  options_.faults = faults;
  rng_.seed(faults.seed);
}

void DxlBusEmulator::remove_servo(std::uint8_t id) {
  std::lock_guard lock(mutex_);
  for (std::size_t i = 0; i < servos_.size(); ++i)
    if (servos_[i].id() == id) removed_[i] = true;
}

void DxlBusEmulator::restore_servo(std::uint8_t id) {
  std::lock_guard lock(mutex_);
  for (std::size_t i = 0; i < servos_.size(); ++i)
    if (servos_[i].id() == id) removed_[i] = false;
}

void DxlBusEmulator::set_hardware_error(std::uint8_t id, std::uint8_t bits) {
  std::lock_guard lock(mutex_);
  for (auto& s : servos_)
    if (s.id() == id) s.set_hardware_error(bits);
}

void DxlBusEmulator::set_model_wire_time(bool on, std::uint32_t baud) {
  std::lock_guard lock(mutex_);
  options_.model_wire_time = on;
  options_.baud = baud;
}

void DxlBusEmulator::answer_next_read_late() {
  std::lock_guard lock(mutex_);
  answer_late_pending_ = true;
}

DxlEmulatorCounters DxlBusEmulator::counters() {
  std::lock_guard lock(mutex_);
  return counters_;
}

void DxlBusEmulator::run() {
  std::array<std::uint8_t, 4096> in{};
  const bool socket = options_.transport == DxlTransport::socket;
  const std::int64_t spin_ns = socket ? options_.listen_spin_ns : 0;
  std::int64_t spin_until = 0;
  std::int64_t woke = 0;      // when the last wait for bytes ended (0: read without waiting)
  std::int64_t first_rx = 0;  // when the bytes still in the parser started arriving
  while (running_.load(std::memory_order_relaxed)) {
    const ssize_t r = ::read(master_, in.data(), in.size());
    if (r <= 0) {
      if (spin_ns > 0 && rt::monotonic_now_ns() < spin_until) continue;
      pollfd p{master_, POLLIN, 0};
      poll(&p, 1, 10);
      woke = rt::monotonic_now_ns();
      continue;
    }
    const std::int64_t now = rt::monotonic_now_ns();
    {
      std::lock_guard lock(mutex_);
      // One termios query per batch: the client's baud decides which servos hear it.
      client_baud_ = socket ? 0 : pty_client_baud(master_);
      if (parser_.buffered() == 0) first_rx = now;
      parser_.feed(in.data(), static_cast<std::size_t>(r));
      dxl::Packet pkt;
      while (parser_.next(pkt)) {
        if (!held_.empty()) {  // the previous read's replies, late on purpose
          write_out(held_.data(), held_.size());
          held_.clear();
        }
        trace_begin(pkt, woke != 0 ? woke : first_rx, first_rx, now);
        const auto inst = static_cast<Instruction>(pkt.instruction);
        if (answer_late_pending_ && (inst == Instruction::read || inst == Instruction::sync_read ||
                                     inst == Instruction::fast_sync_read)) {
          answer_late_pending_ = false;
          holding_ = true;
        }
        handle(pkt, now);
        flush_replies();
        holding_ = false;
        if (tracing_) trace_->push(current_);
        tracing_ = false;
        first_rx = now;  // what follows in the parser came with this batch
      }
    }
    woke = 0;
    if (spin_ns > 0) spin_until = rt::monotonic_now_ns() + spin_ns;
  }
}

void DxlBusEmulator::trace_begin(const dxl::Packet& pkt, std::int64_t woke_ns,
                                 std::int64_t first_rx_ns, std::int64_t last_rx_ns) {
  const auto inst = static_cast<Instruction>(pkt.instruction);
  const bool present = inst == Instruction::sync_read || inst == Instruction::fast_sync_read;
  if (!present && inst != Instruction::read) return;
  // Numbered whether traced or not: the driver's sequence counts every instruction it sent.
  const std::uint64_t seq = present ? present_seq_++ : slow_seq_++;
  if (trace_ == nullptr) return;
  current_ = InstructionTrace{};
  current_.seq = seq;
  current_.kind = present ? TracedInstruction::present : TracedInstruction::slow;
  current_.woke_ns = woke_ns;
  current_.first_rx_ns = first_rx_ns;
  current_.last_rx_ns = last_rx_ns;
  tracing_ = true;
}

EmulatedServo* DxlBusEmulator::find(std::uint8_t id) {
  // Only servos whose baud rate matches the client's answer, as on a real bus.
  const std::uint32_t client_baud = client_baud_;
  for (std::size_t i = 0; i < servos_.size(); ++i) {
    if (servos_[i].id() != id) continue;
    std::uint8_t code = 0;
    servos_[i].read(dxl::addr::kBaudRate, 1, &code);
    if (client_baud != 0 && dxl::baud_from_code(code) != client_baud) return nullptr;
    if (removed_[i]) {
      ++counters_.to_removed_servo;
      return nullptr;
    }
    return &servos_[i];
  }
  return nullptr;
}

bool DxlBusEmulator::answers(const EmulatedServo& s, std::uint8_t inst) const {
  const std::uint8_t level = s.status_return_level();
  if (inst == u8(Instruction::ping)) return true;
  const bool is_read = inst == u8(Instruction::read) || inst == u8(Instruction::sync_read) ||
                       inst == u8(Instruction::bulk_read) ||
                       inst == u8(Instruction::fast_sync_read) ||
                       inst == u8(Instruction::fast_bulk_read);
  return is_read ? level >= 1 : level >= 2;
}

void DxlBusEmulator::wait_until(std::int64_t t_ns) {
  // Sleep most of the way, spin the last 100 us: nanosleep alone overshoots by ~60 us.
  const std::int64_t sleep_to = t_ns - 100'000;
  if (sleep_to > rt::monotonic_now_ns()) {
    const timespec ts = rt::to_timespec(sleep_to);
    clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr);
  }
  while (rt::monotonic_now_ns() < t_ns) {
  }
}

void DxlBusEmulator::send_raw(const std::uint8_t* data, std::size_t n,
                              std::uint8_t return_delay_2us) {
  if (tracing_ && current_.computed_ns == 0) current_.computed_ns = rt::monotonic_now_ns();
  const DxlFaults& f = options_.faults;
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  if (f.drop_status > 0 && uni(rng_) < f.drop_status) {
    ++counters_.status_dropped;
    return;
  }
  std::array<std::uint8_t, dxl::kMaxPacketSize> buf;
  std::copy(data, data + n, buf.begin());
  if (f.corrupt_byte > 0) {
    bool any = false;
    for (std::size_t i = 0; i < n; ++i) {
      if (uni(rng_) < f.corrupt_byte) {
        buf[i] ^= static_cast<std::uint8_t>(1u << (rng_() % 8));
        ++counters_.bytes_corrupted;
        any = true;
      }
    }
    if (any) ++counters_.status_corrupted;
  }
  std::int64_t send_at = 0;
  if (options_.model_wire_time && options_.baud > 0) {
    send_at = wire_free_ns_ + return_delay_2us * 2000 + wire_ns(n, options_.baud);
    wire_free_ns_ = send_at;
  } else if (return_delay_2us > 0) {
    send_at = rt::monotonic_now_ns() + return_delay_2us * 2000;
  }
  if (f.delay_status > 0 && uni(rng_) < f.delay_status) {
    ++counters_.status_delayed;
    send_at = std::max(send_at, rt::monotonic_now_ns()) + f.delay_ns;
  }
  if (send_at > 0) {
    flush_replies();  // what was due earlier goes out first
    wait_until(send_at);
  }
  if (holding_ && held_.size() + n <= held_.capacity()) {
    held_.insert(held_.end(), buf.begin(), buf.begin() + static_cast<std::ptrdiff_t>(n));
    ++counters_.status_delayed;
    return;  // written when the next instruction arrives
  }
  if (replies_.size() + n > replies_.capacity()) flush_replies();
  replies_.insert(replies_.end(), buf.begin(), buf.begin() + static_cast<std::ptrdiff_t>(n));
  ++counters_.status_sent;
  if (tracing_) ++current_.statuses;
  if (send_at > 0) flush_replies();  // paced by the wire model: this one is due now
}

void DxlBusEmulator::write_out(const std::uint8_t* data, std::size_t n) {
  std::size_t done = 0;
  while (done < n) {
    const ssize_t w = ::write(master_, data + done, n - done);
    if (w <= 0) break;  // client not reading: the bytes are lost, as on a wire
    done += static_cast<std::size_t>(w);
  }
}

void DxlBusEmulator::flush_replies() {
  if (replies_.empty()) return;
  write_out(replies_.data(), replies_.size());
  replies_.clear();
  if (tracing_) {
    const std::int64_t t = rt::monotonic_now_ns();
    if (current_.first_tx_ns == 0) current_.first_tx_ns = t;
    current_.last_tx_ns = t;
  }
}

void DxlBusEmulator::send_status(EmulatedServo& s, std::uint8_t error_number,
                                 const std::uint8_t* data, std::size_t n) {
  const std::size_t size =
      dxl::encode_status(out_, s.id(), s.status_error(error_number), {data, n});
  if (size > 0) send_raw(out_.data(), size, s.return_delay_2us());
}

void DxlBusEmulator::handle(const dxl::Packet& pkt, std::int64_t received_ns) {
  ++counters_.instructions;
  if (options_.model_wire_time && options_.baud > 0)
    wire_free_ns_ = std::max(wire_free_ns_, received_ns) + wire_ns(pkt.raw_size, options_.baud);
  const std::uint8_t inst = pkt.instruction;
  const std::uint8_t* p = pkt.data;
  const std::size_t n = pkt.data_size;
  const bool broadcast = pkt.id == dxl::kBroadcastId;
  std::array<std::uint8_t, 256> data{};
  auto targets = [&](auto&& fn) {
    if (broadcast) {
      for (auto& s : servos_) {
        EmulatedServo* t = find(s.id());
        if (t) fn(*t);
      }
    } else if (EmulatedServo* t = find(pkt.id)) {
      fn(*t);
    }
  };
  auto reply = [&](EmulatedServo& s, std::uint8_t err, const std::uint8_t* d, std::size_t len) {
    if (!broadcast && answers(s, inst)) send_status(s, err, d, len);
  };
  switch (static_cast<Instruction>(inst)) {
    case Instruction::ping:
      targets([&](EmulatedServo& s) {
        s.read(0, 2, data.data());
        s.read(dxl::addr::kFirmwareVersion, 1, data.data() + 2);
        send_status(s, 0, data.data(), 3);  // broadcast pings are answered by everyone
      });
      break;
    case Instruction::read:
      if (n != 4) break;
      targets([&](EmulatedServo& s) {
        const std::uint16_t len = dxl::get_u16(p + 2);
        const std::uint8_t err = len <= data.size() ? s.read(dxl::get_u16(p), len, data.data()) : 4;
        reply(s, err, data.data(), err ? 0 : len);
      });
      break;
    case Instruction::write:
    case Instruction::reg_write:
      if (n < 3) break;
      targets([&](EmulatedServo& s) {
        const auto len = static_cast<std::uint16_t>(n - 2);
        const std::uint8_t old_id = s.id();  // a servo answers an ID change from its old ID
        const bool answer = !broadcast && answers(s, inst);  // decided before the write
        const std::uint8_t err = inst == u8(Instruction::write)
                                     ? s.write(dxl::get_u16(p), len, p + 2)
                                     : s.reg_write(dxl::get_u16(p), len, p + 2);
        if (!answer) return;
        const std::size_t size = dxl::encode_status(out_, old_id, s.status_error(err), {});
        if (size > 0) send_raw(out_.data(), size, s.return_delay_2us());
      });
      break;
    case Instruction::action:
      targets([&](EmulatedServo& s) { reply(s, s.action(), nullptr, 0); });
      break;
    case Instruction::reboot:
      targets([&](EmulatedServo& s) {
        reply(s, 0, nullptr, 0);
        s.reboot();
      });
      break;
    case Instruction::clear:
      targets([&](EmulatedServo& s) { reply(s, n == 5 && p[0] == 1 ? 0 : 4, nullptr, 0); });
      break;
    case Instruction::factory_reset:
      targets([&](EmulatedServo& s) {
        reply(s, 0, nullptr, 0);
        s.factory_reset(n >= 1 ? p[0] : 0xFF);
      });
      break;
    case Instruction::sync_read:
    case Instruction::fast_sync_read: {
      if (n < 5 || !broadcast) break;
      const std::uint16_t address = dxl::get_u16(p);
      const std::uint16_t len = dxl::get_u16(p + 2);
      if (len > 64) break;
      if (inst == u8(Instruction::sync_read)) {
        for (std::size_t k = 4; k < n; ++k) {
          EmulatedServo* s = find(p[k]);
          if (!s || !answers(*s, inst)) continue;
          const std::uint8_t err = s->read(address, len, data.data());
          send_status(*s, err, data.data(), err ? 0 : len);
        }
      } else {
        // One combined reply; every listed servo must be there and support it.
        std::array<std::array<std::uint8_t, 64>, 64> bodies{};
        std::array<dxl::FastStatusEntry, 64> entries{};
        const std::size_t count = std::min<std::size_t>(n - 4, entries.size());
        std::uint8_t delay = 0;
        for (std::size_t k = 0; k < count; ++k) {
          EmulatedServo* s = find(p[4 + k]);
          if (!s || !s->fast_read()) return;
          const std::uint8_t err = s->read(address, len, bodies[k].data());
          entries[k] = {s->id(), s->status_error(err), bodies[k].data(), len};
          delay = std::max(delay, s->return_delay_2us());
        }
        const std::size_t size = dxl::encode_fast_status(out_, {entries.data(), count});
        if (size > 0) send_raw(out_.data(), size, delay);
      }
      break;
    }
    case Instruction::sync_write: {
      if (n < 5 || !broadcast) break;
      const std::uint16_t address = dxl::get_u16(p);
      const std::uint16_t len = dxl::get_u16(p + 2);
      for (std::size_t k = 4; len > 0 && k + 1 + len <= n; k += 1u + len)
        if (EmulatedServo* s = find(p[k])) s->write(address, len, p + k + 1);
      break;
    }
    case Instruction::bulk_read:
    case Instruction::fast_bulk_read: {
      if (!broadcast) break;
      std::array<std::array<std::uint8_t, 64>, 64> bodies{};
      std::array<dxl::FastStatusEntry, 64> entries{};
      std::size_t count = 0;
      for (std::size_t k = 0; k + 5 <= n && count < entries.size(); k += 5) {
        EmulatedServo* s = find(p[k]);
        const std::uint16_t address = dxl::get_u16(p + k + 1);
        const std::uint16_t len = std::min<std::uint16_t>(dxl::get_u16(p + k + 3), 64);
        if (inst == u8(Instruction::bulk_read)) {
          if (!s || !answers(*s, inst)) continue;
          const std::uint8_t err = s->read(address, len, data.data());
          send_status(*s, err, data.data(), err ? 0 : len);
        } else {
          if (!s || !s->fast_read()) return;
          const std::uint8_t err = s->read(address, len, bodies[count].data());
          entries[count] = {s->id(), s->status_error(err), bodies[count].data(), len};
          ++count;
        }
      }
      if (count > 0) {
        const std::size_t size = dxl::encode_fast_status(out_, {entries.data(), count});
        if (size > 0) send_raw(out_.data(), size, 0);
      }
      break;
    }
    case Instruction::bulk_write: {
      if (!broadcast) break;
      for (std::size_t k = 0; k + 5 <= n;) {
        const std::uint16_t len = dxl::get_u16(p + k + 3);
        if (k + 5 + len > n) break;
        if (EmulatedServo* s = find(p[k])) s->write(dxl::get_u16(p + k + 1), len, p + k + 5);
        k += 5u + len;
      }
      break;
    }
    default:
      targets([&](EmulatedServo& s) { reply(s, 2, nullptr, 0); });  // Instruction error
      break;
  }
}

}  // namespace capstep::sim
