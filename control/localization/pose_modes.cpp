// Modes by binning and mean shift (see the header).
#include "control/localization/pose_modes.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace capstep::control {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

double wrap(double a) noexcept { return std::remainder(a, kTwoPi); }

std::size_t clamp_index(double v, std::size_t n) noexcept {
  if (!(v > 0.0)) return 0;
  const auto i = static_cast<std::size_t>(v);
  return i >= n ? n - 1 : i;
}

struct Window {
  double wsum = 0.0, x = 0.0, y = 0.0, c = 0.0, s = 0.0;
  void add(const FieldPose& p, double w) noexcept {
    wsum += w;
    x += w * p.x_m;
    y += w * p.y_m;
    c += w * std::cos(p.theta_rad);
    s += w * std::sin(p.theta_rad);
  }
  FieldPose mean(const FieldPose& fallback) const noexcept {
    if (wsum <= 0.0) return fallback;
    return {x / wsum, y / wsum, std::atan2(s, c)};
  }
};

bool inside(const FieldPose& p, const FieldPose& centre, const ModeParams& m) noexcept {
  const double dx = p.x_m - centre.x_m, dy = p.y_m - centre.y_m;
  return dx * dx + dy * dy < m.radius_m * m.radius_m &&
         std::abs(wrap(p.theta_rad - centre.theta_rad)) < m.angle_rad;
}

}  // namespace

void ModeScratch::resize(const FieldModel& field, const ModeParams& p, double margin_m,
                         std::size_t n) {
  x0 = -field.half_length_m() - margin_m;
  y0 = -field.half_width_m() - margin_m;
  nx = static_cast<std::size_t>(std::ceil(-2.0 * x0 / p.radius_m));
  ny = static_cast<std::size_t>(std::ceil(-2.0 * y0 / p.radius_m));
  nt = static_cast<std::size_t>(std::ceil(kTwoPi / p.angle_rad));
  histogram_.assign(nx * ny * nt, 0.0);
  taken_.assign(n, 0);
}

std::size_t find_modes(const ModeParams& p, std::span<const Particle> particles,
                       ModeScratch& scratch, std::span<PoseMode> modes) noexcept {
  const std::span<double> hist = scratch.histogram();
  const std::span<unsigned char> taken = scratch.taken();
  std::fill(taken.begin(), taken.end(), 0);
  const double cell_t = kTwoPi / static_cast<double>(scratch.nt);
  auto cell_of = [&](const FieldPose& q) {
    const std::size_t ix = clamp_index((q.x_m - scratch.x0) / p.radius_m, scratch.nx);
    const std::size_t iy = clamp_index((q.y_m - scratch.y0) / p.radius_m, scratch.ny);
    const std::size_t it = clamp_index((q.theta_rad + std::numbers::pi) / cell_t, scratch.nt);
    return (ix * scratch.ny + iy) * scratch.nt + it;
  };
  const std::size_t limit =
      std::min<std::size_t>(static_cast<std::size_t>(p.max_modes), modes.size());
  std::size_t count = 0;
  // Light windows (below min_weight) are set aside too; at most as many of them as modes.
  for (std::size_t attempt = 0; attempt < 2 * limit && count < limit; ++attempt) {
    std::fill(hist.begin(), hist.end(), 0.0);
    double remaining = 0.0;
    for (std::size_t i = 0; i < particles.size(); ++i) {
      if (taken[i]) continue;
      const double w = std::exp(particles[i].log_w);
      hist[cell_of(particles[i].pose)] += w;
      remaining += w;
    }
    if (remaining < p.min_weight || remaining <= 0.0) break;
    const std::size_t best =
        static_cast<std::size_t>(std::max_element(hist.begin(), hist.end()) - hist.begin());
    Window start;
    for (std::size_t i = 0; i < particles.size(); ++i)
      if (!taken[i] && cell_of(particles[i].pose) == best)
        start.add(particles[i].pose, std::exp(particles[i].log_w));
    FieldPose centre = start.mean(particles[0].pose);
    for (int iteration = 0; iteration < 3; ++iteration) {
      Window w;
      for (std::size_t i = 0; i < particles.size(); ++i)
        if (!taken[i] && inside(particles[i].pose, centre, p))
          w.add(particles[i].pose, std::exp(particles[i].log_w));
      centre = w.mean(centre);
    }
    // The mode: weight, covariance about its centre, and its particles set aside.
    PoseMode mode;
    mode.pose = centre;
    for (std::size_t i = 0; i < particles.size(); ++i) {
      if (taken[i] || !inside(particles[i].pose, centre, p)) continue;
      taken[i] = 1;
      const double w = std::exp(particles[i].log_w);
      const double e[3] = {particles[i].pose.x_m - centre.x_m, particles[i].pose.y_m - centre.y_m,
                           wrap(particles[i].pose.theta_rad - centre.theta_rad)};
      mode.weight += w;
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) mode.covariance[r * 3 + c] += w * e[r] * e[c];
    }
    if (mode.weight < p.min_weight) {
      if (mode.weight <= 0.0) break;
      continue;
    }
    for (double& v : mode.covariance) v /= mode.weight;
    modes[count++] = mode;
  }
  std::sort(modes.begin(), modes.begin() + static_cast<std::ptrdiff_t>(count),
            [](const PoseMode& a, const PoseMode& b) { return a.weight > b.weight; });
  return count;
}

}  // namespace capstep::control
