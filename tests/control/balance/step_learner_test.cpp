#include "control/balance/step_learner.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "tests/control/balance/allocation_probe.hpp"

namespace capstep::control {
namespace {

constexpr double kAlpha = 0.04;

StepLearnerParams grid() {
  StepLearnerParams p;
  p.y_min = 0.0;
  p.y_max = 0.1;
  p.y_nodes = 11;  // 1 cm
  p.ydot_min = -0.5;
  p.ydot_max = 0.5;
  p.ydot_nodes = 11;  // 0.1 m/s
  return p;
}

// One step visiting `states`, then a step whose apex (closest approach) is `apex`.
void learn_step(StepLearner& l, std::initializer_list<std::pair<double, double>> states,
                double apex) {
  for (const auto& [y, yd] : states) l.record(y, yd);
  l.support_exchanged();
  l.record(apex + 0.01, -0.1);
  l.record(apex, 0.0);
  l.record(apex + 0.01, 0.1);
  l.support_exchanged();
}

TEST(StepLearner, StartsAtZero) {
  StepLearner l(grid(), kAlpha);
  EXPECT_EQ(l.node_count(), 121u);
  for (double y = -0.1; y < 0.2; y += 0.01) EXPECT_EQ(l.correction(y, 0.3), 0.0);
}

TEST(StepLearner, RejectsBadParameters) {
  StepLearnerParams p = grid();
  p.y_nodes = 1;
  EXPECT_THROW(StepLearner(p, kAlpha), std::invalid_argument);
  p = grid();
  p.eta = 0.0;
  EXPECT_THROW(StepLearner(p, kAlpha), std::invalid_argument);
}

// The paper's rule, per cell: every state visited in the step rises by exactly eta * e, however
// many cycles were spent there; the update uses the NEXT step's apex, applied when it ends.
TEST(StepLearner, PerCellUpdateRaisesVisitedStatesByEtaTimesError) {
  StepLearner l(grid(), kAlpha);
  for (int i = 0; i < 50; ++i) l.record(0.053, 0.12);  // one cell, 50 cycles
  l.record(0.047, 0.27);                               // a second cell
  EXPECT_EQ(l.correction(0.053, 0.12), 0.0);
  l.support_exchanged();
  l.record(0.07, -0.2);
  l.record(0.06, 0.0);
  l.record(0.065, 0.2);
  EXPECT_EQ(l.stats().updates, 0u);  // the apex is known when the step ends
  l.support_exchanged();
  ASSERT_EQ(l.stats().updates, 1u);
  EXPECT_NEAR(l.stats().last_apex, 0.06, 1e-15);
  const double expected = 0.2 * (0.06 - kAlpha);
  EXPECT_NEAR(l.correction(0.053, 0.12), expected, 1e-12);
  EXPECT_NEAR(l.correction(0.051, 0.101), expected, 1e-12);  // same cell
  EXPECT_NEAR(l.correction(0.047, 0.27), expected, 1e-12);
  EXPECT_EQ(l.correction(0.02, -0.3), 0.0);  // far away: untouched
  // The states of the second step were not updated by its own apex.
  EXPECT_EQ(l.correction(0.07, -0.2), 0.0);
}

TEST(StepLearner, PerSampleUpdateCountsEverySample) {
  StepLearnerParams p = grid();
  p.update_mode = LearnerUpdateMode::per_sample;
  StepLearner l(p, kAlpha);
  // Exactly on a node: weight 1 there, 3 samples.
  for (int i = 0; i < 3; ++i) l.record(0.05, 0.1);
  l.support_exchanged();
  l.record(0.07, -0.1);
  l.record(0.06, 0.0);
  l.record(0.065, 0.1);
  l.support_exchanged();  // apex 0.06
  EXPECT_NEAR(l.correction(0.05, 0.1), 3 * 0.2 * (0.06 - kAlpha), 1e-12);
}

TEST(StepLearner, BilinearInterpolationBetweenUpdatedAndUntouchedNodes) {
  StepLearnerParams p = grid();
  p.update_mode = LearnerUpdateMode::per_sample;
  StepLearner l(p, kAlpha);
  learn_step(l, {{0.05, 0.1}}, 0.05);  // node (0.05, 0.1) gets 0.2 * 0.01
  const double v = 0.2 * (0.05 - kAlpha);
  EXPECT_NEAR(l.correction(0.05, 0.1), v, 1e-12);
  EXPECT_NEAR(l.correction(0.055, 0.1), 0.5 * v, 1e-12);
  EXPECT_NEAR(l.correction(0.045, 0.15), 0.25 * v, 1e-12);
  EXPECT_NEAR(l.correction(0.05, 0.125), 0.75 * v, 1e-12);
}

TEST(StepLearner, NoApexSkipsTheUpdate) {
  StepLearner l(grid(), kAlpha);
  l.record(0.05, 0.1);
  l.support_exchanged();
  l.record(0.02, -0.3);
  l.record(-0.01, -0.3);  // crossed the support foot: no apex
  l.record(-0.02, 0.1);
  l.support_exchanged();
  EXPECT_EQ(l.stats().updates, 0u);
  EXPECT_EQ(l.stats().skipped_no_apex, 1u);
  // A step without any sample has no apex either.
  l.support_exchanged();
  EXPECT_EQ(l.stats().skipped_no_apex, 2u);
  for (double y = 0; y < 0.1; y += 0.01) EXPECT_EQ(l.correction(y, 0.1), 0.0);
}

TEST(StepLearner, ApexIsTheClosestApproachOfTheStep) {
  StepLearner l(grid(), kAlpha);
  l.record(0.05, 0.1);
  l.support_exchanged();
  l.record(0.045, 0.02);  // the step starts moving outward: closest at its first sample
  l.record(0.05, 0.05);
  l.support_exchanged();
  EXPECT_EQ(l.stats().updates, 1u);
  EXPECT_NEAR(l.stats().last_apex, 0.045, 1e-15);
}

// A push in step k+1: step k's update (waiting for step k+1's apex) and the states of step k+1
// before the push are dropped; the states after the push are learned from step k+2's apex.
TEST(StepLearner, DisturbanceDropsThePendingUpdateAndTheStatesBeforeIt) {
  StepLearner l(grid(), kAlpha);
  l.record(0.05, 0.1);  // step k
  l.support_exchanged();
  l.record(0.07, -0.1);  // step k+1, before the push
  l.disturbed();
  l.record(0.03, 0.4);  // after the push
  l.support_exchanged();
  EXPECT_EQ(l.stats().updates, 0u) << "step k's update used the pushed apex";
  EXPECT_EQ(l.stats().disturbances, 1u);
  l.record(0.03, 0.0);  // step k+2: apex 0.03
  l.support_exchanged();
  EXPECT_EQ(l.stats().updates, 1u);
  const double v = 0.2 * (0.03 - kAlpha);
  EXPECT_NEAR(l.correction(0.03, 0.4), v, 1e-12) << "the post-push state is learned";
  EXPECT_EQ(l.correction(0.07, -0.1), 0.0) << "the pre-push state is not";
  EXPECT_EQ(l.correction(0.05, 0.1), 0.0);
}

// States recorded with remember = false (before record_from_phase) are not updated, but their
// positions still count for the apex of their step.
TEST(StepLearner, StatesNotRememberedStillSetTheApex) {
  StepLearner l(grid(), kAlpha);
  l.record(0.09, -0.3, false);  // step k, early: not learned
  l.record(0.06, 0.2);          // step k, late: learned
  l.support_exchanged();
  l.record(0.03, 0.0, false);  // step k+1: its apex (0.03) comes before the phase
  l.record(0.05, 0.1, true);
  l.support_exchanged();
  ASSERT_EQ(l.stats().updates, 1u);
  EXPECT_NEAR(l.stats().last_apex, 0.03, 1e-15);
  EXPECT_NEAR(l.correction(0.06, 0.2), 0.2 * (0.03 - kAlpha), 1e-12);
  EXPECT_EQ(l.correction(0.09, -0.3), 0.0) << "a state before record_from_phase was learned";
}

TEST(StepLearner, RecordFromPhaseMustBeAPhase) {
  StepLearnerParams p = grid();
  p.record_from_phase = 1.0;
  EXPECT_NE(validate(p).find("record_from_phase"), std::string::npos);
  p.record_from_phase = -0.1;
  EXPECT_NE(validate(p).find("record_from_phase"), std::string::npos);
  p.record_from_phase = 0.75;
  EXPECT_EQ(validate(p), "");
}

TEST(StepLearner, ResetDiscardsPendingStates) {
  StepLearner l(grid(), kAlpha);
  l.record(0.05, 0.1);
  l.support_exchanged();
  l.reset_step();
  l.record(0.07, -0.1);
  l.record(0.05, 0.1);
  l.support_exchanged();
  EXPECT_EQ(l.stats().updates, 0u);
  EXPECT_EQ(l.correction(0.05, 0.1), 0.0);
}

TEST(StepLearner, CorrectionIsBounded) {
  StepLearnerParams p = grid();
  p.max_correction = 0.01;
  StepLearner l(p, kAlpha);
  for (int i = 0; i < 100; ++i) learn_step(l, {{0.05, 0.1}}, 0.09);
  EXPECT_NEAR(l.correction(0.05, 0.1), 0.01, 1e-15);
  for (int i = 0; i < 200; ++i) learn_step(l, {{0.05, 0.1}}, 0.0001);
  EXPECT_NEAR(l.correction(0.05, 0.1), -0.01, 1e-15);
}

TEST(StepLearner, OutOfRangeStatesAreCountedNotRecorded) {
  StepLearner l(grid(), kAlpha);
  l.record(0.5, 0.1);
  l.record(0.05, 3.0);
  EXPECT_EQ(l.stats().out_of_range, 2u);
  l.support_exchanged();
  l.record(0.07, -0.1);
  l.record(0.05, 0.1);
  l.support_exchanged();
  EXPECT_EQ(l.stats().updates, 0u);  // nothing was waiting
  EXPECT_EQ(l.correction(0.5, 0.1), 0.0);
}

TEST(StepLearner, LoopFunctionsDoNotAllocate) {
  StepLearner l(StepLearnerParams{}, kAlpha);
  double sink = 0.0;
  capstep::test::AllocationScope scope;
  for (int step = 0; step < 20; ++step) {
    for (int i = 0; i < 300; ++i) {
      const double t = i / 300.0;
      const double y = 0.03 + 0.05 * std::abs(t - 0.4);
      const double yd = 0.4 * (t - 0.4);
      l.record(y, yd);
      sink += l.correction(y, yd);
    }
    l.support_exchanged();
  }
  l.reset_step();
  EXPECT_EQ(scope.allocations(), 0u);
  EXPECT_GT(l.stats().updates, 10u);
  EXPECT_TRUE(std::isfinite(sink));
}

// --- persistence ---

class StepLearnerFile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("capstep_learner_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
            "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
    path_ = (dir_ / "table.txt").string();
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  StepLearner trained() {
    StepLearner l(grid(), kAlpha);
    learn_step(l, {{0.05, 0.1}, {0.043, 0.33}}, 0.05);
    learn_step(l, {{0.061, -0.12}}, 0.031);
    return l;
  }
  std::string read_all() {
    std::ifstream in(path_);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }
  void write_all(const std::string& s) { std::ofstream(path_, std::ios::trunc) << s; }
  // Loads `text`; expects failure mentioning `needle`, and the learner unchanged.
  void expect_load_error(const std::string& text, const std::string& needle) {
    write_all(text);
    StepLearner l = trained();
    const std::vector<double> before = l.values();
    try {
      l.load(path_);
      ADD_FAILURE() << "loaded a bad file, expected: " << needle;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(path_), std::string::npos) << e.what();
    }
    EXPECT_EQ(l.values(), before);
  }

