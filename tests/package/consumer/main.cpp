// Links capstep::control from an installed capstep and uses rt and control headers.
#include "control/balance/lip.hpp"
#include "rt/spsc_ring.hpp"
#include <cstdio>
int main() {
  capstep::rt::SpscRing<int> ring(8);
  ring.try_push(1);
  std::printf("omega %.3f\n", capstep::control::lip_omega(0.6));
}
