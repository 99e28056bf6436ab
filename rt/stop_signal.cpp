// SIGINT/SIGTERM -> one atomic flag (async-signal-safe because it is always lock-free).
#include "rt/stop_signal.hpp"

#include <atomic>
#include <cerrno>
#include <csignal>
#include <system_error>

namespace capstep::rt {
namespace {
std::atomic<bool> g_stop{false};
std::atomic<int> g_count{0};
static_assert(std::atomic<bool>::is_always_lock_free);
static_assert(std::atomic<int>::is_always_lock_free);

extern "C" void on_stop_signal(int) {
  g_stop.store(true, std::memory_order_relaxed);
  g_count.fetch_add(1, std::memory_order_relaxed);
}
}  // namespace

void install_stop_signal_handlers() {
  struct sigaction action {};
  action.sa_handler = on_stop_signal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = 0;  // no SA_RESTART: a blocking wait returns EINTR and sees the flag
  for (int sig : {SIGINT, SIGTERM}) {
    if (sigaction(sig, &action, nullptr) != 0)
      throw std::system_error(errno, std::generic_category(), "sigaction");
  }
}

bool stop_signal_received() noexcept { return g_stop.load(std::memory_order_relaxed); }
void request_process_stop() noexcept { g_stop.store(true, std::memory_order_relaxed); }
void clear_stop_signal() noexcept {
  g_stop.store(false, std::memory_order_relaxed);
  g_count.store(0, std::memory_order_relaxed);
}
int stop_signals_received() noexcept { return g_count.load(std::memory_order_relaxed); }

}  // namespace capstep::rt
