#include "tools/process/localization_setup.hpp"

#include <cmath>

#include "control/localization/localization_config.hpp"
#include "control/world/field_loader.hpp"
#include "sim/field/field_placement.hpp"
#include "sim/simulation.hpp"

namespace capstep::tools {

LocalizationSetup::LocalizationSetup(const LocalizationFiles& files, bool simulation)
    : field_(std::make_unique<control::FieldModel>(control::load_field_model(files.field))),
      model_(std::make_unique<control::LocalizationModel>(control::LocalizationModel{
          *field_, control::load_localization_config(files.localization)})),
      run_(control::load_localization_run_config(files.run)) {
  if (simulation) perception_ = sim::load_perception_config(files.perception);
}

double LocalizationSetup::simulated_north_rad(const control::RobotModel& robot) const noexcept {
  const sim::FieldPlacement nominal = sim::place_field({0.0, 0.0, 0.0}, run_.start_pose);
  return sim::magnetic_north_for(nominal, model_->config.compass,
                                 robot.config().estimator.declination_rad);
}

void LocalizationSetup::place_in(const sim::Simulation& simulation) {
  const Eigen::Isometry3d X = simulation.world().link_pose(0);
  const control::FieldPose robot{X.translation().x(), X.translation().y(),
                                 std::atan2(X.linear()(1, 0), X.linear()(0, 0))};
  camera_.perception = &perception_;
  camera_.placement = sim::place_field(robot, run_.start_pose);
  has_camera_ = true;
}

void LocalizationSetup::apply(RobotProcessOptions& o) const {
  o.localization = model_.get();
  o.localization_run = run_;
  o.camera = has_camera_ ? &camera_ : nullptr;
}

bool localization_wanted(const control::LocalizationRunConfig& run, bool simulation, bool force_on,
                         bool force_off) noexcept {
  if (force_on) return true;
  if (force_off) return false;
  return simulation ? run.in_simulation : run.on_robot;
}

}  // namespace capstep::tools
