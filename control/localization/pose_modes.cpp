// Modes by binning and mean shift (see the header).
#include "control/localization/pose_modes.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace capstep::control {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

std::size_t clamp_index(double v, std::size_t n) noexcept {
  if (!(v > 0.0)) return 0;
  const auto i = static_cast<std::size_t>(v);
  return i >= n ? n - 1 : i;
}

// Headings are kept in [-pi, pi], so one correction wraps a difference.
double wrap_difference(double d) noexcept {
  if (d > std::numbers::pi) return d - kTwoPi;
  if (d < -std::numbers::pi) return d + kTwoPi;
  return d;
}

struct Window {
  double wsum = 0.0, x = 0.0, y = 0.0, c = 0.0, s = 0.0;
  void add(const FieldPose& p, double w, double cos_theta, double sin_theta) noexcept {
    wsum += w;
    x += w * p.x_m;
    y += w * p.y_m;
    c += w * cos_theta;
    s += w * sin_theta;
  }
  FieldPose mean(const FieldPose& fallback) const noexcept {
    if (wsum <= 0.0) return fallback;
    return {x / wsum, y / wsum, std::atan2(s, c)};
  }
};

bool inside(const FieldPose& p, const FieldPose& centre, const ModeParams& m) noexcept {
  const double dx = p.x_m - centre.x_m, dy = p.y_m - centre.y_m;
  return dx * dx + dy * dy < m.radius_m * m.radius_m &&
         std::abs(wrap_difference(p.theta_rad - centre.theta_rad)) < m.angle_rad;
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
  weight_.assign(n, 0.0);
  cos_.assign(n, 0.0);
  sin_.assign(n, 0.0);
  cell_.assign(n, 0);
}

std::size_t find_modes(const ModeParams& p, std::span<const Particle> particles,
                       ModeScratch& scratch, std::span<PoseMode> modes) noexcept {
  const std::span<double> hist = scratch.histogram();
  const std::span<unsigned char> taken = scratch.taken();
  const std::span<double> weight = scratch.weight(), cos_t = scratch.cos_theta(),
                          sin_t = scratch.sin_theta();
  const std::span<std::size_t> cell = scratch.cell();
  std::fill(taken.begin(), taken.end(), 0);
  const double cell_t = kTwoPi / static_cast<double>(scratch.nt);
  auto cell_of = [&](const FieldPose& q) {
    const std::size_t ix = clamp_index((q.x_m - scratch.x0) / p.radius_m, scratch.nx);
    const std::size_t iy = clamp_index((q.y_m - scratch.y0) / p.radius_m, scratch.ny);
    const std::size_t it = clamp_index((q.theta_rad + std::numbers::pi) / cell_t, scratch.nt);
    return (ix * scratch.ny + iy) * scratch.nt + it;
  };
  for (std::size_t i = 0; i < particles.size(); ++i) {
    weight[i] = std::exp(particles[i].log_w);
    cos_t[i] = std::cos(particles[i].pose.theta_rad);
    sin_t[i] = std::sin(particles[i].pose.theta_rad);
    cell[i] = cell_of(particles[i].pose);
  }
  const std::size_t limit =
      std::min<std::size_t>(static_cast<std::size_t>(p.max_modes), modes.size());
  std::size_t count = 0;
  // Light windows (below min_weight) are set aside too; at most as many of them as modes.
  for (std::size_t attempt = 0; attempt < 2 * limit && count < limit; ++attempt) {
    std::fill(hist.begin(), hist.end(), 0.0);
    double remaining = 0.0;
    for (std::size_t i = 0; i < particles.size(); ++i) {
      if (taken[i]) continue;
      hist[cell[i]] += weight[i];
      remaining += weight[i];
    }
    if (remaining < p.min_weight || remaining <= 0.0) break;
    const std::size_t best =
        static_cast<std::size_t>(std::max_element(hist.begin(), hist.end()) - hist.begin());
    Window start;
    for (std::size_t i = 0; i < particles.size(); ++i)
      if (!taken[i] && cell[i] == best) start.add(particles[i].pose, weight[i], cos_t[i], sin_t[i]);
    FieldPose centre = start.mean(particles[0].pose);
    for (int iteration = 0; iteration < 3; ++iteration) {
      Window w;
      for (std::size_t i = 0; i < particles.size(); ++i)
        if (!taken[i] && inside(particles[i].pose, centre, p))
          w.add(particles[i].pose, weight[i], cos_t[i], sin_t[i]);
      centre = w.mean(centre);
    }
    // The mode: weight, covariance about its centre, and its particles set aside.
    PoseMode mode;
    mode.pose = centre;
    for (std::size_t i = 0; i < particles.size(); ++i) {
      if (taken[i] || !inside(particles[i].pose, centre, p)) continue;
      taken[i] = 1;
      const double w = weight[i];
      const double e[3] = {particles[i].pose.x_m - centre.x_m, particles[i].pose.y_m - centre.y_m,
                           wrap_difference(particles[i].pose.theta_rad - centre.theta_rad)};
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
