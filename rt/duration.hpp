#pragma once
/// Parses human durations for command lines and config: "1ms", "500us", "2.5s", "250000ns",
/// "1min", "1h"; a plain number takes the caller's default unit (e.g. us for a period, as
/// cyclictest's -i, and s for a run length).
#include <cstdint>
#include <string>
#include <string_view>

namespace capstep::rt {

/// Returns the duration in ns (rounded to the nearest ns). Throws std::invalid_argument naming
/// `what` (e.g. "--period"), the text and the accepted forms when it is not a duration.
std::int64_t parse_duration_ns(std::string_view text, std::int64_t plain_unit_ns,
                               std::string_view what);

/// "1 ms", "500 us", "2.5 s": a short human form of `ns` for reports.
std::string format_duration(std::int64_t ns);

}  // namespace capstep::rt
