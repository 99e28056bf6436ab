// Duration text <-> ns.
#include "rt/duration.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace capstep::rt {

std::int64_t parse_duration_ns(std::string_view text, std::int64_t plain_unit_ns,
                               std::string_view what) {
  const auto fail = [&]() -> std::int64_t {
    throw std::invalid_argument(std::string(what) + " '" + std::string(text) +
                                "': expected a non-negative number with an optional unit ns, "
                                "us, ms, s, min or h (e.g. 1ms, 500us, 30s)");
  };
  std::size_t i = 0;
  double integer = 0.0;
  double fraction = 0.0;
  double scale = 1.0;
  bool digits = false;
  while (i < text.size() && text[i] >= '0' && text[i] <= '9') {
    integer = integer * 10.0 + (text[i++] - '0');
    digits = true;
  }
  if (i < text.size() && text[i] == '.') {
    ++i;
    while (i < text.size() && text[i] >= '0' && text[i] <= '9') {
      scale /= 10.0;
      fraction += (text[i++] - '0') * scale;
      digits = true;
    }
  }
  if (!digits) return fail();
  const std::string_view unit = text.substr(i);
  double unit_ns = 0.0;
  if (unit.empty()) {
    unit_ns = static_cast<double>(plain_unit_ns);
  } else if (unit == "ns") {
    unit_ns = 1.0;
  } else if (unit == "us") {
    unit_ns = 1e3;
  } else if (unit == "ms") {
    unit_ns = 1e6;
  } else if (unit == "s") {
    unit_ns = 1e9;
  } else if (unit == "min") {
    unit_ns = 60e9;
  } else if (unit == "h") {
    unit_ns = 3600e9;
  } else {
    return fail();
  }
  const double ns = (integer + fraction) * unit_ns;
  if (!(ns < 9.2e18)) return fail();
  return static_cast<std::int64_t>(std::llround(ns));
}

std::string format_duration(std::int64_t ns) {
  char buffer[48];
  const double v = static_cast<double>(ns);
  if (ns % 1'000'000'000 == 0 || ns >= 10'000'000'000) {
    std::snprintf(buffer, sizeof(buffer), "%g s", v / 1e9);
  } else if (ns % 1'000'000 == 0 || ns >= 10'000'000) {
    std::snprintf(buffer, sizeof(buffer), "%g ms", v / 1e6);
  } else if (ns % 1'000 == 0 || ns >= 10'000) {
    std::snprintf(buffer, sizeof(buffer), "%g us", v / 1e3);
  } else {
    std::snprintf(buffer, sizeof(buffer), "%lld ns", static_cast<long long>(ns));
  }
  return buffer;
}

}  // namespace capstep::rt
