#pragma once
/// Pseudo-terminal helpers for the device emulators (termios2 only: this header's source must
/// not mix <termios.h> and <asm/termbits.h>).
#include <cstdint>
#include <string>

namespace capstep::sim {

/// An open pty: the master fd (non-blocking), a held slave fd, and the slave path. Raw mode is
/// set once, before the path is handed out.
struct PtyPair {
  int master = -1;
  int slave = -1;
  std::string slave_path;
};

/// Opens a raw pty pair; throws std::runtime_error on failure.
PtyPair open_raw_pty();
/// The baud rate the client configured (master and slave share one termios); 0 if unknown.
std::uint32_t pty_client_baud(int fd) noexcept;

}  // namespace capstep::sim
