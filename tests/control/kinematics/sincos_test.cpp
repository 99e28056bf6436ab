#include "control/kinematics/sincos.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

namespace capstep::control {
namespace {

TEST(SincosBatch, AgreesWithLibmTo1e15) {
  std::mt19937_64 rng(1);
  std::vector<double> x;
  for (double range : {0.8, 3.5, 10.0, 1e3, 1e5}) {
    std::uniform_real_distribution<double> u(-range, range);
    for (int i = 0; i < 200000; ++i) x.push_back(u(rng));
  }
  // Quadrant boundaries and special points.
  for (int k = -8; k <= 8; ++k) {
    const double b = k * M_PI / 4;
    for (double e : {-1e-12, 0.0, 1e-12}) x.push_back(b + e);
  }
  x.push_back(0.0);
  x.push_back(-0.0);
  std::vector<double> s(x.size()), c(x.size());
  sincos_batch(x.data(), s.data(), c.data(), x.size());
  double worst = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    worst = std::max(worst, std::abs(s[i] - std::sin(x[i])));
    worst = std::max(worst, std::abs(c[i] - std::cos(x[i])));
  }
  EXPECT_LT(worst, 1e-15);
}

}  // namespace
}  // namespace capstep::control