  std::filesystem::path dir_;
  std::string path_;
};

TEST_F(StepLearnerFile, SaveLoadRoundTripIsExact) {
  const StepLearner a = trained();
  a.save(path_);
  StepLearner b(grid(), kAlpha);
  b.load(path_);
  EXPECT_EQ(a.values(), b.values());
  EXPECT_NE(a.values(), std::vector<double>(a.node_count(), 0.0));
  // No temp file left behind.
  int files = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir_)) ++files;
  EXPECT_EQ(files, 1);
}

TEST_F(StepLearnerFile, SaveReplacesAtomicallyAndReportsUnwritableFolder) {
  trained().save(path_);
  StepLearner zero(grid(), kAlpha);
  zero.save(path_);  // replaces
  StepLearner c = trained();
  c.load(path_);
  EXPECT_EQ(c.values(), zero.values());
  EXPECT_THROW(zero.save((dir_ / "missing" / "t.txt").string()), std::runtime_error);
}

TEST_F(StepLearnerFile, MissingFile) {
  StepLearner l(grid(), kAlpha);
  EXPECT_THROW(l.load((dir_ / "none.txt").string()), std::runtime_error);
}

TEST_F(StepLearnerFile, CorruptFilesAreRejectedWithTheirLine) {
  trained().save(path_);
  const std::string good = read_all();
  auto replace = [&](const std::string& from, const std::string& to) {
    std::string s = good;
    const auto pos = s.find(from);
    EXPECT_NE(pos, std::string::npos) << from;
    return s.replace(pos, from.size(), to);
  };
  expect_load_error("", ":1: missing 'capstep-step-learner'");
  expect_load_error(replace("capstep-step-learner 1", "something 1"), ":1: expected");
  expect_load_error(replace("capstep-step-learner 1", "capstep-step-learner 7"), "version 7");
  expect_load_error(replace("y 0 0.10000000000000001 11", "y 0 0.2 11"), ":2: y axis");
  expect_load_error(replace("ydot -0.5 0.5 11", "ydot -0.5 0.5 12"), ":3: ydot axis");
  expect_load_error(replace("alpha 0.040000000000000001", "alpha 0.05"), ":4: alpha");
  expect_load_error(good.substr(0, good.rfind('\n', good.size() / 2) + 1), "truncated");
  expect_load_error(good.substr(0, good.size() / 2), "fewer than 11");
  const auto values_at = good.find("values\n") + 7;
  std::string bad_number = good;
  bad_number.replace(values_at, 1, "x");
  expect_load_error(bad_number, ":6: row 0 has fewer");
  std::string flipped = good;
  const auto digit = good.find("0.0", values_at + 1);  // a non-zero value
  ASSERT_NE(digit, std::string::npos);
  const auto nz = good.find_first_of("123456789", digit + 3);
  flipped[nz] = flipped[nz] == '1' ? '2' : '1';
  expect_load_error(flipped, "checksum mismatch");
}

