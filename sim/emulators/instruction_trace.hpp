#pragma once
/// The Dynamixel bus emulator's side of an I/O trace: for each read instruction it served, when
/// its thread woke up, when the instruction's first and last bytes were read, when the replies
/// were computed and written. CLOCK_MONOTONIC ns, the clock of the driver's dxl::ReadTrace, so
/// the two sides compare directly (sim::join_io_trace).
///
/// The ring is preallocated; record() copies into a slot (no allocation, no I/O on the reply
/// path). Single writer (the emulator's thread); read after the emulator stopped.
#include <cstdint>

#include "rt/trace_ring.hpp"

namespace capstep::sim {

/// Which numbering an instruction belongs to (the driver numbers its transactions the same way).
enum class TracedInstruction : std::uint8_t {
  present = 0,  ///< Sync Read or Fast Sync Read
  slow = 1,     ///< Read
};

struct InstructionTrace {
  std::uint64_t seq = 0;  ///< instructions of this kind received so far (0 for the first)
  TracedInstruction kind = TracedInstruction::present;
  std::uint16_t statuses = 0;    ///< status packets written (dropped ones not included)
  std::int64_t woke_ns = 0;      ///< the wait (poll) before the first byte's read() ended
  std::int64_t first_rx_ns = 0;  ///< read() returned the instruction's first bytes
  std::int64_t last_rx_ns = 0;   ///< read() returned its last byte
  std::int64_t computed_ns = 0;  ///< the first reply was built (backend values read)
  std::int64_t first_tx_ns = 0;  ///< the first status packet's write() returned
  std::int64_t last_tx_ns = 0;   ///< the last status packet's write() returned
};

/// Newest records kept; preallocated, loop-safe push (rt::TraceRing).
using InstructionTraceRing = rt::TraceRing<InstructionTrace>;

}  // namespace capstep::sim
