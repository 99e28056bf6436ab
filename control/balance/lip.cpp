#include "control/balance/lip.hpp"

namespace capstep::control {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Later (larger-u) root u = e^{omega t} of  c1 u^2 - 2 x u + c2 = 0, or NaN if none with u > 0.
// For c1 != 0 the larger root in t is u = x/c1 + sqrt(x^2/c1^2 - c2/c1) whatever the sign of c1
// (for c1 < 0 the "+" branch is the larger one because dividing by c1 flips the order).
double later_exp_root(double c1, double c2, double x) noexcept {
  if (std::abs(c1) < 1e-12) {
    // y(t) = c2/2 e^{-omega t}: a single crossing, if x and c2 share a sign.
    if (x == 0.0) return kNaN;
    const double u = c2 / (2.0 * x);
    return u > 0.0 ? u : kNaN;
  }
  const double disc = x * x / (c1 * c1) - c2 / c1;
  if (disc < 0.0) return kNaN;
  const double u = x / c1 + std::sqrt(disc);
  return u > 0.0 ? u : kNaN;
}

}  // namespace

double lip_omega(double com_height, double gravity) noexcept {
  if (!(com_height > 0.0) || !(gravity > 0.0)) return kNaN;
  return std::sqrt(gravity / com_height);
}

LipState lip_propagate(const LipState& s, double omega, double t) noexcept {
  const double ch = std::cosh(omega * t);
  const double sh = std::sinh(omega * t);
  return {s.y * ch + s.ydot / omega * sh, omega * s.y * sh + s.ydot * ch};
}

double lip_orbital_energy(const LipState& s, double omega) noexcept {
  return 0.5 * s.ydot * s.ydot - 0.5 * omega * omega * s.y * s.y;
}

double lip_energy_of_apex(double apex, double omega) noexcept {
  return -0.5 * omega * omega * apex * apex;
}

double lip_time_to_location(const LipState& s, double omega, double x) noexcept {
  const double c1 = s.y + s.ydot / omega;
  const double c2 = s.y - s.ydot / omega;
  const double u = later_exp_root(c1, c2, x);
  return std::isnan(u) ? kNaN : std::log(u) / omega;
}

double lip_time_to_apex(const LipState& s, double omega) noexcept {
  const double c1 = s.y + s.ydot / omega;
  const double c2 = s.y - s.ydot / omega;
  if (c1 == 0.0 && c2 == 0.0) return 0.0;  // at rest on the pivot: the apex is now
  const double r = c2 / c1;
  if (!(r > 0.0) || !std::isfinite(r)) return kNaN;
  return std::log(r) / (2.0 * omega);
}

double lip_time_to_velocity(const LipState& s, double omega, double v) noexcept {
  // ydot(t) = omega/2 (c1 e^{omega t} - c2 e^{-omega t}):  c1 u^2 - (2v/omega) u - c2 = 0.
  const double c1 = s.y + s.ydot / omega;
  const double c2 = s.y - s.ydot / omega;
  const double u = later_exp_root(c1, -c2, v / omega);
  return std::isnan(u) ? kNaN : std::log(u) / omega;
}

double lip_apex_location(const LipState& s, double omega) noexcept {
  const double e = lip_orbital_energy(s, omega);
  if (!(e < 0.0)) return s.y == 0.0 && s.ydot == 0.0 ? 0.0 : kNaN;
  const double a = std::sqrt(-2.0 * e) / omega;
  return s.y >= 0.0 ? a : -a;  // with E < 0 the CoM never crosses the pivot: same side as y
}

double lip_origin(const LipState& s, double omega, double x, double v) noexcept {
  const double d2 = (s.ydot * s.ydot - v * v) / (omega * omega) + x * x;
  if (d2 < 0.0) return kNaN;
  const double d = std::sqrt(d2);
  return x >= 0.0 ? s.y - d : s.y + d;  // y - p = d sign(x)
}

double lip_zmp_to_reach(const LipState& s, double omega, double x, double t) noexcept {
  if (!(t > 0.0) || !(omega > 0.0)) return kNaN;
  const double a = std::exp(omega * t);
  const double b = 1.0 / a;
  // a + b - 2 = 4 sinh^2(wt / 2), without the cancellation of a + b - 2 at small wt.
  const double sh = std::sinh(0.5 * omega * t);
  return ((a + b) * s.y + (a - b) * s.ydot / omega - 2.0 * x) / (4.0 * sh * sh);
}

}  // namespace capstep::control
