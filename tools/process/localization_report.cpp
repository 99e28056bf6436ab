#include "tools/process/localization_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "control/localization/compass_heading.hpp"

namespace capstep::tools {
namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;

std::string num(double v) {
  if (!std::isfinite(v)) return "null";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

double sd(const control::LocalizationEstimate& e, int i) {
  return std::sqrt(std::max(0.0, e.covariance[static_cast<std::size_t>(4 * i)]));
}

double error_m(const LocalizationSummary& s) {
  return std::hypot(s.estimate.pose.x_m - s.feed.truth_in_field.x_m,
                    s.estimate.pose.y_m - s.feed.truth_in_field.y_m);
}

double error_rad(const LocalizationSummary& s) {
  return std::abs(control::wrap_angle(s.estimate.pose.theta_rad - s.feed.truth_in_field.theta_rad));
}

const char* sources(const LocalizationSummary& s) {
  return s.feed.vision ? "odometry, compass, simulated camera"
                       : "odometry and compass (no vision yet)";
}

}  // namespace

std::string localization_status_text(bool has_estimate, const control::LocalizationEstimate& e) {
  if (!has_estimate) return "pose -";
  char buf[96];
  std::snprintf(buf, sizeof buf, "pose (%+5.2f, %+5.2f, %+4.0f deg) %u mode%s", e.pose.x_m,
                e.pose.y_m, e.pose.theta_rad * kRadToDeg, e.modes, e.modes == 1 ? "" : "s");
  return buf;
}

void print_localization_summary(const LocalizationSummary& s) {
  if (!s.ran) return;
  const auto& f = s.feed;
  if (s.has_estimate) {
    const auto& e = s.estimate;
    std::printf(
        "  localization        pose (%.2f m, %.2f m, %.1f deg), sd (%.2f m, %.2f m, %.1f "
        "deg), %u mode(s); %s\n",
        e.pose.x_m, e.pose.y_m, e.pose.theta_rad * kRadToDeg, sd(e, 0), sd(e, 1),
        sd(e, 2) * kRadToDeg, e.modes, sources(s));
    if (f.has_truth)
      std::printf(
          "  localization error  %.3f m, %.1f deg against the true pose (%.2f m, %.2f m, "
          "%.1f deg)\n",
          error_m(s), error_rad(s) * kRadToDeg, f.truth_in_field.x_m, f.truth_in_field.y_m,
          f.truth_in_field.theta_rad * kRadToDeg);
  } else {
    std::printf("  localization        no estimate yet; %s\n", sources(s));
  }
  std::printf(
      "  localization feed   %llu inputs, %llu dropped, %llu updates, %llu worker "
      "allocations after its first update; compass %.1f deg -> %.1f deg on the field\n",
      static_cast<unsigned long long>(f.inputs), static_cast<unsigned long long>(f.dropped),
      static_cast<unsigned long long>(f.updates),
      static_cast<unsigned long long>(f.worker_allocations), f.compass_heading_rad * kRadToDeg,
      control::field_theta_from_compass(s.compass, f.compass_heading_rad) * kRadToDeg);
}

std::string localization_json(const LocalizationSummary& s) {
  if (!s.ran) return "null";
  const auto& f = s.feed;
  const auto& e = s.estimate;
  std::string j = "{\"vision\": " + std::string(f.vision ? "true" : "false") +
                  ", \"has_estimate\": " + (s.has_estimate ? "true" : "false");
  j += ", \"x_m\": " + num(e.pose.x_m) + ", \"y_m\": " + num(e.pose.y_m) +
       ", \"theta_deg\": " + num(e.pose.theta_rad * kRadToDeg);
  j += ", \"sd_x_m\": " + num(sd(e, 0)) + ", \"sd_y_m\": " + num(sd(e, 1)) +
       ", \"sd_theta_deg\": " + num(sd(e, 2) * kRadToDeg);
  j += ", \"modes\": " + std::to_string(e.modes) + ", \"confidence\": " + num(e.confidence);
  j += ", \"inputs\": " + std::to_string(f.inputs) + ", \"dropped\": " + std::to_string(f.dropped) +
       ", \"updates\": " + std::to_string(f.updates) +
       ", \"worker_allocations\": " + std::to_string(f.worker_allocations) +
       ", \"detections\": " + std::to_string(f.detections);
  j += ", \"compass_valid\": " + std::string(f.compass_valid ? "true" : "false") +
       ", \"compass_heading_deg\": " + num(f.compass_heading_rad * kRadToDeg) +
       ", \"estimator_heading_deg\": " + num(f.estimator_heading_rad * kRadToDeg) +
       ", \"compass_theta_deg\": " +
       num(control::field_theta_from_compass(s.compass, f.compass_heading_rad) * kRadToDeg) +
       ", \"field_heading_deg\": " + num(s.compass.field_heading_rad * kRadToDeg) +
       ", \"declination_deg\": " + num(s.compass.declination_rad * kRadToDeg);
  if (f.has_truth)
    j += ", \"truth\": {\"x_m\": " + num(f.truth_in_field.x_m) +
         ", \"y_m\": " + num(f.truth_in_field.y_m) +
         ", \"theta_deg\": " + num(f.truth_in_field.theta_rad * kRadToDeg) +
         "}, \"error_m\": " + num(error_m(s)) + ", \"error_deg\": " + num(error_rad(s) * kRadToDeg);
  return j + "}";
}

}  // namespace capstep::tools
