#pragma once
/// Clean stop on SIGINT/SIGTERM: a handler that only sets a lock-free atomic flag, which periodic
/// loops poll once per cycle (rt/periodic_loop.hpp). The process decides whether to install it.
namespace capstep::rt {

/// Installs the SIGINT and SIGTERM handlers (idempotent). Throws std::system_error on failure.
void install_stop_signal_handlers();
/// True once SIGINT or SIGTERM arrived (or request_process_stop() was called).
bool stop_signal_received() noexcept;
/// Sets the flag as a signal would (tests, or a supervisor thread).
void request_process_stop() noexcept;
/// How many SIGINT/SIGTERM arrived (request_process_stop() does not count): a process with an
/// orderly shutdown takes a second signal as "now".
int stop_signals_received() noexcept;
/// Clears the flag and the count (tests; a tool that runs several loops one after the other).
void clear_stop_signal() noexcept;

}  // namespace capstep::rt
