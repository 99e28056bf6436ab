// The fall monitor on synthetic attitudes: a slow lean is not a fall, a fast tip past the early
// tilt is, and before the tilt limit; lying still on the front, the back or a side is told
// apart; standing up again is upright. The shipped config/falls.yaml loads, bad keys are errors.
#include "control/behavior/fall_monitor.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <string>

namespace capstep::control {
namespace {

const FallConfig& config() {
  static const FallConfig c =
      load_fall_config(std::string(CAPSTEP_SOURCE_DIR) + "/config/falls.yaml");
  return c;
}

Eigen::Matrix3d pitched(double rad) {
  return Eigen::AngleAxisd(rad, Eigen::Vector3d::UnitY()).toRotationMatrix();
}

/// Tilts about y from `from` to `to` at `rate` (rad/s), 1 kHz; the phase at the end.
FallPhase tip(FallMonitorState& s, double from, double to, double rate) {
  const double dt = 1e-3;
  const double sign = to > from ? 1.0 : -1.0;
  for (double a = from; sign * (to - a) > 0.0; a += sign * rate * dt)
    update_fall_monitor(config(), s, pitched(a), Eigen::Vector3d(0, sign * rate, 0), dt);
  return s.phase;
}

FallPhase rest(FallMonitorState& s, double angle, double seconds) {
  for (int i = 0; i < int(seconds * 1000); ++i)
    update_fall_monitor(config(), s, pitched(angle), Eigen::Vector3d::Zero(), 1e-3);
  return s.phase;
}

TEST(FallMonitor, ASlowLeanIsNotAFallAFastTipIsEarly) {
  FallMonitorState s;
  EXPECT_EQ(tip(s, 0.0, 0.6, 0.2), FallPhase::upright) << "a slow lean short of the tilt limit";
  EXPECT_EQ(tip(s, 0.6, 0.0, 0.2), FallPhase::upright);
  FallMonitorState f;
  double detected_at = -1.0;
  for (double a = 0.0; a < 1.5 && detected_at < 0.0; a += 2.0e-3) {  // 2 rad/s
    update_fall_monitor(config(), f, pitched(a), Eigen::Vector3d(0, 2.0, 0), 1e-3);
    if (f.phase == FallPhase::falling) detected_at = a;
  }
  EXPECT_GT(detected_at, config().early_tilt_rad);
  EXPECT_LT(detected_at, config().early_tilt_rad + 0.1)
      << "as soon as it leans past the early tilt";
  EXPECT_EQ(f.falls, 1U);
}

TEST(FallMonitor, LyingStillOnTheFrontTheBackOrASideAndUpAgain) {
  const double half_pi = std::acos(0.0);
  for (const auto& [angle, expect] :
       {std::pair{half_pi, FallPhase::lying_prone}, std::pair{-half_pi, FallPhase::lying_supine}}) {
    FallMonitorState s;
    tip(s, 0.0, angle, 3.0);
    EXPECT_EQ(s.phase, FallPhase::falling);
    EXPECT_EQ(rest(s, angle, 0.3), FallPhase::falling) << "not yet still long enough";
    EXPECT_EQ(rest(s, angle, 0.3), expect) << to_string(s.phase);
    EXPECT_TRUE(is_lying(s.phase));
    tip(s, angle, 0.0, 1.0);  // a get-up
    EXPECT_EQ(s.phase, FallPhase::upright);
    EXPECT_EQ(s.falls, 1U);
  }
  FallMonitorState side;
  const Eigen::Matrix3d on_side =
      Eigen::AngleAxisd(half_pi, Eigen::Vector3d::UnitX()).toRotationMatrix();
  update_fall_monitor(config(), side, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), 1e-3);
  for (int i = 0; i < 1000; ++i)
    update_fall_monitor(config(), side, on_side, Eigen::Vector3d::Zero(), 1e-3);
  EXPECT_EQ(side.phase, FallPhase::lying_side);
}

TEST(FallConfig, BadKeysNameFileLineAndFix) {
  auto error_of = [](const std::string& text) {
    try {
      fall_config_from_string(text, "config/falls.yaml");
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const std::string good =
      "early_tilt_deg: 20\nfalling_tilt_rate_deg_s: 60\nfalling_tilt_deg: 40\nlying_tilt_deg: 65\n"
      "still_rate_deg_s: 15\nstill_time_s: 0.5\nside_margin_deg: 30\nrate_filter_tau_s: 0.02\n"
      "protect_stiffness: 0.3\nprotect_timeout_s: 1.5\n";
  EXPECT_EQ(error_of(good), "");
  EXPECT_NE(error_of(good + "tilt: 3\n").find("config/falls.yaml:11: tilt: unknown key"),
            std::string::npos);
  EXPECT_NE(error_of(good.substr(good.find('\n') + 1)).find("early_tilt_deg: missing key"),
            std::string::npos);
  std::string low = good;
  low.replace(low.find("falling_tilt_deg: 40"), 20, "falling_tilt_deg: 10");
  EXPECT_NE(error_of(low).find("config/falls.yaml:3: falling_tilt_deg: not above early_tilt_deg"),
            std::string::npos)
      << error_of(low);
}

}  // namespace
}  // namespace capstep::control
