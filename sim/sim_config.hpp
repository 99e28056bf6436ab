#pragma once
/// Simulator settings (config/sim.yaml): physics and contacts, servo model, IMU and compass,
/// fall detection, noise and seed. Loaded and validated once; every field has the default that
/// docs/simulation.md justifies with measurements.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace capstep::sim {

enum class Solver { quickstep, dworldstep };
/// How servo torque enters ODE: an implicit velocity motor (dParamVel/dParamFMax/dParamCFM, the
/// back-EMF damping solved implicitly) or an explicit clamped torque (dJointAddHingeTorque).
enum class Actuation { implicit_motor, explicit_torque };
/// QuickStep's row order: ODE's random reshuffle every 8 iterations, or the natural order kept
/// (sim/ode_random.hpp; docs/simulation.md compares them).
enum class ConstraintOrder { random, fixed };

struct PhysicsConfig {
  double step_s = 0.001;
  Solver solver = Solver::quickstep;
  int iterations = 20;  ///< QuickStep iterations
  double sor = 1.3;     ///< QuickStep over-relaxation
  double gravity_m_s2 = 9.81;
  double erp = 0.2;
  double cfm = 1e-10;
  Actuation actuation = Actuation::explicit_torque;
  ConstraintOrder constraint_order = ConstraintOrder::random;
};

/// Soft contacts for a legged robot: soft ERP/CFM from a contact spring and damper per point,
/// erp = h*kp/(h*kp + kd), cfm = 1/(h*kp + kd).
struct ContactConfig {
  double surface_layer_m = 0.001;
  double max_correcting_vel_m_s = 1.0;
  double stiffness_n_m = 1e5;
  double damping_n_s_m = 300.0;
  double friction_mu = 1.0;
  int max_per_geom = 4;
  /// The feet collide with each other (the one self-collision that matters when stepping in
  /// place: without it a swing foot can land inside the support foot).
  bool feet_collide = true;
};

/// Position-mode PID gains in Dynamixel control-table units (addresses 84/82/80).
struct PidGainsTicks {
  int p = 850;
  int i = 0;
  int d = 0;
};

struct ServoConfig {
  PidGainsTicks gains;  ///< default for every joint
  /// Per-servo-model gains, by model name as in config/robot.yaml ("MX-106-2.0"); override
  /// `gains` for joints driven by that model.
  std::vector<std::pair<std::string, PidGainsTicks>> model_gains;
  /// Per-joint overrides, by joint name (resolved to indices when the simulation is built).
  std::vector<std::pair<std::string, PidGainsTicks>> joint_gains;
  int pwm_limit = 885;                ///< addr 36, 885 = 100 %
  double velocity_limit_rad_s = 0.0;  ///< 0: only the no-load speed limits
  double backlash_rad = 0.0;          ///< total gear play (0: none)
  int command_delay_cycles = 0;       ///< 0 or 1 control periods
  double ambient_temperature_c = 25.0;
  double thermal_resistance_k_w = 4.0;  ///< winding to ambient
  double thermal_time_constant_s = 300.0;
  double temperature_limit_c = 80.0;    ///< addr 31: above it the servo shuts down
  double supply_resistance_ohm = 0.05;  ///< shared supply: voltage sags with total current
  /// Add each servo's reflected rotor inertia (ServoSpec::reflected_inertia_kg_m2) to the link it
  /// drives; false: the links' own inertia only (the swing foot then flaps, docs/simulation.md).
  bool reflected_inertia = true;
};

struct ImuConfig {
  double rate_hz = 400.0;
  double gyro_noise_density_rad_s_rthz = 1.2e-4;
  std::array<double, 3> gyro_bias_rad_s{};
  double gyro_range_rad_s = 34.9;
  double acc_noise_density_m_s2_rthz = 6.0e-4;
  std::array<double, 3> acc_bias_m_s2{};
  double acc_range_m_s2 = 100.0;
  bool quantize = true;  ///< round to the CAN resolutions (2^-9 rad/s, 2^-8 m/s^2, 2^-10 a.u.)
};

/// Earth field as seen in the world frame: magnetic north at `north_heading_rad` from world +x
/// (counter-clockwise about +z), dipping `inclination_rad` below the horizon.
struct MagnetometerConfig {
  double north_heading_rad = 0.0;
  double inclination_rad = 1.152;  ///< 66 deg, central Europe
  double strength_au = 1.0;
  double noise_std_au = 0.002;
};

struct FallConfig {
  double tilt_threshold_rad = 0.785;  ///< 45 deg between trunk z and world z
  bool non_foot_contact_is_fall = true;
  /// The trunk below this fraction of its standing height is a fall (0: off).
  double min_height_fraction = 0.5;
};

struct SimConfig {
  PhysicsConfig physics;
  ContactConfig contact;
  ServoConfig servo;
  ImuConfig imu;
  MagnetometerConfig magnetometer;
  FallConfig fall;
  bool noise = true;  ///< master switch for sensor noise (bias stays)
  std::uint64_t seed = 1;

  /// Throws std::invalid_argument naming the field and the allowed range.
  void validate() const;
};

/// Loads and validates a YAML file. Unknown keys, wrong types and out-of-range values are errors
/// naming the file, line and field and what to write instead. Missing keys keep their defaults.
SimConfig load_sim_config(const std::string& path);
/// The same from YAML text (`source_name` appears in error messages).
SimConfig parse_sim_config(const std::string& yaml_text, const std::string& source_name);

const char* to_string(Solver s) noexcept;
const char* to_string(Actuation a) noexcept;
const char* to_string(ConstraintOrder o) noexcept;

}  // namespace capstep::sim
