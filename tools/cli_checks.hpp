#pragma once
/// Number checks for command-line options. CLI::Range lets NaN through (every comparison with NaN
/// is false), and a NaN or infinite duration, rate or impulse then hangs a loop, trips an ODE
/// assertion or is written into every figure. `finite_in(lo, hi, unit)` refuses anything that is
/// not a finite number in [lo, hi], naming the bounds and the unit.
#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace capstep::tools {

/// A finite number in [lo, hi] (unit for the message, e.g. "s", "Hz", "N s"; "" for none).
inline CLI::Validator finite_in(double lo, double hi, const std::string& unit) {
  char range[96];
  std::snprintf(range, sizeof range, "[%g, %g]%s%s", lo, hi, unit.empty() ? "" : " ",
                unit.c_str());
  const std::string what = range;
  return CLI::Validator(
      [lo, hi, what](std::string& text) -> std::string {
        const char* begin = text.c_str();
        char* end = nullptr;
        const double v = std::strtod(begin, &end);
        const bool parsed = end != begin && *end == '\0';
        if (!parsed || !std::isfinite(v) || v < lo || v > hi)
          return "'" + text + "' is not a finite number in " + what;
        return std::string{};
      },
      "FINITE in " + what);
}

}  // namespace capstep::tools
