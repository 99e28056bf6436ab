// Localization trials on the simulated field: with the compass a walking robot's filter ends on
// the true pose and its convergence time is reported; a kidnapped robot's filter recovers; the
// same seed gives the same trial; the summary counts correct and mirrored endings.
#include "sim/field/localization_trial.hpp"

#include <gtest/gtest.h>

#include <string>

#include "control/localization/localization_config.hpp"
#include "control/world/field_loader.hpp"
#include "sim/field/localization_campaign.hpp"

namespace capstep::sim {
namespace {

struct TrialWorld {
  control::FieldModel field =
      control::load_field_model(std::string(CAPSTEP_SOURCE_DIR) + "/config/field.yaml");
  control::LocalizationConfig localization = control::load_localization_config(
      std::string(CAPSTEP_SOURCE_DIR) + "/config/localization.yaml");
  PerceptionConfig perception =
      load_perception_config(std::string(CAPSTEP_SOURCE_DIR) + "/config/perception.yaml");
  TrialWorld() { localization.particles = 500; }
};

TEST(LocalizationTrial, WithTheCompassTheWalkingRobotEndsOnItsTruePose) {
  TrialWorld s;
  int correct = 0;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    TrialSpec spec;
    spec.seed = seed;
    spec.duration_s = 15.0;
    const TrialResult r = run_localization_trial(s.field, s.localization, s.perception, spec);
    ASSERT_EQ(r.samples.size(), 150u);
    if (r.correct_at_end) {
      ++correct;
      EXPECT_GE(r.convergence_s, 0.0);
      EXPECT_LT(r.convergence_s, 15.0);
    }
    EXPECT_FALSE(r.mirrored_at_end);
  }
  EXPECT_GE(correct, 2);
}

TEST(LocalizationTrial, AKidnappedRobotRecoversAndTheSameSeedRepeats) {
  TrialWorld s;
  TrialSpec spec;
  spec.seed = 4;
  spec.duration_s = 20.0;
  spec.kidnap = true;
  spec.kidnap_at_s = 8.0;
  const TrialResult a = run_localization_trial(s.field, s.localization, s.perception, spec);
  const TrialResult b = run_localization_trial(s.field, s.localization, s.perception, spec);
  EXPECT_TRUE(a.correct_at_end) << "final error " << a.final_position_error_m << " m";
  EXPECT_GE(a.convergence_s, 0.0);
  ASSERT_EQ(a.samples.size(), b.samples.size());
  for (std::size_t i = 0; i < a.samples.size(); ++i)
    ASSERT_EQ(a.samples[i].position_error_m, b.samples[i].position_error_m) << i;
  // Right after the kidnap the estimate is far from the robot.
  EXPECT_FALSE(a.samples[80].correct);
  const TrialSetSummary sum = summarise_trials({a, b});
  EXPECT_EQ(sum.trials, 2);
  EXPECT_EQ(sum.correct, a.correct_at_end ? 2 : 0);
  EXPECT_EQ(sum.t_s.size(), a.samples.size());
}

}  // namespace
}  // namespace capstep::sim
