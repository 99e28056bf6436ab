#pragma once
/// What the parameter server (param_server.hpp) hands to the loop and to the logger. Both
/// trivially copyable: the loop takes LiveBalanceParams from a seqlock mailbox at the start of a
/// cycle (a lock-free swap at the cycle boundary), the logger takes ParamChange from an SPSC ring.
#include <array>
#include <cstdint>
#include <type_traits>

#include "control/actuation/actuation_config.hpp"
#include "control/balance/capture_step_controller.hpp"
#include "control/balance/step_learner.hpp"
#include "control/gait/stepping_gait.hpp"

namespace capstep::telemetry {

/// Server -> loop: the whole set of live parameters, validated by the YAML loaders: the balance
/// config's and, when the server has the actuation config, its compliance settings.
struct LiveBalanceParams {
  control::CaptureStepParams controller;
  control::StepLearnerParams learner;
  control::SteppingGaitParams gait;
  bool has_actuation = false;
  control::ActuationConfig actuation;
};

/// Server -> logger: one accepted change, for the /events message of the cycle that applied it.
struct ParamChange {
  std::array<char, 64> name{};  ///< "section.key", NUL-terminated
  double old_value = 0.0, new_value = 0.0;
};

static_assert(std::is_trivially_copyable_v<LiveBalanceParams>, "travels through a Mailbox");
static_assert(std::is_trivially_copyable_v<ParamChange>, "travels through an SPSC ring");

}  // namespace capstep::telemetry
