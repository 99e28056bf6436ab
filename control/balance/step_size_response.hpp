#pragma once
/// How the open-loop orbit answers the commanded step size, against what the paper's learner
/// assumes. On the controller's LIP, a symmetric orbit walked with the step time T fixed has its
/// exchange at delta = S/2 and its apex at alpha = (S/2) / cosh(omega T/2), so
///   d alpha / d S = 1 / (2 cosh(omega T/2)) > 0:
/// a larger step keeps the CoM further from the next support foot. That is the sign the learning
/// rule f += eta (y_apex - alpha) relies on (an apex beyond alpha: the step was too large).
/// `capstep identify --step-sizes` walks the robot's open-loop gait at several commanded step
/// sizes and fits the measured landing and apex against them (docs/capture_steps.md).
#include <cstddef>

namespace capstep::control {

/// Least-squares line y = intercept + slope x.
struct LineFit {
  std::size_t n = 0;
  double slope = 0.0;
  double intercept = 0.0;
  double slope_se = 0.0;  ///< standard error of the slope; NaN for two points (no residual)
};

/// Fits the n points (x[i], y[i]). Throws std::invalid_argument when fewer than two points or all
/// x are equal (no slope).
LineFit fit_line(const double* x, const double* y, std::size_t n);

/// d alpha / d S of a symmetric LIP orbit walked with step time T [s] (see above).
double lip_apex_per_step_size(double omega, double step_time) noexcept;

}  // namespace capstep::control
