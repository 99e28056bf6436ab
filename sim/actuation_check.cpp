#include "sim/actuation_check.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace capstep::sim {

void check_actuation_gains(const control::RobotModel& model,
                           const control::ActuationConfig& actuation, const Simulation& simulation) {
  for (std::size_t j = 0; j < model.dof(); ++j) {
    const control::JointActuation& a = actuation.joints[j];
    const bool uses_gain = (a.feed_forward && actuation.gravity_scale > 0.0) ||
                           *std::min_element(a.stiffness.begin(), a.stiffness.end()) < 1.0;
    if (!uses_gain) continue;
    const double sim_p = simulation.servo_params(j).kp_pwm_per_tick * 128.0;
    if (std::abs(sim_p - a.position_p_gain) > 0.5) {
      std::ostringstream s;
      s << "joint '" << model.joint(j).name << "': the actuation config's position_p_gain "
        << a.position_p_gain << " differs from the simulated servo's P gain " << sim_p
        << " (sim config servo.model_gains / joint_gains); make them equal, or the feed-forward "
           "offsets produce the wrong torque";
      throw std::invalid_argument(s.str());
    }
  }
}

}  // namespace capstep::sim
