#include "sim/motion_trace.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

namespace capstep::sim {
namespace {

/// The lowest world z of a collision shape at X_world_shape.
double lowest_z(const CollisionShape &c,
                const Eigen::Isometry3d &X_world_shape) {
  const Eigen::Matrix3d &R = X_world_shape.linear();
  const double z0 = X_world_shape.translation().z();
  switch (c.type) {
  case CollisionShape::Type::box:
    return z0 - 0.5 * (std::abs(R(2, 0)) * c.size.x() +
                       std::abs(R(2, 1)) * c.size.y() +
                       std::abs(R(2, 2)) * c.size.z());
  case CollisionShape::Type::sphere:
    return z0 - c.size.x();
  case CollisionShape::Type::capsule:
    return z0 - 0.5 * std::abs(R(2, 2)) * c.size.y() - c.size.x();
  case CollisionShape::Type::cylinder:
    return z0 - 0.5 * std::abs(R(2, 2)) * c.size.y() -
           c.size.x() * std::sqrt(std::max(0.0, 1.0 - R(2, 2) * R(2, 2)));
  }
  return z0;
}

} // namespace

void print_motion_trace(const Simulation &sim, std::size_t keyframe,
                        void *context) {
  const MotionTrace defaults;
  const MotionTrace &t = context != nullptr
                             ? *static_cast<const MotionTrace *>(context)
                             : defaults;
  const auto every = std::max<long>(1, std::lround(t.every_s / sim.step_s()));
  if (std::lround(sim.time_s() / sim.step_s()) % every != 0)
    return;
  const World &w = sim.world();
  const Eigen::Isometry3d X_world_trunk = w.link_pose(0);
  const double tilt =
      std::acos(std::clamp(X_world_trunk.linear()(2, 2), -1.0, 1.0));
  const Eigen::Vector3d head =
      X_world_trunk * Eigen::Vector3d(0, 0, t.head_above_trunk_m);
  const Eigen::Vector3d com = w.com();
  // The CoM ahead of the feet's mean CoM along the trunk's forward axis on the
  // ground.
  Eigen::Vector3d feet = Eigen::Vector3d::Zero();
  for (const int f : w.feet())
    feet += w.body_com(static_cast<std::size_t>(f));
  if (!w.feet().empty())
    feet /= static_cast<double>(w.feet().size());
  Eigen::Vector3d heading = X_world_trunk.linear().col(0);
  heading.z() = 0.0;
  const double com_ahead =
      heading.norm() > 1e-6 ? (com - feet).dot(heading.normalized()) : 0.0;
  std::size_t worst = 0;
  double worst_fraction = 0.0;
  for (std::size_t j = 0; j < sim.joint_count(); ++j) {
    const double f = std::abs(sim.servo_state(j).torque_nm) /
                     sim.servo_params(j).torque_limit_nm;
    if (f > worst_fraction)
      worst_fraction = f, worst = j;
  }
  const ContactSummary &c = w.contacts();
  std::printf("t %6.2f kf %zu tilt %5.1f trunk z %.3f head z %.3f com z %.3f "
              "com-feet along trunk x %+.3f "
              "feet %d other %d Fz %3.0f/%3.0f N  %s %3.0f %%\n",
              sim.time_s(), keyframe, tilt * 180.0 / std::numbers::pi,
              X_world_trunk.translation().z(), head.z(), com.z(), com_ahead,
              c.foot_points, c.other_points, c.force_on_foot[0].z(),
              c.force_on_foot[1].z(), w.robot().joints[worst].name.c_str(),
              100.0 * worst_fraction);
  if (!t.bodies_on_ground)
    return;
  std::printf("    on the ground:");
  for (std::size_t b = 0; b < w.body_count(); ++b) {
    double low = 1e9;
    for (const CollisionShape &shape : w.robot().bodies[b].shapes)
      low = std::min(low, lowest_z(shape, w.link_pose(b) * shape.X_link_shape));
    if (low < t.ground_margin_m)
      std::printf(" %s", w.robot().bodies[b].name.c_str());
  }
  std::printf("\n");
}

} // namespace capstep::sim
