#include "sim/ode_runtime.hpp"

#include <ode/ode.h>

#include <mutex>
#include <stdexcept>

namespace capstep::sim {

void ensure_ode_ready() {
  static std::once_flag process_once;
  std::call_once(process_once, [] {
    if (dInitODE2(0) == 0) {
      throw std::runtime_error("ODE: dInitODE2 failed (library could not be initialised)");
    }
  });
  thread_local bool thread_ready = false;
  if (!thread_ready) {
    if (dAllocateODEDataForThread(dAllocateMaskAll) == 0) {
      throw std::runtime_error("ODE: dAllocateODEDataForThread failed for this thread");
    }
    thread_ready = true;
  }
}

bool ensure_ode_ready_noexcept() noexcept {
  thread_local bool ready = false;
  if (ready) return true;
  try {
    ensure_ode_ready();
    ready = true;
  } catch (...) {
    return false;
  }
  return true;
}

const char* ode_configuration() noexcept { return dGetConfiguration(); }

}  // namespace capstep::sim
