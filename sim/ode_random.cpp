#include "sim/ode_random.hpp"

#include <ode/ode.h>

#include <dlfcn.h>

namespace capstep::sim {
namespace {

// The stream of the calling thread when no OdeRandomScope is active (e.g. a world another
// library steps directly): per thread, so threads never share a cache line through it.
thread_local OdeRandomStream thread_stream;
thread_local OdeRandomStream* current_stream = nullptr;

inline OdeRandomStream& stream() noexcept {
  return current_stream != nullptr ? *current_stream : thread_stream;
}

inline std::uint32_t& state() noexcept { return stream().state; }

}  // namespace

OdeRandomScope::OdeRandomScope(OdeRandomStream& stream) noexcept : previous_(current_stream) {
  current_stream = &stream;
}

OdeRandomScope::~OdeRandomScope() { current_stream = previous_; }

bool ode_random_is_per_world() noexcept {
  static const bool interposed = [] {
    // dMakeRandomVector lives in libode and calls dRandReal through libode's PLT: if that call
    // reaches the definition below, the probe stream advances.
    OdeRandomStream probe{12345u};
    {
      OdeRandomScope scope(probe);
      dReal v[1];
      dMakeRandomVector(v, 1, 1.0);
    }
    return probe.state != 12345u;
  }();
  return interposed;
}

void seed_ode_random(OdeRandomStream& stream, std::uint64_t seed) noexcept {
  stream.state = static_cast<std::uint32_t>(seed);
  if (!ode_random_is_per_world()) {
    // libode binds its calls to its own generator: seed that one (found past this executable).
    using SetSeed = void (*)(unsigned long);
    static const auto ode_set_seed = reinterpret_cast<SetSeed>(dlsym(RTLD_NEXT, "dRandSetSeed"));
    if (ode_set_seed != nullptr) ode_set_seed(static_cast<unsigned long>(seed));
  }
}

}  // namespace capstep::sim

// ODE 0.16's generator (ode/src/misc.cpp), bit for bit, on the selected stream. Default
// visibility so the executable exports them and libode's PLT calls bind here.
extern "C" {

__attribute__((visibility("default"))) unsigned long dRand(void) {
  std::uint32_t& s = capstep::sim::state();
  s = s * 1664525u + 1013904223u;
  return s;
}

__attribute__((visibility("default"))) unsigned long dRandGetSeed(void) {
  return capstep::sim::state();
}

__attribute__((visibility("default"))) void dRandSetSeed(unsigned long s) {
  capstep::sim::state() = static_cast<std::uint32_t>(s);
}

__attribute__((visibility("default"))) int dRandInt(int n) {
  // ODE's mapping of a 32-bit draw to [0, n): fold the high bits down as far as n needs, then
  // scale the low bits by n.
  if (capstep::sim::stream().fixed_order) return n > 0 ? n - 1 : 0;
  std::uint32_t r = static_cast<std::uint32_t>(dRand());
  const auto un = static_cast<std::uint32_t>(n);
  if (un <= 0x00010000u) {
    r ^= r >> 16;
    if (un <= 0x00000100u) {
      r ^= r >> 8;
      if (un <= 0x00000010u) {
        r ^= r >> 4;
        if (un <= 0x00000004u) {
          r ^= r >> 2;
          if (un <= 0x00000002u) {
            r ^= r >> 1;
            return static_cast<int>(r & (un >> 1));
          }
          return static_cast<int>(((r & 0x03u) * un) >> 2);
        }
        return static_cast<int>(((r & 0x0fu) * un) >> 4);
      }
      return static_cast<int>(((r & 0xffu) * un) >> 8);
    }
    return static_cast<int>(((r & 0xffffu) * un) >> 16);
  }
  return static_cast<int>((static_cast<std::uint64_t>(r) * un) >> 32);
}

__attribute__((visibility("default"))) dReal dRandReal(void) {
  return static_cast<dReal>(dRand()) / static_cast<dReal>(0xffffffffu);
}

}  // extern "C"
