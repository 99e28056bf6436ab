// The field-heading calibration: the circular mean across the +-pi seam, the facing subtracted,
// the spread of normal readings close to their standard deviation.
#include "control/localization/field_heading.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "control/localization/filter_rng.hpp"

namespace capstep::control {
namespace {

TEST(FieldHeadingCalibration, CircularMeanMinusFacingAndSpread) {
  FieldHeadingCalibration c;
  EXPECT_TRUE(std::isinf(c.spread_rad()));
  FilterRng rng(5);
  const double pi = std::numbers::pi;
  // Readings around 179 deg: an arithmetic mean would land near 0.
  for (int i = 0; i < 20000; ++i) c.add(std::remainder(pi - 0.02 + 0.05 * rng.normal(), 2 * pi));
  EXPECT_NEAR(c.field_heading_rad(0.0), pi - 0.02, 2e-3);
  EXPECT_NEAR(c.field_heading_rad(pi / 2), pi / 2 - 0.02, 2e-3);
  EXPECT_NEAR(c.spread_rad(), 0.05, 2e-3);
  EXPECT_EQ(c.samples(), 20000u);
}

}  // namespace
}  // namespace capstep::control
