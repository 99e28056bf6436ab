// The compass mapping against hand values: the field's heading and the declination, the wrap at
// +-180 deg, and the field-heading calibration giving back the facing it was measured with.
#include "control/localization/compass_heading.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "control/localization/field_heading.hpp"

namespace capstep::control {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

CompassModel compass(double field_heading_deg, double declination_deg) {
  CompassModel m;
  m.field_heading_rad = field_heading_deg * kDeg;
  m.declination_rad = declination_deg * kDeg;
  return m;
}

TEST(CompassHeading, FieldThetaIsTheReadingLessTheFieldHeadingPlusTheDeclination) {
  // The field's +x axis points 30 deg west of north; the estimator reads 75 deg: the robot faces
  // 45 deg in the field.
  EXPECT_NEAR(field_theta_from_compass(compass(30.0, 0.0), 75.0 * kDeg), 45.0 * kDeg, 1e-12);
  // An uncorrected magnetic reading: 3 deg of declination are added back.
  EXPECT_NEAR(field_theta_from_compass(compass(30.0, 3.0), 72.0 * kDeg), 45.0 * kDeg, 1e-12);
  // Facing the own goal of a field whose axis is 170 deg: the reading -10 deg wraps to 180 deg.
  EXPECT_NEAR(std::abs(field_theta_from_compass(compass(170.0, 0.0), -10.0 * kDeg)), 180.0 * kDeg,
              1e-12);
  // The field heading of -100 deg, reading 170 deg: 270 deg, that is -90 deg.
  EXPECT_NEAR(field_theta_from_compass(compass(-100.0, 0.0), 170.0 * kDeg), -90.0 * kDeg, 1e-12);
}

TEST(CompassHeading, ExpectedReadingInvertsTheMapping) {
  const CompassModel m = compass(-140.0, 2.5);
  EXPECT_NEAR(expected_compass_heading(m, 0.0), -142.5 * kDeg, 1e-12);
  EXPECT_NEAR(expected_compass_heading(m, 90.0 * kDeg), -52.5 * kDeg, 1e-12);
  for (double theta_deg = -175.0; theta_deg < 180.0; theta_deg += 25.0)
    EXPECT_NEAR(field_theta_from_compass(m, expected_compass_heading(m, theta_deg * kDeg)),
                theta_deg * kDeg, 1e-12);
}

TEST(CompassHeading, TheCalibratedFieldHeadingMapsTheMeasuringFacingBack) {
  // The robot stood facing 60 deg in the field and read 100 deg: the field's heading is 40 deg,
  // and with it the same reading maps back to 60 deg.
  FieldHeadingCalibration c;
  for (int i = 0; i < 10; ++i) c.add(100.0 * kDeg);
  const CompassModel m = compass(c.field_heading_rad(60.0 * kDeg) / kDeg, 0.0);
  EXPECT_NEAR(m.field_heading_rad, 40.0 * kDeg, 1e-9);
  EXPECT_NEAR(field_theta_from_compass(m, 100.0 * kDeg), 60.0 * kDeg, 1e-9);
}

}  // namespace
}  // namespace capstep::control
