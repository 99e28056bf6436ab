#include "sim/hil/io_trace_join.hpp"

#include <algorithm>
#include <map>
#include <ostream>
#include <utility>

#include "drivers/dxl/bus_master.hpp"

namespace capstep::sim {

namespace {
TracedInstruction kind_of(dxl::TracedRead k) {
  return k == dxl::TracedRead::present ? TracedInstruction::present : TracedInstruction::slow;
}
/// `t` relative to `origin`, 0 kept as "did not happen" (empty in the CSV).
void put_time(std::ostream& out, std::int64_t t, std::int64_t origin) {
  out << ',';
  if (t != 0) out << (t - origin);
}
void put_diff(std::ostream& out, std::int64_t later, std::int64_t earlier) {
  out << ',';
  if (later != 0 && earlier != 0) out << (later - earlier);
}
}  // namespace

const char* to_string(TimeoutCause cause) noexcept {
  switch (cause) {
    case TimeoutCause::none:
      return "none";
    case TimeoutCause::loop_woke_late:
      return "loop_woke_late";
    case TimeoutCause::loop_deadline:
      return "loop_deadline";
    case TimeoutCause::emulator_woke_late:
      return "emulator_woke_late";
    case TimeoutCause::emulator_slow:
      return "emulator_slow";
    case TimeoutCause::delivery_late:
      return "delivery_late";
    case TimeoutCause::bug:
      return "bug";
  }
  return "?";
}

TimeoutCause classify(const JoinedRead& read, bool faults_injected) noexcept {
  const dxl::ReadTrace& d = read.driver;
  const InstructionTrace& e = read.emulator;
  // Without injected faults a CRC error or a byte left from an earlier transaction means a
  // reply went to the wrong read: ours to fix, whatever else happened.
  const bool stale = d.stale_bytes > 0 || d.stale_replies > 0;
  if (!faults_injected && (d.crc_errors > 0 || (stale && !read.after_timeout)))
    return TimeoutCause::bug;
  if (d.timeouts == 0) return TimeoutCause::none;
  if (d.woke_late || d.end_ns - d.until_ns > dxl::kLateWakeNs) return TimeoutCause::loop_woke_late;
  if (!read.matched) return TimeoutCause::bug;
  if (e.statuses == 0 || e.last_tx_ns == 0) {
    // Nothing written: dropped on purpose, or the emulator lost the instruction.
    return faults_injected ? TimeoutCause::none : TimeoutCause::bug;
  }
  if (e.last_tx_ns <= d.until_ns) {
    // Every reply left the emulator in time; did the driver read after the last one?
    if (d.last_byte_ns >= e.last_tx_ns && !faults_injected) return TimeoutCause::bug;
    return faults_injected ? TimeoutCause::none : TimeoutCause::delivery_late;
  }
  // The emulator answered within the transaction's own timeout, but the loop's deadline came
  // first: the cycle started late (the loop woke late), leaving the read less than its timeout.
  if (d.cut_by_deadline && e.last_tx_ns - d.written_ns <= d.timeout_ns)
    return TimeoutCause::loop_deadline;
  const std::int64_t rx_lag = e.first_rx_ns - d.written_ns;
  const std::int64_t work = e.last_tx_ns - e.last_rx_ns;
  return rx_lag >= work ? TimeoutCause::emulator_woke_late : TimeoutCause::emulator_slow;
}

std::vector<JoinedRead> join_io_trace(const dxl::ReadTraceRing& driver,
                                      const InstructionTraceRing& emulator, bool faults_injected) {
  std::map<std::pair<int, std::uint64_t>, std::size_t> by_key;
  for (std::size_t k = 0; k < emulator.size(); ++k) {
    const InstructionTrace& e = emulator.at(k);
    by_key[{static_cast<int>(e.kind), e.seq}] = k;
  }
  std::vector<JoinedRead> out;
  out.reserve(driver.size());
  for (std::size_t k = 0; k < driver.size(); ++k) {
    JoinedRead j;
    j.driver = driver.at(k);
    // The reply late for a present read can land in that cycle's slow read or the next
    // cycle's present read: look two transactions back.
    j.after_timeout =
        (k > 0 && driver.at(k - 1).timeouts > 0) || (k > 1 && driver.at(k - 2).timeouts > 0);
    const auto it = by_key.find({static_cast<int>(kind_of(j.driver.kind)), j.driver.seq});
    if (it != by_key.end()) {
      j.emulator = emulator.at(it->second);
      j.matched = true;
    }
    j.cause = classify(j, faults_injected);
    out.push_back(j);
  }
  return out;
}

IoTraceSummary summarize(const std::vector<JoinedRead>& reads) {
  IoTraceSummary s;
  for (const JoinedRead& r : reads) {
    ++s.reads;
    if (!r.matched) ++s.unmatched;
    s.timeouts += r.driver.timeouts;
    s.crc_errors += r.driver.crc_errors;
    if (r.driver.stale_bytes > 0 || r.driver.stale_replies > 0) ++s.stale_reads;
    if (r.driver.timeouts > 0 || r.cause == TimeoutCause::bug)
      s.timeouts_by_cause[static_cast<std::size_t>(r.cause)] +=
          std::max<std::uint64_t>(r.driver.timeouts, 1);
    if (r.matched && r.emulator.first_rx_ns != 0 && r.driver.written_ns != 0)
      s.max_emulator_wake_ns =
          std::max(s.max_emulator_wake_ns, r.emulator.first_rx_ns - r.driver.written_ns);
  }
  return s;
}

void write_io_trace_csv(std::ostream& out, const std::vector<JoinedRead>& reads) {
  out << "kind,seq,id,expected,answered,timeouts,crc_errors,stale_replies,stale_bytes,rx_bytes,"
         "chunks,"
         "woke_late,cut_by_deadline,timeout_ns,begin_ns,deadline_ns,written_ns,until_ns,"
         "first_byte_ns,"
         "last_byte_ns,complete_ns,end_ns,emu_matched,emu_statuses,emu_woke_ns,emu_first_rx_ns,"
         "emu_last_rx_ns,emu_computed_ns,emu_first_tx_ns,emu_last_tx_ns,request_to_emu_ns,"
         "emu_work_ns,reply_slack_ns,cause\n";
  const std::int64_t origin = reads.empty() ? 0 : reads.front().driver.begin_ns;
  for (const JoinedRead& r : reads) {
    const dxl::ReadTrace& d = r.driver;
    const InstructionTrace& e = r.emulator;
    out << (d.kind == dxl::TracedRead::present ? "present" : "slow") << ',' << d.seq << ','
        << static_cast<int>(d.id) << ',' << d.expected << ',' << d.answered << ',' << d.timeouts
        << ',' << d.crc_errors << ',' << d.stale_replies << ',' << d.stale_bytes << ','
        << d.rx_bytes << ',' << d.chunks << ',' << static_cast<int>(d.woke_late) << ','
        << static_cast<int>(d.cut_by_deadline) << ',' << d.timeout_ns;
    for (const std::int64_t t : {d.begin_ns, d.deadline_ns, d.written_ns, d.until_ns,
                                 d.first_byte_ns, d.last_byte_ns, d.complete_ns, d.end_ns})
      put_time(out, t, origin);
    out << ',' << (r.matched ? 1 : 0) << ',' << e.statuses;
    for (const std::int64_t t :
         {e.woke_ns, e.first_rx_ns, e.last_rx_ns, e.computed_ns, e.first_tx_ns, e.last_tx_ns})
      put_time(out, r.matched ? t : 0, origin);
    put_diff(out, r.matched ? e.first_rx_ns : 0, d.written_ns);
    put_diff(out, r.matched ? e.last_tx_ns : 0, e.last_rx_ns);
    put_diff(out, d.until_ns, r.matched ? e.last_tx_ns : 0);
    out << ',' << to_string(r.cause) << '\n';
  }
}

std::string describe(const IoTraceSummary& s) {
  std::string text =
      std::to_string(s.reads) + " reads traced, " + std::to_string(s.timeouts) + " timeouts";
  for (std::size_t c = 1; c < kTimeoutCauseCount; ++c) {
    if (s.timeouts_by_cause[c] == 0) continue;
    text += ", " + std::to_string(s.timeouts_by_cause[c]) + " " +
            to_string(static_cast<TimeoutCause>(c));
  }
  text += "; " + std::to_string(s.crc_errors) + " CRC errors, " + std::to_string(s.stale_reads) +
          " reads with stale bytes, " + std::to_string(s.unmatched) + " unmatched; slowest " +
          "request to the emulator " + std::to_string(s.max_emulator_wake_ns / 1000) + " us";
  return text;
}

}  // namespace capstep::sim
