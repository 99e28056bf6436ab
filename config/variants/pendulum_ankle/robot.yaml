# VARIANT (not shipped): the pendulum robot of docs/capture_steps.md "Whole-step fits, a
# corrected estimate and the pivot": two MX-106 per hip roll at 14.8 V, the lip sway, 20 %
# double support, a limp stance ankle roll that stiffens over its own sole
# (stance_stiff_within_m 0.04), the gravity feed-forward in the pendulum's frame, the shipped
# estimator. identify fits C = +7.1 1/s^2 about p = -0.063 m (R^2 0.96); one push run (seed 1):
# falls 249 / 181 / 159 / 146 of 400.
#   capstep push --pushes 400 --runs 1 --jobs 2 --robot-config config/variants/pendulum_ankle/robot.yaml \
#     --config config/variants/pendulum_ankle/balance.yaml \
#     --actuation-config config/variants/pendulum_ankle/actuation.yaml
# Differences from the shipped file are marked VARIANT.
servo_rate_hz: 1000
supply_voltage_v: 14.8  # VARIANT: 4S LiPo

# Per joint, in the robot model's joint order (the order of SensorFrame/ActuatorCommand arrays):
# the servo model and, per servo, its bus ID, direction (+1: servo angle increases with the URDF
# joint angle, -1: mounted mirrored) and zero offset (servo angle at URDF zero, degrees).
# Two servos on one joint are mechanically in parallel (MX-106 dual mode).
joints:
  - {name: left_hip_yaw,        model: MX-106-2.0, servos: [{id: 1, direction: 1, zero_offset_deg: 0.0}]}
  # VARIANT: a second MX-106 on each hip roll (dual mode, as the hip pitch; knees as shipped)
  - {name: left_hip_roll,       model: MX-106-2.0, servos: [{id: 2, direction: 1, zero_offset_deg: 0.0},
                                                            {id: 22, direction: -1, zero_offset_deg: 0.0}]}
  - {name: left_hip_pitch,      model: MX-106-2.0, servos: [{id: 3, direction: 1, zero_offset_deg: 0.0},
                                                            {id: 23, direction: -1, zero_offset_deg: 0.0}]}
  - {name: left_knee,           model: XM540-W270, servos: [{id: 4, direction: 1, zero_offset_deg: 0.0},
                                                            {id: 24, direction: -1, zero_offset_deg: 0.0}]}
  - {name: left_ankle_pitch,    model: MX-106-2.0, servos: [{id: 5, direction: 1, zero_offset_deg: 0.0}]}
  - {name: left_ankle_roll,     model: MX-106-2.0, servos: [{id: 6, direction: 1, zero_offset_deg: 0.0}]}
  - {name: right_hip_yaw,       model: MX-106-2.0, servos: [{id: 7, direction: 1, zero_offset_deg: 0.0}]}
  - {name: right_hip_roll,      model: MX-106-2.0, servos: [{id: 8, direction: 1, zero_offset_deg: 0.0},
                                                            {id: 28, direction: -1, zero_offset_deg: 0.0}]}
  - {name: right_hip_pitch,     model: MX-106-2.0, servos: [{id: 9, direction: -1, zero_offset_deg: 0.0},
                                                            {id: 29, direction: 1, zero_offset_deg: 0.0}]}
  - {name: right_knee,          model: XM540-W270, servos: [{id: 10, direction: -1, zero_offset_deg: 0.0},
                                                            {id: 30, direction: 1, zero_offset_deg: 0.0}]}
  - {name: right_ankle_pitch,   model: MX-106-2.0, servos: [{id: 11, direction: -1, zero_offset_deg: 0.0}]}
  - {name: right_ankle_roll,    model: MX-106-2.0, servos: [{id: 12, direction: 1, zero_offset_deg: 0.0}]}
  - {name: left_shoulder_pitch, model: MX-64-2.0,  servos: [{id: 13, direction: 1, zero_offset_deg: 0.0}]}
  - {name: left_shoulder_roll,  model: MX-64-2.0,  servos: [{id: 14, direction: 1, zero_offset_deg: 0.0}]}
  - {name: left_elbow,          model: MX-64-2.0,  servos: [{id: 15, direction: 1, zero_offset_deg: 0.0}]}
  - {name: right_shoulder_pitch, model: MX-64-2.0, servos: [{id: 16, direction: -1, zero_offset_deg: 0.0}]}
  - {name: right_shoulder_roll, model: MX-64-2.0,  servos: [{id: 17, direction: 1, zero_offset_deg: 0.0}]}
  - {name: right_elbow,         model: MX-64-2.0,  servos: [{id: 18, direction: -1, zero_offset_deg: 0.0}]}
  - {name: neck_yaw,            model: MX-64-2.0,  servos: [{id: 19, direction: 1, zero_offset_deg: 0.0}]}
  - {name: head_pitch,          model: MX-64-2.0,  servos: [{id: 20, direction: 1, zero_offset_deg: 0.0}]}

