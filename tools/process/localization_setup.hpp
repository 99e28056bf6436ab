#pragma once
/// The start-up of the robot process's localization, the same for `capstep run --hw sim`, `hil`
/// and `real`: the field, the filter's parameters and how it runs in the process are loaded and
/// checked before the loop starts; on the embedded simulation the field is placed in the world so
/// the robot stands at the configured start pose and its compass agrees with the calibrated field
/// heading (sim/field/field_placement.hpp), and the simulated camera is set up. Configure time
/// only (allocates, throws std::runtime_error naming the file, key and fix).
#include <memory>
#include <string>

#include "control/localization/localization_run_config.hpp"
#include "control/localization/particle_filter.hpp"
#include "control/model/robot_model.hpp"
#include "sim/field/perception_config.hpp"
#include "tools/process/localization_thread.hpp"
#include "tools/process/robot_process.hpp"

namespace capstep::sim {
class Simulation;
}

namespace capstep::tools {

struct LocalizationFiles {
  std::string field;         ///< config/field.yaml
  std::string localization;  ///< config/localization.yaml
  std::string run;           ///< config/localization_run.yaml
  std::string perception;    ///< config/perception.yaml (simulation)
};

class LocalizationSetup {
 public:
  /// Loads the files (the perception only with `simulation`).
  LocalizationSetup(const LocalizationFiles& files, bool simulation);

  const control::LocalizationRunConfig& run() const noexcept { return run_; }
  const control::LocalizationModel& model() const noexcept { return *model_; }
  /// The simulated magnetic north (rad from world +x) that makes the estimator's heading agree
  /// with the field's calibrated heading for a robot standing up facing the world's +x axis at
  /// the start pose: set before the simulation is built.
  double simulated_north_rad(const control::RobotModel& robot) const noexcept;
  /// Places the field from where the simulated robot stands after its reset and turns on the
  /// simulated camera.
  void place_in(const sim::Simulation& simulation);
  /// Points the process options at this set-up (which must outlive the run).
  void apply(RobotProcessOptions& o) const;

 private:
  std::unique_ptr<control::FieldModel> field_;
  std::unique_ptr<control::LocalizationModel> model_;
  control::LocalizationRunConfig run_;
  sim::PerceptionConfig perception_;
  SimulatedCamera camera_;
  bool has_camera_ = false;
};

/// Whether the localization runs: --localize / --no-localize, else the run config's default for
/// the hardware (in_simulation for sim, on_robot for hil and real).
bool localization_wanted(const control::LocalizationRunConfig& run, bool simulation, bool force_on,
                         bool force_off) noexcept;

}  // namespace capstep::tools
