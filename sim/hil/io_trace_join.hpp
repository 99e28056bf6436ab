#pragma once
/// Joins the bus master's per-read trace (dxl::ReadTrace) with the emulator's per-instruction
/// trace (sim::InstructionTrace) by transaction number, says where each missed reply was lost,
/// and writes the joined records as CSV. Run after the loop and the emulator have stopped; this
/// allocates and does I/O.
///
/// Where a missed reply (timeout) of a fault-free run comes from:
///   loop_woke_late     the driver's wait returned more than dxl::kLateWakeNs after its bound:
///                      the host did not run the loop thread (it says nothing of the bus);
///   loop_deadline      the loop's read deadline, not the transaction's timeout, ended the wait,
///                      and the emulator replied after it: the cycle started late;
///   emulator_woke_late the instruction's bytes were read by the emulator late (its thread was
///                      not scheduled), so the replies went out after the driver's bound;
///   emulator_slow      the emulator read the instruction in time but computing or writing the
///                      replies took it past the bound (preempted, or waiting for the world);
///   delivery_late      every reply was written before the bound, yet the driver had not read it
///                      when its wait ended on time (socket / pty / kernel);
///   bug                none of the above: replies written and read in time but not taken, a
///                      reply missing without an injected fault, stale bytes or replies when
///                      the transaction before had missed none, a CRC error without injected
///                      faults, or no emulator record for the transaction.
#include <array>
#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include "drivers/dxl/read_trace.hpp"
#include "sim/emulators/instruction_trace.hpp"

namespace capstep::sim {

enum class TimeoutCause : std::uint8_t {
  none,
  loop_woke_late,
  loop_deadline,
  emulator_woke_late,
  emulator_slow,
  delivery_late,
  bug,
};
inline constexpr std::size_t kTimeoutCauseCount = 7;

const char* to_string(TimeoutCause cause) noexcept;

/// One transaction seen from both ends.
struct JoinedRead {
  dxl::ReadTrace driver;
  InstructionTrace emulator;
  bool matched = false;  ///< the emulator has a record of the same kind and number
  /// One of the two transactions before it missed replies: stale bytes or replies found now are
  /// those, late, and dropping them is the resynchronisation, not a fault of this read.
  bool after_timeout = false;
  TimeoutCause cause = TimeoutCause::none;
};

/// Counts of the joined records.
struct IoTraceSummary {
  std::uint64_t reads = 0;
  std::uint64_t unmatched = 0;
  std::uint64_t timeouts = 0;  ///< replies counted as timeouts in the joined reads
  std::uint64_t crc_errors = 0;
  std::uint64_t stale_reads = 0;  ///< reads that found bytes left from an earlier transaction
  std::array<std::uint64_t, kTimeoutCauseCount> timeouts_by_cause{};
  std::int64_t max_emulator_wake_ns = 0;  ///< longest driver write -> emulator read of a request
};

/// The cause of `read`'s missed replies (TimeoutCause::none when it has none).
/// `faults_injected`: the emulator dropped or corrupted packets on purpose, so a missing reply
/// is not by itself a bug.
TimeoutCause classify(const JoinedRead& read, bool faults_injected) noexcept;

/// Joins by (kind, seq); every driver record appears once, in its order.
std::vector<JoinedRead> join_io_trace(const dxl::ReadTraceRing& driver,
                                      const InstructionTraceRing& emulator, bool faults_injected);

IoTraceSummary summarize(const std::vector<JoinedRead>& reads);

/// CSV with a header line; times in ns from the first record's start (see docs/drivers.md).
void write_io_trace_csv(std::ostream& out, const std::vector<JoinedRead>& reads);

/// One line per cause with a non-zero count, for the run summary.
std::string describe(const IoTraceSummary& summary);

}  // namespace capstep::sim