# Standing pose with bent knees (degrees, URDF joint convention; joints not listed stand at 0).
# Knees 40 deg, hips and ankles -20 deg keep the trunk upright with the hip ~36 mm lower than
# straight legs, away from the knee singularity, so the leg IK always has room to move.
standing_pose_deg:
  left_hip_pitch: -20.0
  left_knee: 40.0
  left_ankle_pitch: -20.0
  right_hip_pitch: -20.0
  right_knee: 40.0
  right_ankle_pitch: -20.0
  left_shoulder_roll: 8.0
  right_shoulder_roll: -8.0
  left_elbow: -20.0
  right_elbow: -20.0

# The IMU (gyro + accelerometer) and compass. `link` is the URDF frame the board is screwed to;
# `rpy_deg` rotates that frame into the sensor's own axes (R_link_sensor, fixed-axis roll-pitch-yaw),
# for a board mounted turned or upside down.
imu:
  link: imu_link
  rpy_deg: [0.0, 0.0, 0.0]
compass:
  link: imu_link
  rpy_deg: [0.0, 0.0, 0.0]
  declination_deg: 3.0           # local magnetic declination, east positive (true = magnetic + decl.)
  hard_iron: [0.0, 0.0, 0.0]     # offset subtracted from the raw reading (sensor units)

# The URDF links of the sole frames, one per foot: on the sole plate under the ankle axes, z normal
# to the sole, x forward (massless links on fixed joints in models/teensize.urdf). Each leg is the
# chain of six revolute joints from the trunk to its sole.
soles:
  left: left_sole
  right: right_sole

# Attitude and heading estimator (control/estimation): Mahony complementary filter on SO(3).
estimator:
  kp_acc: 1.0                   # accelerometer correction gain (1/s): tilt time constant ~1 s
  ki_acc: 0.1                   # gyro-bias integral gain from the tilt error (1/s^2)
  kp_acc_stepping: 0.1          # the same while stepping (1/s), as shipped
  ki_acc_stepping: 0.0
  acc_gate_m_s2: 1.5            # skip the correction when | |acc| - g | exceeds this (impacts)
  kp_mag: 0.5                   # heading correction gain (1/s)
  ki_mag: 0.05                  # gyro-bias (yaw axis) integral gain from the heading error
  mag_gate: 0.5                 # skip heading correction when |m| is off its mean by this fraction
  bias_limit_rad_s: 0.1         # clamp on the estimated gyro bias

# Kinematics stage.
kinematics:
  support_hysteresis_m: 0.005   # the other foot must be this much lower to become the support
  # First-order low-pass on the CoM velocity (delay ~tau at low frequencies). The servos shake the
  # trunk at tens of Hz while stepping, and the gyro term puts that into the CoM velocity (+-0.3 m/s
  # against a true +-0.15 m/s); 40 ms keeps the step-size controllers stepping (docs/capture_steps.md).
  com_vel_filter_tau_s: 0.04

# Servo temperature guard (control/cycle/robot_cycle.cpp; optional, these are the defaults).
# A Dynamixel past its limit (80 C, addr 31) drops its torque and the robot falls. Stepping, the
# loaded hip roll servos heat ~0.35 C/s (simulated: 80 C after 162 s). At stop_walking_c the robot
# finishes its step and stands where its feet are; at resume_walking_c it walks on.
thermal:
  stop_walking_c: 75.0
  resume_walking_c: 65.0
