#pragma once
/// Per-read timestamps of the bus master, kept in a ring preallocated before the loop so that a
/// fault-free run's timeouts can be explained afterwards: when the instruction went out, when
/// reply bytes came in, what bound the wait had and when it ended. All times are CLOCK_MONOTONIC
/// ns (0: did not happen). The emulator keeps the matching record of its side
/// (sim::InstructionTraceRing); sim::join_io_trace puts the two together.
///
/// Loop-safe: push() copies into a slot (no allocation, no lock, no I/O). Single writer (the
/// bus master's thread); read the records only after that thread stopped writing.
#include <cstdint>

#include "rt/trace_ring.hpp"

namespace capstep::dxl {

/// What kind of transaction a record describes.
enum class TracedRead : std::uint8_t { present = 0, slow = 1 };

/// One transaction that expects replies (the present Sync / Fast Sync Read, or a slow read).
struct ReadTrace {
  /// Transactions of this kind sent on the bus so far (0 for the first, configure's included):
  /// the emulator numbers the instructions it receives the same way, which joins the sides.
  std::uint64_t seq = 0;
  TracedRead kind = TracedRead::present;
  std::uint8_t woke_late = 0;        ///< a wait returned more than kLateWakeNs past until_ns
  std::uint8_t cut_by_deadline = 0;  ///< until_ns was the loop's deadline, not the timeout
  std::uint8_t id = 0;               ///< slow read: the servo asked
  std::uint16_t expected = 0;        ///< replies asked for
  std::uint16_t answered = 0;        ///< replies taken
  std::uint16_t timeouts = 0;        ///< replies counted as timeouts
  std::uint16_t crc_errors = 0;      ///< replies counted as CRC errors
  std::uint16_t chunks = 0;          ///< read() calls that returned bytes
  std::uint16_t stale_replies = 0;   ///< late replies of an earlier transaction dropped
  std::uint32_t stale_bytes = 0;     ///< bytes found (and dropped) before the instruction
  std::uint32_t rx_bytes = 0;        ///< bytes read for this transaction
  std::int64_t begin_ns = 0;         ///< the transaction started (before dropping stale bytes)
  std::int64_t deadline_ns = 0;      ///< the caller's deadline
  std::int64_t written_ns = 0;       ///< the instruction's write() returned
  std::int64_t until_ns = 0;         ///< the wait's bound: min(deadline, start + timeout)
  std::int64_t timeout_ns = 0;       ///< the transaction's own timeout (wire time + margin)
  std::int64_t first_byte_ns = 0;    ///< first reply bytes read
  std::int64_t last_byte_ns = 0;     ///< last reply bytes read
  std::int64_t complete_ns = 0;      ///< every expected reply was in
  std::int64_t end_ns = 0;           ///< the transaction was judged (missing replies counted)
};

/// Newest records kept; preallocated, loop-safe push (rt::TraceRing).
using ReadTraceRing = rt::TraceRing<ReadTrace>;

}  // namespace capstep::dxl
