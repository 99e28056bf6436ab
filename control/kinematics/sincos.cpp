#include "control/kinematics/sincos.hpp"

#include <cstdint>
#include <cstring>

namespace capstep::control {
namespace {

// fdlibm: pi/2 = pio2_1 + pio2_2 + pio2_3 (+ ...), pio2_1 and pio2_2 with 33 significant bits.
constexpr double kTwoOverPi = 6.36619772367581382433e-01;
constexpr double kPio2_1 = 1.57079632673412561417e+00;
constexpr double kPio2_2 = 6.07710050630396597660e-11;
constexpr double kPio2_3 = 2.02226624871116645580e-21;
constexpr double kRound = 6755399441055744.0;  // 1.5 * 2^52

// fdlibm __kernel_sin / __kernel_cos coefficients.
constexpr double S1 = -1.66666666666666324348e-01, S2 = 8.33333333332248946124e-03,
                 S3 = -1.98412698298579493134e-04, S4 = 2.75573137070700676789e-06,
                 S5 = -2.50507602534068634195e-08, S6 = 1.58969099521155010221e-10;
constexpr double C1 = 4.16666666666666019037e-02, C2 = -1.38888888888741095749e-03,
                 C3 = 2.48015872894767294178e-05, C4 = -2.75573143513906633035e-07,
                 C5 = 2.08757232129817482790e-09, C6 = -1.13596475577881948265e-11;

inline std::uint64_t bits(double d) noexcept {
  std::uint64_t u;
  std::memcpy(&u, &d, sizeof u);
  return u;
}
inline double from_bits(std::uint64_t u) noexcept {
  double d;
  std::memcpy(&d, &u, sizeof d);
  return d;
}

}  // namespace

// Built twice on x86-64 with GCC: an x86-64-v3 (AVX2) clone and the baseline, chosen at load time
// by the CPU (GNU ifunc), so the default build stays portable yet uses 4-wide vectors where the
// robot's computer has them. The x86-64-v3 clone contracts multiply-adds into FMAs (GCC's default
// -ffp-contract=fast), so the clones may differ in the last bit; both stay within the tested
// 1e-15 of libm.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(__AVX2__) && \
    !defined(CAPSTEP_NO_TARGET_CLONES)
__attribute__((target_clones("arch=x86-64-v3", "default")))
#endif
void sincos_batch(const double* x, double* s, double* c, std::size_t n) noexcept {
  for (std::size_t i = 0; i < n; ++i) {
    const double t = x[i] * kTwoOverPi + kRound;
    const std::uint64_t quadrant = bits(t);  // low mantissa bits hold n (two's complement)
    const double k = t - kRound;
    const double r = ((x[i] - k * kPio2_1) - k * kPio2_2) - k * kPio2_3;
    // Estrin's scheme: short dependency chains, so consecutive elements overlap in the pipeline.
    const double z = r * r;
    const double z2 = z * z;
    const double z4 = z2 * z2;
    const double ps = (S1 + S2 * z) + z2 * (S3 + S4 * z) + z4 * (S5 + S6 * z);
    const double pc = (C1 + C2 * z) + z2 * (C3 + C4 * z) + z4 * (C5 + C6 * z);
    const double sin_r = r + (r * z) * ps;
    const double cos_r = (1.0 - 0.5 * z) + z2 * pc;
    // Quadrant q: sin = (s, c, -s, -c)[q], cos = (c, -s, -c, s)[q].
    const std::uint64_t swap = 0 - (quadrant & 1u);  // all ones when odd
    const std::uint64_t sb = bits(sin_r), cb = bits(cos_r);
    const std::uint64_t s_sel = (sb & ~swap) | (cb & swap);
    const std::uint64_t c_sel = (cb & ~swap) | (sb & swap);
    const std::uint64_t s_sign = (quadrant & 2u) << 62;
    const std::uint64_t c_sign = ((quadrant + 1u) & 2u) << 62;
    s[i] = from_bits(s_sel ^ s_sign);
    c[i] = from_bits(c_sel ^ c_sign);
  }
}

}  // namespace capstep::control
