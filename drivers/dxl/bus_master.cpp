#include "drivers/dxl/bus_master.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "drivers/dxl/control_table.hpp"
#include "drivers/dxl/fast_status.hpp"
#include "drivers/dxl/packet.hpp"
#include "rt/clock.hpp"

namespace capstep::dxl {

namespace {
constexpr std::size_t kStatusOverhead = 11;  // header 7 + INST + ERR + CRC 2
constexpr std::uint16_t kSlowAddress = addr::kPresentInputVoltage;  // voltage(2) + temperature(1)
constexpr std::uint16_t kSlowLength = 3;

std::int32_t to_i32(std::uint32_t v) { return static_cast<std::int32_t>(v); }
}  // namespace

BusMaster::BusMaster(drivers::SerialPort& port, std::span<const ServoConfig> servos,
                     const BusMasterConfig& config)
    : port_(port), servos_(servos.begin(), servos.end()), config_(config) {
  if (servos_.empty()) throw std::invalid_argument("dxl bus: no servos configured");
  index_of_id_.fill(-1);
  for (std::size_t k = 0; k < servos_.size(); ++k) {
    const auto& s = servos_[k];
    if (!is_device_id(s.id))
      throw std::invalid_argument("dxl bus: servo ID " + std::to_string(s.id) +
                                  " is not a device ID (0..252)");
    if (index_of_id_[s.id] >= 0)
      throw std::invalid_argument("dxl bus: servo ID " + std::to_string(s.id) + " listed twice");
    if (s.joint_index >= kMaxJoints)
      throw std::invalid_argument("dxl bus: servo ID " + std::to_string(s.id) + " joint index " +
                                  std::to_string(s.joint_index) + " >= " +
                                  std::to_string(kMaxJoints));
    if (s.direction != 1 && s.direction != -1)
      throw std::invalid_argument("dxl bus: servo ID " + std::to_string(s.id) +
                                  " direction must be +1 or -1");
    index_of_id_[s.id] = static_cast<std::int16_t>(k);
    ids_.push_back(s.id);
    joint_count_ = std::max(joint_count_, s.joint_index + 1);
  }
  const std::size_t n = servos_.size();
  states_.resize(n);
  received_.resize(n);
  sent_p_gain_.assign(n, 0xFFFF);
  sent_goal_current_.assign(n, INT16_MIN);
  // Worst case per cycle: four sync writes of up to 5 bytes per servo, stuffing adds <= 1/3.
  tx_.resize(4 * (2 * (n * 5 + 16)) + 64);
  scratch_.resize(n * 4 + 16);
  rx_.resize(1024);
}

std::size_t BusMaster::present_rx_size(bool fast, std::uint16_t length) const noexcept {
  const std::size_t n = servos_.size();
  return fast ? 8 + n * (4 + length) : n * (kStatusOverhead + length);
}

std::int64_t BusMaster::transaction_timeout_ns(std::size_t tx_bytes, std::size_t rx_bytes,
                                               std::size_t replies) const noexcept {
  return port_.wire_time_ns(tx_bytes + rx_bytes) +
         static_cast<std::int64_t>(replies) * config_.return_delay_ns + config_.reply_margin_ns;
}

bool BusMaster::send(std::size_t tx_bytes, std::size_t rx_bytes, std::size_t replies,
                     std::int64_t deadline_ns) noexcept {
  if (tx_bytes == 0 || !port_.write_all(tx_.data(), tx_bytes, deadline_ns)) return false;
  counters_.tx_bytes += tx_bytes;
  const std::int64_t now = rt::monotonic_now_ns();
  wire_idle_ns_ = std::max(wire_idle_ns_, now) + port_.wire_time_ns(tx_bytes);
  replies_done_ns_ = wire_idle_ns_ + port_.wire_time_ns(rx_bytes) +
                     static_cast<std::int64_t>(replies) * config_.return_delay_ns;
  if (replies > 0) wire_idle_ns_ = replies_done_ns_;
  return true;
}

long BusMaster::receive(std::int64_t until) noexcept {
  if (config_.spin_window_ns <= 0) return port_.read_some(rx_.data(), rx_.size(), until);
  return port_.read_some(rx_.data(), rx_.size(), until,
                         replies_done_ns_ - config_.spin_window_ns,
                         replies_done_ns_ + config_.spin_window_ns);
}

std::size_t BusMaster::cycle_tx_bytes() const noexcept {
  const std::size_t n = servos_.size();
  const std::size_t goals = 14 + n * 5;
  const std::size_t read = 14 + n;
  return goals + read;
}

std::size_t BusMaster::cycle_rx_bytes() const noexcept {
  return present_rx_size(fast_read_, present_reads_ % 2 == 0 ? kPresentLength : kPresentLongLength);
}

void BusMaster::configure() {
  std::string missing;
  for (std::size_t k = 0; k < servos_.size(); ++k) {
    const auto& s = servos_[k];
    const std::size_t n = encode_ping(tx_, s.id);
    Packet reply;
    const std::int64_t deadline = rt::monotonic_now_ns() + config_.configure_timeout_ns;
    if (!transact(n, s.id, 3, deadline, config_.configure_timeout_ns, reply) ||
        reply.data_size < 2) {
      missing += (missing.empty() ? "" : ", ") + std::to_string(s.id);
      continue;
    }
    const std::uint16_t model = get_u16(reply.data);
    if (s.model_number != 0 && model != s.model_number) {
      const ModelInfo* found = find_model(model);
      throw std::runtime_error("dxl bus " + port_.path() + ": servo ID " + std::to_string(s.id) +
                               " is model " + std::to_string(model) + " (" +
                               std::string(found ? found->name : "unknown") +
                               "), the config expects " + std::to_string(s.model_number) +
                               ": fix the servo's model_number in the config or the servo ID");
    }
    servos_[k].model_number = model;
  }
  if (!missing.empty() && config_.require_all_servos)
    throw std::runtime_error("dxl bus " + port_.path() + " at " + std::to_string(port_.baud()) +
                             " baud: servo ID(s) " + missing +
                             " did not answer a ping; check power, wiring, IDs and baud rate "
                             "(`capstep dxl scan --port " + port_.path() + "`)");
  bool all_fast = true;
  for (const auto& s : servos_) {
    const ModelInfo* m = find_model(s.model_number);
    all_fast = all_fast && m != nullptr && m->fast_read;
  }
  if (config_.read_mode == ReadMode::fast_sync_read && !all_fast)
    throw std::runtime_error("dxl bus " + port_.path() +
                             ": fast_sync_read needs X430/X540 servos only (MX(2.0) has no "
                             "Fast Sync Read); use read_mode sync_read or automatic");
  fast_read_ = config_.read_mode == ReadMode::fast_sync_read ||
               (config_.read_mode == ReadMode::automatic && all_fast);
  read(rt::monotonic_now_ns() + config_.configure_timeout_ns);
}

bool BusMaster::transact(std::size_t tx_size, std::uint8_t id, std::size_t reply_data_bytes,
                         std::int64_t deadline_ns, std::int64_t timeout_ns,
                         Packet& reply) noexcept {
  parser_.reset();
  parser_.set_max_length(kMaxLength);
  ReadTrace& tr = tx_trace_;
  tr = ReadTrace{};
  tr.begin_ns = rt::monotonic_now_ns();
  tr.deadline_ns = deadline_ns;
  tr.expected = 1;
  const std::uint64_t stale_before = counters_.late_bytes;
  clear_input();
  tr.stale_bytes = static_cast<std::uint32_t>(counters_.late_bytes - stale_before);
  const std::int64_t t0 = rt::monotonic_now_ns();
  if (!send(tx_size, kStatusOverhead + reply_data_bytes, 1, deadline_ns)) {
    ++counters_.write_failures;
    return false;
  }
  const std::int64_t until = std::min(deadline_ns, t0 + timeout_ns);
  tr.written_ns = rt::monotonic_now_ns();
  tr.until_ns = until;
  tr.timeout_ns = timeout_ns;
  tr.cut_by_deadline = until == deadline_ns ? 1 : 0;
  for (;;) {
    const long r = receive(until);
    const std::int64_t now = rt::monotonic_now_ns();
    tr.end_ns = now;
    if (r <= 0) {
      if (now - until > kLateWakeNs) tr.woke_late = 1;
      return false;
    }
    note_chunk(tr, r, now);
    counters_.rx_bytes += static_cast<std::uint64_t>(r);
    parser_.feed(rx_.data(), static_cast<std::size_t>(r));
    while (parser_.next(reply)) {
      // A reply of another size (and a valid CRC) answers an earlier transaction: stale.
      const bool sized = reply.data_size == reply_data_bytes || (reply.error & kErrorNumberMask);
      if (reply.id == id && !sized) {
        ++counters_.stale_replies;
        ++tr.stale_replies;
      }
      if (reply.id == id && sized) {
        tr.complete_ns = now;
        tr.answered = 1;
        return true;
      }
    }
    if (now >= until) return false;  // bytes still flowing: not our reply
  }
}

void BusMaster::note_chunk(ReadTrace& trace, long bytes, std::int64_t now) noexcept {
  if (trace.first_byte_ns == 0) trace.first_byte_ns = now;
  trace.last_byte_ns = now;
  ++trace.chunks;
  trace.rx_bytes += static_cast<std::uint32_t>(bytes);
}

void BusMaster::clear_input() noexcept {
  counters_.late_bytes += port_.discard_pending(rx_.data(), rx_.size());
}

void BusMaster::note_status_error(std::size_t servo, std::uint8_t error) noexcept {
  auto& s = states_[servo];
  s.last_error = error;
  if (error & kAlertBit) {
    s.alert = true;
    ++s.counters.alerts;
  } else {
    s.alert = false;
    s.hardware_error = 0;
  }
  if (error & kErrorNumberMask) ++s.counters.error_status;
}

void BusMaster::apply_present(std::size_t servo, std::uint8_t error,
                              const std::uint8_t* data) noexcept {
  note_status_error(servo, error);
  if (error & kErrorNumberMask) return;  // data of a failed instruction are not trusted
  auto& s = states_[servo];
  s.current_raw = static_cast<std::int16_t>(get_u16(data));
  s.velocity_raw = to_i32(get_u32(data + 2));
  s.position_ticks = to_i32(get_u32(data + 6));
  s.fresh = true;
  s.ever_read = true;
  s.age_cycles = 0;
  s.last_read_ns = rt::monotonic_now_ns();
  ++s.counters.reads_ok;
}

void BusMaster::begin_present(std::int64_t deadline_ns) noexcept {
  const std::size_t n = servos_.size();
  present_ = PresentRead{};
  present_.fast = fast_read_;
  present_.pending = n;
  present_.woke_late = false;
  const bool long_form = present_reads_++ % 2 == 1;
  const std::uint16_t address = long_form ? kPresentLongAddress : kPresentAddress;
  present_.length = long_form ? kPresentLongLength : kPresentLength;
  present_.rx_size = present_rx_size(present_.fast, present_.length);
  parser_.reset();
  parser_.clear_crc_error_ids();
  // Sync Read: stuffing can lengthen a reply by a few bytes; anything longer is a corrupted
  // length (the long form's bound, so the short read still sees a late long reply whole and
  // drops it as stale). Fast Sync Read: one combined reply.
  parser_.set_max_length(present_.fast ? present_rx_size(true, kPresentLongLength) - kHeaderSize
                                       : 4 + kPresentLongLength + 4);
  ReadTrace& tr = present_trace_;
  tr = ReadTrace{};
  tr.kind = TracedRead::present;
  tr.begin_ns = rt::monotonic_now_ns();
  tr.deadline_ns = deadline_ns;
  tr.expected = static_cast<std::uint16_t>(n);
  const std::uint64_t stale_before = counters_.late_bytes;
  clear_input();
  tr.stale_bytes = static_cast<std::uint32_t>(counters_.late_bytes - stale_before);
  const std::size_t tx = present_.fast ? encode_fast_sync_read(tx_, address, present_.length, ids_)
                                       : encode_sync_read(tx_, address, present_.length, ids_);
  const std::size_t rx = present_.rx_size;
  const std::int64_t t0 = rt::monotonic_now_ns();
  std::fill(received_.begin(), received_.end(), std::uint8_t{0});
  if (!send(tx, rx, n, deadline_ns)) {
    ++counters_.write_failures;
    if (!present_.fast)
      for (auto& s : states_) ++s.counters.timeouts;
    return;
  }
  present_.sent = true;
  present_.until_ns = std::min(deadline_ns, t0 + transaction_timeout_ns(tx, rx, n));
  tr.seq = present_seq_++;
  tr.written_ns = rt::monotonic_now_ns();
  tr.until_ns = present_.until_ns;
  tr.timeout_ns = transaction_timeout_ns(tx, rx, n);
  tr.cut_by_deadline = present_.until_ns == deadline_ns ? 1 : 0;
}

bool BusMaster::present_complete() const noexcept {
  return !present_.sent || (present_.fast ? present_.combined_in : present_.pending == 0);
}

void BusMaster::take_present(long r) noexcept {
  const std::int64_t now = rt::monotonic_now_ns();
  note_chunk(present_trace_, r, now);
  take_present_bytes(r);
  if (present_trace_.complete_ns == 0 && present_complete()) present_trace_.complete_ns = now;
}

void BusMaster::take_present_bytes(long r) noexcept {
  counters_.rx_bytes += static_cast<std::uint64_t>(r);
  parser_.feed(rx_.data(), static_cast<std::size_t>(r));
  const std::size_t n = servos_.size();
  Packet pkt;
  if (!present_.fast) {
    while (parser_.next(pkt)) {
      const int idx = index_of_id_[pkt.id];
      if (idx < 0 || received_[static_cast<std::size_t>(idx)]) continue;
      const auto k = static_cast<std::size_t>(idx);
      if (pkt.data_size != present_.length && (pkt.error & kErrorNumberMask) == 0) {
        // The CRC checked, so the size is what the servo sent: the reply to another (earlier)
        // transaction, arriving late. Ours may still follow.
        ++counters_.stale_replies;
        ++present_trace_.stale_replies;
        continue;
      }
      received_[k] = 1;
      --present_.pending;
      apply_present(k, pkt.error, pkt.data + (present_.length - kPresentLength));
      // Replies come in the listed order: after the last servo's, the missing ones are lost.
      if (k + 1 == n) present_.pending = 0;
    }
    return;
  }
  while (!present_.combined_in && parser_.next(pkt)) {
    if (!pkt.is_fast_status()) continue;
    if (pkt.raw_size != present_.rx_size &&
        pkt.raw_size == present_rx_size(true, present_.length == kPresentLength ? kPresentLongLength
                                                                                : kPresentLength)) {
      ++counters_.stale_replies;  // the other form's combined reply: the previous read's, late
      ++present_trace_.stale_replies;
      continue;
    }
    present_.combined_in = true;
    std::array<FastStatusEntry, 256> entries;
    const std::size_t got = split_fast_sync_status(pkt, present_.length, entries);
    const std::size_t skip = present_.length - kPresentLength;  // Present PWM of the long form
    for (std::size_t e = 0; e < got; ++e) {
      const int idx = index_of_id_[entries[e].id];
      if (idx < 0 || received_[static_cast<std::size_t>(idx)]) continue;
      received_[static_cast<std::size_t>(idx)] = 1;
      apply_present(static_cast<std::size_t>(idx), entries[e].error, entries[e].data + skip);
    }
    if (got < n) present_.crc_failed = true;
  }
}

void BusMaster::wait_present() noexcept {
  while (!present_complete()) {
    const long r = receive(present_.until_ns);
    if (r <= 0) {
      if (rt::monotonic_now_ns() - present_.until_ns > kLateWakeNs) present_.woke_late = true;
      break;
    }
    take_present(r);
    if (!present_complete() && rt::monotonic_now_ns() >= present_.until_ns) break;  // the budget
  }
}

bool BusMaster::end_present(std::int64_t deadline_ns) noexcept {
  if (trace_ == nullptr || !present_.sent) return judge_present(deadline_ns);
  std::uint64_t timeouts_before = 0, crc_before = 0;
  for (const auto& s : states_) {
    timeouts_before += s.counters.timeouts;
    crc_before += s.counters.crc_errors;
  }
  const bool any = judge_present(deadline_ns);
  {
    ReadTrace& tr = present_trace_;
    std::uint64_t timeouts = 0, crc = 0, answered = 0;
    for (std::size_t k = 0; k < states_.size(); ++k) {
      timeouts += states_[k].counters.timeouts;
      crc += states_[k].counters.crc_errors;
      answered += received_[k];
    }
    tr.answered = static_cast<std::uint16_t>(answered);
    tr.timeouts = static_cast<std::uint16_t>(timeouts - timeouts_before);
    tr.crc_errors = static_cast<std::uint16_t>(crc - crc_before);
    tr.woke_late = present_.woke_late ? 1 : 0;
    tr.end_ns = rt::monotonic_now_ns();
    trace_->push(tr);
  }
  return any;
}

bool BusMaster::judge_present(std::int64_t deadline_ns) noexcept {
  const std::size_t n = servos_.size();
  if (!present_.fast) {
    if (!present_.sent) return false;  // counted as timeouts when the send failed
    if (present_.pending > 0 && rt::monotonic_now_ns() >= deadline_ns) ++counters_.deadline_hits;
    for (std::size_t k = 0; k < n; ++k) {
      if (received_[k]) continue;
      if (parser_.had_crc_error(servos_[k].id)) {
        ++states_[k].counters.crc_errors;
      } else {
        ++states_[k].counters.timeouts;
        if (present_.woke_late) ++counters_.timeouts_late_wake;
      }
    }
    return present_.pending < n;
  }
  const bool crc_failed =
      present_.crc_failed || (present_.sent && parser_.had_crc_error(kBroadcastId));
  std::size_t answered = 0;
  for (std::size_t k = 0; k < n; ++k) {
    if (received_[k]) {
      ++answered;
      continue;
    }
    if (crc_failed) {
      ++states_[k].counters.crc_errors;
    } else {
      ++states_[k].counters.timeouts;
      if (present_.woke_late) ++counters_.timeouts_late_wake;
    }
  }
  if (answered < n) {
    ++counters_.fast_read_failures;
    if (++fast_fail_streak_ >= config_.fast_read_fallback_after) {
      fast_read_ = false;  // a missing servo breaks every combined reply: read one by one
      ++counters_.fast_read_fallbacks;
    }
  } else {
    fast_fail_streak_ = 0;
  }
  return answered > 0;
}

void BusMaster::read_slow(std::int64_t deadline_ns) noexcept {
  const std::size_t n = servos_.size();
  // An alert first: read Hardware Error Status of the first servo flagging it and not yet read.
  std::size_t pick = n;
  bool hardware = false;
  for (std::size_t k = 0; k < n; ++k) {
    if (states_[k].alert && states_[k].hardware_error == 0 && states_[k].fresh) {
      pick = k;
      hardware = true;
      break;
    }
  }
  if (pick == n) {
    for (std::size_t step = 0; step < n; ++step) {
      const std::size_t k = (slow_next_ + step) % n;
      if (states_[k].fresh) {
        pick = k;
        slow_next_ = (k + 1) % n;
        break;
      }
    }
  }
  if (pick == n) return;
  const std::uint8_t id = servos_[pick].id;
  const std::uint16_t address = hardware ? addr::kHardwareErrorStatus : kSlowAddress;
  const std::uint16_t length = hardware ? 1 : kSlowLength;
  const std::size_t tx = encode_read(tx_, id, address, length);
  // Only start when the whole transaction fits in what is left of the cycle.
  const std::int64_t needed = transaction_timeout_ns(tx, kStatusOverhead + length, 1);
  if (rt::monotonic_now_ns() + needed > deadline_ns) return;
  Packet reply;
  parser_.clear_crc_error_ids();
  parser_.set_max_length(4 + length + 2);
  auto& s = states_[pick];
  const bool ok = transact(tx, id, length, deadline_ns, needed, reply);
  const bool crc = !ok && parser_.had_crc_error(id);
  if (trace_ != nullptr && tx_trace_.written_ns != 0) {
    ReadTrace tr = tx_trace_;
    tr.kind = TracedRead::slow;
    tr.seq = slow_seq_;
    tr.id = id;
    tr.crc_errors = crc ? 1 : 0;
    tr.timeouts = !ok && !crc ? 1 : 0;
    trace_->push(tr);
  }
  if (tx_trace_.written_ns != 0) ++slow_seq_;
  if (!ok) {
    if (crc)
      ++s.counters.crc_errors;
    else
      ++s.counters.timeouts;
    return;
  }
  note_status_error(pick, reply.error);
  if ((reply.error & kErrorNumberMask) != 0 || reply.data_size != length) return;
  if (hardware) {
    s.hardware_error = reply.data[0];
    ++s.counters.hardware_error_reads;
  } else {
    s.voltage_raw = get_u16(reply.data);
    s.temperature_c = reply.data[2];
  }
}

void BusMaster::begin_read(std::int64_t deadline_ns) noexcept {
  ++counters_.cycles;
  for (auto& s : states_) {
    s.fresh = false;
    if (s.age_cycles < UINT32_MAX) ++s.age_cycles;
  }
  port_.take_wait_lateness_ns();
  begin_present(deadline_ns);
}

bool BusMaster::take_read() noexcept {
  while (!present_complete()) {
    const long r = port_.read_some(rx_.data(), rx_.size(), 0);  // a past deadline: no wait
    if (r <= 0) break;
    take_present(r);
  }
  return present_complete();
}

bool BusMaster::end_read(std::int64_t deadline_ns) noexcept {
  const bool any = end_present(deadline_ns);
  const std::uint32_t period = config_.slow_period_cycles > 0 ? config_.slow_period_cycles : 1;
  if (counters_.cycles % period == 0) read_slow(deadline_ns);
  read_wait_lateness_ns_ = port_.take_wait_lateness_ns();
  return any;
}

bool BusMaster::read(std::int64_t deadline_ns) noexcept {
  begin_read(deadline_ns);
  wait_present();
  return end_read(deadline_ns);
}

bool BusMaster::write(const ActuatorCommand& command, std::int64_t deadline_ns) noexcept {
  const std::size_t n = servos_.size();
  const std::int32_t want_torque = command.torque_enable ? 1 : 0;
  std::size_t off = 0;
  auto room = [&] { return std::span<std::uint8_t>(tx_.data() + off, tx_.size() - off); };
  auto torque_packet = [&] {
    for (std::size_t k = 0; k < n; ++k) scratch_[k] = static_cast<std::uint8_t>(want_torque);
    off += encode_sync_write(room(), addr::kTorqueEnable, 1, ids_,
                             std::span<const std::uint8_t>(scratch_.data(), n));
  };
  if (want_torque == 0 && torque_state_ != 0) torque_packet();  // limp first
  for (std::size_t k = 0; k < n; ++k) {
    const auto& s = servos_[k];
    const double q = command.q_goal_rad[s.joint_index];
    const double ticks = rad_to_ticks(s.direction * (q - s.zero_offset_rad));
    const double clamped = std::clamp(ticks, -1048575.0, 1048575.0);
    put_u32(scratch_.data() + 4 * k, static_cast<std::uint32_t>(static_cast<std::int32_t>(std::lround(clamped))));
  }
  off += encode_sync_write(room(), addr::kGoalPosition, 4, ids_,
                           std::span<const std::uint8_t>(scratch_.data(), 4 * n));
  bool gains_changed = false;
  for (std::size_t k = 0; k < n; ++k) {
    if (servos_[k].nominal_p_gain == 0) continue;
    const double stiff = std::clamp(command.stiffness[servos_[k].joint_index], 0.0, 1.0);
    const auto p = static_cast<std::uint16_t>(std::lround(servos_[k].nominal_p_gain * stiff));
    gains_changed = gains_changed || p != sent_p_gain_[k];
    put_u16(scratch_.data() + 2 * k, p);
  }
  bool any_gain = false;
  for (const auto& s : servos_) any_gain = any_gain || s.nominal_p_gain != 0;
  if (gains_changed && any_gain) {
    // Servos without a nominal gain keep theirs: write only when every servo has one.
    bool all = true;
    for (const auto& s : servos_) all = all && s.nominal_p_gain != 0;
    if (all) {
      off += encode_sync_write(room(), addr::kPositionPGain, 2, ids_,
                               std::span<const std::uint8_t>(scratch_.data(), 2 * n));
      for (std::size_t k = 0; k < n; ++k) sent_p_gain_[k] = get_u16(scratch_.data() + 2 * k);
    }
  }
  if (command.use_goal_current) {
    bool changed = false;
    for (std::size_t k = 0; k < n; ++k) {
      const ModelInfo* m = find_model(servos_[k].model_number);
      const double unit = m ? m->current_unit_a : 2.69e-3;
      const double raw = std::clamp(command.goal_current_a[servos_[k].joint_index] / unit *
                                        servos_[k].direction, -32767.0, 32767.0);
      const auto v = static_cast<std::int16_t>(std::lround(raw));
      changed = changed || v != sent_goal_current_[k];
      put_u16(scratch_.data() + 2 * k, static_cast<std::uint16_t>(v));
    }
    if (changed) {
      off += encode_sync_write(room(), addr::kGoalCurrent, 2, ids_,
                               std::span<const std::uint8_t>(scratch_.data(), 2 * n));
      for (std::size_t k = 0; k < n; ++k)
        sent_goal_current_[k] = static_cast<std::int16_t>(get_u16(scratch_.data() + 2 * k));
    }
  }
  if (want_torque == 1 && torque_state_ != 1) torque_packet();  // goals first, then torque on
  if (!send(off, 0, 0, deadline_ns)) {
    ++counters_.write_failures;
    torque_state_ = -1;  // unknown: resend next cycle
    std::fill(sent_p_gain_.begin(), sent_p_gain_.end(), std::uint16_t{0xFFFF});
    std::fill(sent_goal_current_.begin(), sent_goal_current_.end(), std::int16_t{INT16_MIN});
    return false;
  }
  torque_state_ = want_torque;
  return true;
}

void BusMaster::fill(SensorFrame& frame) const noexcept {
  frame.joint_count = std::max(frame.joint_count, joint_count_);
  for (std::size_t k = 0; k < servos_.size(); ++k) {
    const auto& c = servos_[k];
    const auto& s = states_[k];
    const std::size_t j = c.joint_index;
    const ModelInfo* m = find_model(c.model_number);
    const double unit = m ? m->current_unit_a : 2.69e-3;
    frame.q_rad[j] = c.direction * ticks_to_rad(s.position_ticks) + c.zero_offset_rad;
    frame.dq_rad_s[j] = c.direction * velocity_to_rad_s(s.velocity_raw);
    frame.current_a[j] = c.direction * s.current_raw * unit;
    frame.voltage_v[j] = 0.1 * s.voltage_raw;
    frame.temperature_c[j] = s.temperature_c;
    frame.hardware_error_bits[j] = s.hardware_error;
    frame.age_cycles[j] = s.age_cycles;
    JointStatus st = JointStatus::ok;
    if (!s.fresh) st = JointStatus::stale;
    if (!s.ever_read || s.age_cycles >= config_.missing_after_cycles) st = JointStatus::missing;
    if (s.hardware_error != 0 || s.alert) st = JointStatus::hardware_error;
    frame.status[j] = st;
  }
}

}  // namespace capstep::dxl
