#pragma once
/// Undisturbed walking in the lockstep simulation (`capstep walk` and the walking tests): the
/// robot stands, then steps with a commanded velocity (zero: on the spot) for a while; what is
/// measured is whether it falls, how hot its servos get, and how well it walks the velocity.
/// The velocity actually walked is taken from the simulator's ground truth of the trunk over
/// the measuring window (after the velocity ramp), in the trunk's heading frame: the planar
/// displacement of each 10 ms rotated by the trunk's yaw, summed, over the window's length; the
/// leg odometry's figure over the same window beside it.
#include <cstdint>
#include <cstdio>
#include <vector>

#include "control/actuation/actuation_config.hpp"
#include "control/balance/balance_config.hpp"
#include "control/model/robot_model.hpp"
#include "sim/sim_config.hpp"

namespace capstep::sim {

struct WalkSpec {
  double stand_s = 0.5;     ///< standing before the walk starts
  double duration_s = 60;   ///< of stepping
  control::WalkVelocity velocity;  ///< commanded from the start of stepping
  /// [s] of stepping after which the walked velocity is measured (the start-up steps and the
  /// ramp are over); beyond duration_s: not measured.
  double measure_from_s = 5.0;
  std::FILE* trace = nullptr;  ///< per-cycle CSV (header written), or null
};

struct WalkOutcome {
  bool fell = false;
  double fell_after_s = 0.0;  ///< of stepping
  double hottest_c = 0.0;
  std::size_t hottest_joint = 0;
  double max_current_a = 0.0;  ///< largest |current| of any joint (all its servos)
  std::size_t max_current_joint = 0;
  int thermal_stops = 0;
  std::uint64_t steps = 0;
  double measured_s = 0.0;            ///< length of the measuring window (0: none)
  control::WalkVelocity walked;       ///< ground truth over the window
  control::WalkVelocity odometry;     ///< the gait's leg odometry over the window
  std::vector<double> joint_hottest_c;  ///< per joint, the run's peak temperature
};

/// Writes the header of WalkSpec::trace's per-cycle CSV.
void write_walk_trace_header(std::FILE* trace);

/// One walk; throws what the rig throws on bad configs.
WalkOutcome walk_in_sim(const control::RobotModel& model, const control::BalanceConfig& balance,
                        const control::ActuationConfig& actuation, const SimConfig& sim_config,
                        std::uint64_t seed, const WalkSpec& spec);

}  // namespace capstep::sim
