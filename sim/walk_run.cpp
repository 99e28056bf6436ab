#include "sim/walk_run.hpp"

#include <algorithm>
#include <cmath>

#include "sim/lockstep_rig.hpp"

namespace capstep::sim {
namespace {

double yaw_of(const Eigen::Isometry3d& X) {
  const Eigen::Matrix3d& R = X.linear();
  return std::atan2(R(1, 0), R(0, 0));
}

double wrap(double a) { return std::remainder(a, 2.0 * M_PI); }

// Sums planar displacements in the heading frame of their midpoints.
struct HeadingIntegral {
  double x = 0.0, y = 0.0, yaw = 0.0;
  void add(double dx_world, double dy_world, double yaw_mid, double dyaw) {
    const double c = std::cos(yaw_mid), s = std::sin(yaw_mid);
    x += c * dx_world + s * dy_world;
    y += -s * dx_world + c * dy_world;
    yaw += dyaw;
  }
};

}  // namespace

void write_walk_trace_header(std::FILE* trace) {
  std::fprintf(trace,
               "t,support_sign,phase,y,ydot,T,step_size,F_model,correction,apex_error,case,true_y,"
               "true_ydot,trunk_x,trunk_y,trunk_yaw,odom_x,odom_y,odom_yaw\n");
}

WalkOutcome walk_in_sim(const control::RobotModel& model, const control::BalanceConfig& balance,
                        const control::ActuationConfig& actuation, const SimConfig& sim_config,
                        std::uint64_t seed, const WalkSpec& spec) {
  LockstepRig rig(model, balance, actuation, sim_config, seed);
  WalkOutcome r;
  r.joint_hottest_c.assign(model.dof(), 0.0);
  const long stand = rig.periods(spec.stand_s), total = rig.periods(spec.duration_s);
  const long measure_from = rig.periods(spec.measure_from_s);
  const long sample = std::max(1L, rig.periods(0.01));
  for (long i = 0; i < stand; ++i) rig.step();
  rig.cycle().set_walking(true);
  rig.cycle().balance().set_walk_velocity(spec.velocity);
  bool held = false;
  HeadingIntegral truth, odom;
  Eigen::Isometry3d last = rig.simulation().ground_truth().X_world_trunk;
  control::Pose2d odom_from{};
  for (long i = 0; i < total; ++i) {
    const control::CycleRecord& rec = rig.sense();
    if (spec.trace) {
      const LateralState t = rig.true_lateral_state();
      const Eigen::Isometry3d& X = rig.simulation().ground_truth().X_world_trunk;
      const control::Pose2d& o = rig.cycle().balance().gait().odometry();
      std::fprintf(spec.trace,
                   "%.4f,%d,%.4f,%.5f,%.5f,%.4f,%.4f,%.4f,%.5f,%.5f,%d,%.5f,%.5f,%.5f,%.5f,%.5f,"
                   "%.5f,%.5f,%.5f\n",
                   rec.t_s, rec.support_sign, double{rec.phase}, double{rec.y_m},
                   double{rec.ydot_m_s}, double{rec.T_s}, double{rec.step_size_m},
                   double{rec.F_model_m}, double{rec.correction_m}, double{rec.apex_error_m},
                   static_cast<int>(rec.controller_case), t.y_m, t.ydot_m_s, X.translation().x(),
                   X.translation().y(), yaw_of(X), o.x, o.y, o.yaw);
    }
    rig.actuate();
    r.steps = std::max<std::uint64_t>(r.steps, rec.steps);
    const bool hold = (rec.flags & control::kCycleThermalHold) != 0;
    if (hold && !held) ++r.thermal_stops;
    held = hold;
    const SensorFrame& f = rig.frame();
    for (std::size_t j = 0; j < model.dof(); ++j) {
      r.joint_hottest_c[j] = std::max(r.joint_hottest_c[j], f.temperature_c[j]);
      if (f.temperature_c[j] > r.hottest_c) {
        r.hottest_c = f.temperature_c[j];
        r.hottest_joint = j;
      }
      if (std::abs(f.current_a[j]) > r.max_current_a) {
        r.max_current_a = std::abs(f.current_a[j]);
        r.max_current_joint = j;
      }
    }
    if (rig.fell()) {
      r.fell = true;
      r.fell_after_s = static_cast<double>(i + 1) * rig.period_s();
      break;
    }
    if (i == measure_from) {
      last = rig.simulation().ground_truth().X_world_trunk;
      odom_from = rig.cycle().balance().gait().odometry();
    }
    if (i > measure_from) {
      // The odometry changes at exchanges: its increments in their own heading, as the truth's.
      const control::Pose2d& o = rig.cycle().balance().gait().odometry();
      if (o.x != odom_from.x || o.y != odom_from.y || o.yaw != odom_from.yaw) {
        const double dyaw = wrap(o.yaw - odom_from.yaw);
        odom.add(o.x - odom_from.x, o.y - odom_from.y, odom_from.yaw + 0.5 * dyaw, dyaw);
        odom_from = o;
      }
    }
    if (i > measure_from && (i - measure_from) % sample == 0) {
      const Eigen::Isometry3d now = rig.simulation().ground_truth().X_world_trunk;
      const double y0 = yaw_of(last), dyaw = wrap(yaw_of(now) - y0);
      truth.add(now.translation().x() - last.translation().x(),
                now.translation().y() - last.translation().y(), y0 + 0.5 * dyaw, dyaw);
      last = now;
      r.measured_s = static_cast<double>(i - measure_from) * rig.period_s();
    }
  }
  if (r.measured_s > 0.0) {
    r.walked = {truth.x / r.measured_s, truth.y / r.measured_s, truth.yaw / r.measured_s};
    r.odometry = {odom.x / r.measured_s, odom.y / r.measured_s, odom.yaw / r.measured_s};
  }
  return r;
}

}  // namespace capstep::sim
