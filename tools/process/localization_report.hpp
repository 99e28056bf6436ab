#pragma once
/// The localization's part of `capstep run`'s status line, summary and summary.json: the
/// published pose, its spread and modes, the channels' counts and, in simulation, the error
/// against the true pose. Builds strings: not for the loop.
#include <string>

#include "control/localization/particle_filter.hpp"
#include "tools/process/localization_thread.hpp"

namespace capstep::tools {

struct LocalizationSummary {
  bool ran = false;
  bool has_estimate = false;
  control::LocalizationEstimate estimate;  ///< the last one published
  LocalizationFeedReport feed;
  control::CompassModel compass;  ///< the mapping of the compass reading onto the field
};

/// "pose (-1.52, -2.01, 90 deg) 1 mode" for the status line ("pose -" before the first).
std::string localization_status_text(bool has_estimate, const control::LocalizationEstimate& e);
/// The summary's lines (nothing when localization did not run).
void print_localization_summary(const LocalizationSummary& s);
/// The value of summary.json's "localization" key (null when it did not run).
std::string localization_json(const LocalizationSummary& s);

}  // namespace capstep::tools