// A table learned under a larger bound is refused with the fix, not clamped silently.
TEST_F(StepLearnerFile, ATableBeyondTheCorrectionBoundNamesTheBoundAndTheFix) {
  trained().save(path_);
  StepLearnerParams p = grid();
  p.max_correction = 1e-4;
  StepLearner tight(p, kAlpha);
  const std::vector<double> before = tight.values();
  try {
    tight.load(path_);
    ADD_FAILURE() << "loaded corrections beyond max_correction";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path_), std::string::npos) << what;
    EXPECT_NE(what.find("exceeds learner.max_correction = 0.0001 m"), std::string::npos) << what;
    EXPECT_NE(what.find("delete the file"), std::string::npos) << what;
    // The largest correction of the table, and a bound (rounded up) that admits it.
    double largest = 0.0;
    const StepLearner saved = trained();
    for (double v : saved.values()) largest = std::max(largest, std::abs(v));
    char text[64];
    std::snprintf(text, sizeof text, "correction %.4f m", largest);
    EXPECT_NE(what.find(text), std::string::npos) << what << " (largest " << largest << ")";
    std::snprintf(text, sizeof text, "at least %.4f", std::ceil(largest * 1e4) / 1e4);
    EXPECT_NE(what.find(text), std::string::npos) << what;
  }
  EXPECT_EQ(tight.values(), before);
}

TEST_F(StepLearnerFile, GridMismatchIsAnErrorNotASilentReinterpretation) {
  trained().save(path_);
  StepLearnerParams p = grid();
  p.y_nodes = 21;
  StepLearner other(p, kAlpha);
  EXPECT_THROW(other.load(path_), std::runtime_error);
}

}  // namespace
}  // namespace capstep::control
