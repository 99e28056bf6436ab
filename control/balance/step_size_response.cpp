#include "control/balance/step_size_response.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace capstep::control {

LineFit fit_line(const double* x, const double* y, std::size_t n) {
  if (n < 2) throw std::invalid_argument("fit_line: need at least two points for a slope");
  double mx = 0.0, my = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    mx += x[i];
    my += y[i];
  }
  mx /= static_cast<double>(n);
  my /= static_cast<double>(n);
  double sxx = 0.0, sxy = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    sxx += (x[i] - mx) * (x[i] - mx);
    sxy += (x[i] - mx) * (y[i] - my);
  }
  if (!(sxx > 0.0)) throw std::invalid_argument("fit_line: all x are equal, no slope");
  LineFit f;
  f.n = n;
  f.slope = sxy / sxx;
  f.intercept = my - f.slope * mx;
  if (n > 2) {
    double ssr = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      const double r = y[i] - f.intercept - f.slope * x[i];
      ssr += r * r;
    }
    f.slope_se = std::sqrt(ssr / static_cast<double>(n - 2) / sxx);
  } else {
    f.slope_se = std::numeric_limits<double>::quiet_NaN();
  }
  return f;
}

double lip_apex_per_step_size(double omega, double step_time) noexcept {
  return 1.0 / (2.0 * std::cosh(0.5 * omega * step_time));
}

}  // namespace capstep::control
