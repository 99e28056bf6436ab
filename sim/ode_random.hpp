#pragma once
/// ODE's random generator, one stream per world instead of one per process.
///
/// QuickStep reorders its constraint rows with `dRandInt`, and ODE 0.16 keeps that generator's
/// state in one process-wide variable updated with an atomic compare-exchange. Two worlds stepping
/// in two threads therefore (a) interleave one stream, so neither run is reproducible, and (b)
/// bounce that variable's cache line between the cores a few hundred times per step.
///
/// capstep defines `dRand`, `dRandInt`, `dRandReal`, `dRandGetSeed` and `dRandSetSeed` itself with
/// ODE's exact algorithm (the same 32-bit LCG and the same mapping to [0, n)), so a run draws the
/// same numbers as before, but on the stream the calling thread has selected with
/// `OdeRandomScope` (each World selects its own while it steps). libode calls these functions
/// through its PLT, so the executable's definitions take their place (ELF symbol interposition);
/// `ode_random_is_per_world()` checks that this happened, and if it did not (a libode linked with
/// -Bsymbolic), `seed_ode_random()` falls back to seeding ODE's own process-wide generator.
#include <cstdint>

namespace capstep::sim {

/// The state of one stream (ODE's LCG: s <- 1664525 s + 1013904223 mod 2^32).
struct OdeRandomStream {
  std::uint32_t state = 0;
  /// QuickStep shuffles its rows every 8 iterations with swap(order[i], order[dRandInt(i + 1)]);
  /// with `fixed_order` dRandInt(n) returns n - 1 (draws nothing), so the shuffle is the identity
  /// and the rows keep their natural order. Only QuickStep calls dRandInt while a world steps.
  bool fixed_order = false;
};

/// While alive, ODE's random functions called in this thread draw from `stream`. Scopes nest.
/// Loop function: two thread_local pointer writes.
class OdeRandomScope {
 public:
  explicit OdeRandomScope(OdeRandomStream& stream) noexcept;
  ~OdeRandomScope();
  OdeRandomScope(const OdeRandomScope&) = delete;
  OdeRandomScope& operator=(const OdeRandomScope&) = delete;

 private:
  OdeRandomStream* previous_;
};

/// True if libode's own calls (QuickStep's reordering) reach the per-stream generator. Checked
/// once per process.
bool ode_random_is_per_world() noexcept;

/// Seeds `stream` (keeps fixed_order); without interposition also ODE's process-wide generator (the old behaviour:
/// reproducible only while one world per process steps QuickStep at a time).
void seed_ode_random(OdeRandomStream& stream, std::uint64_t seed) noexcept;

}  // namespace capstep::sim
