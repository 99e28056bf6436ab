#pragma once
/// config/balance.yaml: controller, learner and gait parameters plus the selected mode. Loading is
/// configure-time only (allocates, throws).
#include <optional>
#include <string>

#include "control/balance/capture_step_controller.hpp"
#include "control/balance/step_learner.hpp"
#include "control/gait/stepping_gait.hpp"
#include "control/gait/walk_velocity.hpp"

namespace capstep::control {

struct BalanceConfig {
  BalanceMode mode = BalanceMode::timing_step_learning;
  int startup_open_loop_steps = 2;  ///< open-loop steps after a (re)start before `mode` applies
  CaptureStepParams controller;
  StepLearnerParams learner;
  std::string learner_table = "learned_steps.txt";
  SteppingGaitParams gait;
  WalkLimits walk;
};

/// Parses and validates a balance config. Every key is required and unknown keys are rejected;
/// errors throw std::runtime_error "<name>:<line>: <key>: <what>; <fix>".
BalanceConfig load_balance_config(const std::string& path);
BalanceConfig parse_balance_config(const std::string& yaml_text, const std::string& name);

/// `yaml_text` with the value of `section`.`key` replaced (the line's indent and comment kept);
/// throws std::runtime_error naming `name` and the key when the line is missing or repeated. The
/// result is not validated: parse it (parse_balance_config) before use.
std::string with_balance_value(const std::string& yaml_text, const std::string& section,
                               const std::string& key, const std::string& value,
                               const std::string& name);
/// Writes `text` to `path` atomically (temp file + rename) after checking it loads
/// (parse_balance_config); throws naming the path otherwise.
void write_balance_text(const std::string& path, const std::string& text);
/// Writes alpha and delta into an existing balance config file in place (keeping comments and
/// every other line), atomically (temp file + rename). Used by `capstep identify`.
void write_alpha_delta(const std::string& path, double alpha, double delta);
/// Same, and controller.identified_c and identified_pivot (C and p of ydd = C (y - p), 1/s^2
/// and m; C = 0: the controller keeps omega = sqrt(g/h) about the sole, and p is written 0)
/// when C is given.
void write_identified(const std::string& path, double alpha, double delta,
                      std::optional<double> identified_c, double identified_pivot = 0.0);

}  // namespace capstep::control
