#pragma once
// An ideal lateral LIP walker for controller/learner tests: point feet, instantaneous support
// exchange, exact closed-form propagation. Optional model errors: the plant's omega may differ from
// the controller's, and each foot may land `foot_offset` wider (+) or narrower (-) than commanded.
#include "control/balance/lip.hpp"

namespace capstep::control::test {

struct LipPlant {
  double omega = 4.0;
  double foot_offset = 0.0;  // [m] added to |step_size| at touchdown
  LipState s;                // in the support frame
  int support_sign = 1;

  void propagate(double t) { s = lip_propagate(s, omega, t); }

  // New foot at step_size (signed, support frame): the CoM relative to it is y - S.
  void exchange(double step_size) {
    const double actual = step_size + (step_size >= 0 ? foot_offset : -foot_offset);
    s.y -= actual;
    support_sign = -support_sign;
  }
};

}  // namespace capstep::control::test
