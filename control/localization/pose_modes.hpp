#pragma once
/// The modes of the particle distribution and the pose estimate taken from the heaviest one.
///
/// Method: the particles' weights are binned into cells of modes.radius_m x modes.radius_m x
/// modes.angle_deg; from the heaviest cell's weighted mean, a mean shift over the window
/// |p - c| < radius_m, |theta - theta_c| < angle_rad (three iterations, circular mean for theta)
/// finds the mode's centre; the particles inside the final window form the mode (its weight, its
/// weighted covariance) and are set aside; repeated for up to modes.max_modes modes while a mode
/// holds at least modes.min_weight of the total. The estimate is the heaviest mode's mean (the
/// NimbRo code's mean-shift window plays the same part), its covariance the mode's, so a
/// symmetric field's mirrored hypothesis shows as a second mode instead of a wide covariance.
/// Loop-safe: noexcept, allocation-free (the scratch arrays are sized by the caller).
#include <array>
#include <cstddef>
#include <span>
#include <vector>

#include "control/localization/localization_config.hpp"
#include "control/world/field_observations.hpp"

namespace capstep::control {

/// One particle: a pose hypothesis and the log of its normalised weight.
struct Particle {
  FieldPose pose;
  double log_w = 0.0;
};

/// A cluster of particles.
struct PoseMode {
  FieldPose pose;
  double weight = 0.0;                 ///< fraction of the total weight
  std::array<double, 9> covariance{};  ///< row-major over (x, y, theta), m^2, m rad, rad^2
};

inline constexpr std::size_t kMaxModes = 32;

/// Scratch for find_modes, sized once from the field and the parameters.
struct ModeScratch {
  std::size_t nx = 0, ny = 0, nt = 0;
  double x0 = 0.0, y0 = 0.0;  ///< the grid's lower corner in the field frame
  /// Sizes the grid for `field` (plus `margin_m` around it) and `n` particles.
  void resize(const FieldModel& field, const ModeParams& p, double margin_m, std::size_t n);
  std::span<double> histogram() noexcept { return histogram_; }
  std::span<unsigned char> taken() noexcept { return taken_; }
  /// Per particle: weight, cos and sin of the heading, cell (computed once per find_modes).
  std::span<double> weight() noexcept { return weight_; }
  std::span<double> cos_theta() noexcept { return cos_; }
  std::span<double> sin_theta() noexcept { return sin_; }
  std::span<std::size_t> cell() noexcept { return cell_; }

 private:
  std::vector<double> histogram_;
  std::vector<unsigned char> taken_;
  std::vector<double> weight_, cos_, sin_;
  std::vector<std::size_t> cell_;
};

/// Finds the modes of `particles` (weights exp(log_w), summing to 1) into `modes`, heaviest
/// first; returns how many (at most min(p.max_modes, modes.size())). Loop-safe.
std::size_t find_modes(const ModeParams& p, std::span<const Particle> particles,
                       ModeScratch& scratch, std::span<PoseMode> modes) noexcept;

}  // namespace capstep::control
