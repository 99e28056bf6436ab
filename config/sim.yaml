# capstep simulator settings (sim/sim_config.hpp). Every key is optional and validated: unknown
# keys, wrong types and out-of-range values are errors naming this file, the line and the key.
# The choices and their measured costs are in docs/simulation.md.

physics:
  step_s: 0.001            # physics step; the control period must be a whole number of steps
  solver: quickstep        # quickstep | dworldstep (exact, ~4-8x slower, no reordering noise)
  iterations: 16           # QuickStep iterations (with constraint_order fixed; docs)
  sor: 1.0                 # QuickStep over-relaxation (1.3 lets yaw creep more, docs)
  gravity_m_s2: 9.81
  erp: 0.2
  cfm: 1.0e-10
  actuation: explicit_torque  # explicit_torque | implicit_motor (see docs/simulation.md)
  constraint_order: fixed  # fixed (natural row order: 5x less foot creep) | random (ODE default)

contact:                   # soft contacts: ERP/CFM from a spring and damper per contact point
  surface_layer_m: 0.001
  max_correcting_vel_m_s: 1.0
  stiffness_n_m: 1.0e5
  damping_n_s_m: 300.0
  friction_mu: 1.0
  max_per_geom: 4          # a box on a plane gives at most 4 points
  feet_collide: true       # the feet collide with each other (the only self-collision modelled)

servo:                     # Dynamixel MX(2.0) in position mode
  position_p_gain: 850     # control-table units (addr 84), KpP = P/128
  position_i_gain: 0       # addr 82, KpI = I/65536
  position_d_gain: 0       # addr 80, KpD = D/16
  model_gains:             # per servo model (config/robot.yaml names); beats the default above
    # 13.5 kg on MX-106 legs: at P = 850 the ankles' stiffness (2 x 41 N*m/rad) barely exceeds
    # the robot's gravity stiffness m*g*h (~80 N*m/rad) and it falls (docs/simulation.md).
    MX-106-2.0: {p: 6000, i: 0, d: 0}
    # The knees' XM540-W270 (same Position P Gain item, KpP = P/128): the MX-106's P, so the
    # knee stiffness scales with the stall torque as the loop's compliance stage assumes.
    XM540-W270: {p: 6000, i: 0, d: 0}
  joint_gains: {}          # per joint name: {p: .., i: .., d: ..}; beats model_gains
  pwm_limit: 885           # addr 36, 885 = 100 %
  reflected_inertia: true  # motor rotor inertia x gear ratio^2 on each driven link (docs)
  velocity_limit_rpm: 0    # addr 44 in rpm; 0: only the no-load speed limits
  backlash_deg: 0.0        # total gear play (0: none)
  command_delay_cycles: 0  # 1: each command takes effect one control period later
  ambient_temperature_c: 25.0
  thermal_resistance_k_w: 4.0
  thermal_time_constant_s: 300.0
  temperature_limit_c: 80.0  # addr 31: above it the servo shuts down (overheating, bit 2)
  supply_resistance_ohm: 0.05

imu:                       # Xsens MTi-600 class IMU on CAN
  rate_hz: 400
  gyro_noise_density_rad_s_rthz: 1.2e-4   # 0.007 deg/s/sqrt(Hz)
  gyro_bias_rad_s: [0.0, 0.0, 0.0]
  gyro_range_rad_s: 34.9                  # 2000 deg/s
  acc_noise_density_m_s2_rthz: 6.0e-4     # 60 ug/sqrt(Hz)
  acc_bias_m_s2: [0.0, 0.0, 0.0]
  acc_range_m_s2: 100.0
  quantize: true           # CAN resolutions: 2^-9 rad/s, 2^-8 m/s^2, 2^-10 a.u.

magnetometer:
  north_heading_deg: 0.0   # magnetic north, from world +x counter-clockwise
  inclination_deg: 66.0    # dip below the horizon (central Europe)
  strength_au: 1.0
  noise_std_au: 0.002

fall:
  tilt_threshold_deg: 45.0
  non_foot_contact_is_fall: true
  # The trunk below this fraction of its standing height is a fall (a collapse, or a robot whose
  # feet have no collision shapes sinking through the floor); 0: off.
  min_height_fraction: 0.5

noise: true
seed: 1
