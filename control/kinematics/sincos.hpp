#pragma once
/// Batched sine and cosine of every joint angle, once per cycle. libm's sincos costs ~11 ns per
/// call, more than all of forward kinematics' matrix work for a 20-DOF robot; this routine has no
/// branches or calls, so the compiler vectorises it (SSE2 at the default flags, AVX2 with
/// -march=x86-64-v3).
///
/// Method (fdlibm's): n = round(x * 2/pi) by the 1.5*2^52 trick; r = x - n*pi/2 with pi/2 split in
/// three parts (Cody-Waite), exact for |x| < 2^20 * pi/2; sin and cos of r in [-pi/4, pi/4] by
/// fdlibm's __kernel_sin/__kernel_cos minimax polynomials; the quadrant n mod 4 swaps and negates.
/// Accuracy: within 2.3e-16 absolute of the correctly rounded result for |x| <= 1e5 (tested
/// against std::sin/std::cos). Larger |x| (not a joint angle) lose accuracy gracefully.
#include <cstddef>

namespace capstep::control {

/// s[i] = sin(x[i]), c[i] = cos(x[i]) for i < n. Safe in the loop: noexcept, no allocation.
void sincos_batch(const double* x, double* s, double* c, std::size_t n) noexcept;

}  // namespace capstep::control
