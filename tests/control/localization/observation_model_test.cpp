// The observation models against their closed forms: the expected detection of a landmark by
// plain trigonometry, the Gaussian exponent with the chord metric (equal to the squared angle to
// second order), the X-crossing's four-fold symmetry, the line's perpendicular foot, the compass.
#include "control/localization/observation_model.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace capstep::control {
namespace {

constexpr double kPi = std::numbers::pi;

ObservationNoise noise() {
  ObservationNoise n;
  n.sigma_distance_m = 0.1;
  n.sigma_distance_per_m = 0.05;
  n.sigma_bearing_rad = 0.1;
  n.sigma_orientation_rad = 0.3;
  n.outlier = 0.2;
  return n;
}

TEST(ObservationModel, ExpectedDetectionIsDistanceAndBearingInTheRobotFrame) {
  const FieldPose pose{1.0, 2.0, kPi / 2};  // facing +y
  const Landmark lm{LandmarkType::l_corner, {1.0 + 1.0, 2.0 + 3.0}, 0.25, 1};
  const Detection d = expected_detection(pose, lm);
  EXPECT_NEAR(d.distance_m, std::sqrt(10.0), 1e-12);
  // In the robot frame (x along field +y, y along field -x) the landmark is at (3, -1).
  EXPECT_NEAR(d.bearing_rad, std::atan2(-1.0, 3.0), 1e-12);
  EXPECT_NEAR(d.orientation_in_robot_rad, 0.25 - kPi / 2, 1e-12);
}

TEST(ObservationModel, LogLikelihoodMatchesTheClosedForm) {
  const FieldPose pose{0.5, -0.3, 0.4};
  const Landmark lm{LandmarkType::t_junction, {2.0, 1.0}, 1.2, 1};
  const Detection truth = expected_detection(pose, lm);
  const Detection d{LandmarkType::t_junction, truth.distance_m + 0.12, truth.bearing_rad - 0.07,
                    truth.orientation_in_robot_rad + 0.2};
  const ObservationNoise n = noise();
  const double sd = n.sigma_distance_m + n.sigma_distance_per_m * d.distance_m;
  const double closed =
      -0.5 * (0.12 * 0.12 / (sd * sd) + 2.0 * (1.0 - std::cos(0.07)) / (0.1 * 0.1) +
              2.0 * (1.0 - std::cos(0.2)) / (0.3 * 0.3));
  const double got =
      landmark_log_likelihood(prepare_detection(d, n), PoseTrig(pose), PreparedLandmark(lm));
  EXPECT_NEAR(got, closed, 1e-9);
  // The chord is the angle to second order: the Gaussian in the angles themselves is close.
  const double gaussian = -0.5 * (0.12 * 0.12 / (sd * sd) + 0.07 * 0.07 / 0.01 + 0.04 / 0.09);
  EXPECT_NEAR(got, gaussian, 0.01 * std::abs(gaussian));
  // A perfect detection has log l = 0; the mixture then gives 1.
  EXPECT_NEAR(
      landmark_log_likelihood(prepare_detection(truth, n), PoseTrig(pose), PreparedLandmark(lm)),
      0.0, 1e-12);
  EXPECT_NEAR(mixture(n.outlier, 0.0), 1.0, 1e-12);
  EXPECT_NEAR(mixture(n.outlier, -1e9), n.outlier, 1e-12);
}

TEST(ObservationModel, BearingWrapsAndXCrossingsRepeatEveryQuarterTurn) {
  const FieldPose pose{0.0, 0.0, 0.0};
  const Landmark behind{LandmarkType::goal_post, {-2.0, 1e-3}, 0.0, 0};
  const Detection truth = expected_detection(pose, behind);
  Detection d = truth;
  d.bearing_rad = truth.bearing_rad - 2.0 * kPi;  // the same direction, written another way
  const ObservationNoise n = noise();
  EXPECT_NEAR(
      landmark_log_likelihood(prepare_detection(d, n), PoseTrig(pose), PreparedLandmark(behind)),
      0.0, 1e-9);
  const Landmark x{LandmarkType::x_crossing, {2.0, 0.0}, 0.0, 4};
  Detection dx = expected_detection(pose, x);
  const double base =
      landmark_log_likelihood(prepare_detection(dx, n), PoseTrig(pose), PreparedLandmark(x));
  dx.orientation_in_robot_rad += kPi / 2;
  EXPECT_NEAR(
      landmark_log_likelihood(prepare_detection(dx, n), PoseTrig(pose), PreparedLandmark(x)), base,
      1e-9);
  // A small turn e costs 2 (1 - cos 4e) / 16 = e^2 to second order.
  dx.orientation_in_robot_rad += 0.05;
  EXPECT_NEAR(
      landmark_log_likelihood(prepare_detection(dx, n), PoseTrig(pose), PreparedLandmark(x)),
      -0.5 * 2.0 * (1.0 - std::cos(0.2)) / 16.0 / (0.3 * 0.3), 1e-9);
}

TEST(ObservationModel, LineIsSeenAtThePerpendicularFoot) {
  const LineSegment line{{-4.5, 3.0}, {4.5, 3.0}};
  const FieldPose pose{1.0, 1.0, 0.0};
  Detection d;
  ASSERT_TRUE(expected_line_detection(pose, line, d));
  EXPECT_NEAR(d.distance_m, 2.0, 1e-12);
  EXPECT_NEAR(d.bearing_rad, kPi / 2, 1e-12);
  EXPECT_NEAR(
      line_log_likelihood(prepare_detection(d, noise()), PoseTrig(pose), PreparedLine(line)), 0.0,
      1e-12);
  // Beyond the segment's end (plus the margin) the line is no candidate.
  EXPECT_FALSE(expected_line_detection({5.0, 1.0, 0.0}, line, d));
  EXPECT_TRUE(std::isinf(line_log_likelihood(prepare_detection(d, noise()),
                                             PoseTrig({5.0, 1.0, 0.0}), PreparedLine(line))));
}

TEST(ObservationModel, CompassExpectsTheHeadingPlusTheFieldsHeading) {
  CompassModel m;
  m.field_heading_rad = 0.3;
  m.declination_rad = 0.1;
  m.sigma_rad = 0.2;
  EXPECT_NEAR(compass_log_likelihood(m, 1.0 + 0.3 - 0.1, 1.0), 0.0, 1e-12);
  EXPECT_NEAR(compass_log_likelihood(m, 1.0 + 0.2 + 0.05, 1.0), -(1.0 - std::cos(0.05)) / 0.04,
              1e-12);
  // The mirrored heading is the least likely.
  EXPECT_NEAR(compass_log_likelihood(m, 0.2 + kPi, 0.0), -2.0 / 0.04, 1e-9);
}

}  // namespace
}  // namespace capstep::control
