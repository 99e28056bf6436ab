#pragma once
/// A printed trace of a motion played in the simulation (`capstep motion play --trace`, and the
/// motion tests under CAPSTEP_MOTION_TRACE=1): every `every_s` of simulated time one line of
/// ground truth: trunk tilt and height, head and CoM height, the CoM from the feet along the
/// trunk's x axis, contact points, the servo nearest its torque limit, and optionally the bodies
/// touching the ground. For tuning motions; prints (not a loop function).
#include <cstddef>

#include "sim/simulation.hpp"

namespace capstep::sim {

/// What to print; pass a pointer to it as the observer's context.
struct MotionTrace {
  double every_s = 0.2;
  double head_above_trunk_m = 0.3;  ///< the point traced as "head", on the trunk's z axis
  bool bodies_on_ground = false;    ///< also list the bodies within ground_margin_m of the floor
  double ground_margin_m = 0.005;
};

/// A MotionObserver (sim/motion_run.hpp): `context` is a MotionTrace* (nullptr: the defaults).
void print_motion_trace(const Simulation& sim, std::size_t keyframe, void* context);

}  // namespace capstep::sim
