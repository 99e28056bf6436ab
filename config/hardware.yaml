# capstep hardware description for `capstep run --hw real --hardware config/hardware.yaml`: where
# the devices are and what start-up checks before it enables torque. Every key is validated at load
# time (tools/process/hardware_config.cpp): unknown, duplicate or missing keys are errors naming
# this file, the line and the key. Joints are named as in config/robot.yaml (which also gives each
# joint's servo IDs, directions and zero offsets); every joint of the model is on exactly one bus.

# Servo buses: one USB-RS485 adapter (U2D2 / FTDI) each. `baud` is the rate the servos are set to
# (addr 8; start-up does not change it). The loop reads all buses at once (drivers/robot_hardware),
# so the busiest bus sets the cycle: see config/robot.yaml for the rate a bus of n servos sustains.
servo_buses:
  - name: left_leg
    device: /dev/ttyUSB0
    baud: 4000000
    joints: [left_hip_yaw, left_hip_roll, left_hip_pitch, left_knee, left_ankle_pitch,
             left_ankle_roll]
  - name: right_leg
    device: /dev/ttyUSB1
    baud: 4000000
    joints: [right_hip_yaw, right_hip_roll, right_hip_pitch, right_knee, right_ankle_pitch,
             right_ankle_roll]
  - name: upper_body
    device: /dev/ttyUSB2
    baud: 4000000
    joints: [left_shoulder_pitch, left_shoulder_roll, left_elbow, right_shoulder_pitch,
             right_shoulder_roll, right_elbow, neck_yaw, head_pitch]

# The Xsens IMU + compass on SocketCAN. `interface` is the CAN interface (bring it up with
# `sudo ip link set can0 up type can bitrate 1000000`). Test/emulation hook: instead of
# `interface`, `unix_socket: PATH` connects to a SOCK_SEQPACKET unix socket that carries one
# struct can_frame per record (`capstep emulate-devices` serves one). message_ids are the
# device's CAN IDs (Xbus-configurable; these are the defaults, protocols.md section 3); any of
# error, warning, sample_time, group_counter, utc, status_word, quaternion, euler, delta_v,
# rate_of_turn, delta_q, acceleration, free_acceleration, magnetic_field, temperature,
# rate_of_turn_hr, acceleration_hr may be given.
imu:
  interface: can0
  message_ids:
    sample_time: 0x005
    status_word: 0x011
    quaternion: 0x021
    rate_of_turn: 0x032
    acceleration: 0x034
    magnetic_field: 0x041
    temperature: 0x051

# The servo supply (the battery). nominal_v must equal supply_voltage_v of config/robot.yaml (the
# servo ratings assume it); start-up refuses to enable torque when any servo reads below
# minimum_v (a 3S LiPo is empty at 3.5 V per cell: 10.5 V) or when any servo is hotter than
# temperature_limit_c (the servos drop their torque at 80 C, addr 31).
supply:
  nominal_v: 12.0
  minimum_v: 10.5
temperature_limit_c: 70.0

# Control-table items start-up writes to every servo before torque is enabled (only where the
# servo holds another value; EEPROM items need torque off). The Operating Mode follows the
# actuation config (position_substitution: position mode 3; goal_current: current-based position
# 5) and the Position P Gain is the actuation config's position_p_gain, scaled by the loop.
#   return_delay_us      Return Delay Time (addr 9, 2 us units): 0 for the loop's timing
#   status_return_level  addr 68: 1 = answer reads and pings only (the loop never waits for a
#                        write's status), 2 = answer everything
#   position_i_gain, position_d_gain  addr 82 and 80
servo_setup:
  return_delay_us: 0
  status_return_level: 1
  position_i_gain: 0
  position_d_gain: 0
  probe_timeout_ms: 50          # per ping / read / write of the start-up checks

# Start-up stands the robot up from wherever it lies and shutdown sits it down before torque
# goes off: one move for all joints at once (they arrive together), no joint faster or
# accelerating harder than these bounds (control/motion/pose_ramp.hpp).
motion:
  max_joint_velocity_rad_s: 0.6
  max_joint_acceleration_rad_s2: 2.0

# Shutdown (SIGINT/SIGTERM; a second signal disables torque at once): the step is finished, the
# robot stands for stand_s, then moves to this crouch (degrees, URDF joint convention; joints not
# listed go to their standing pose) and only then is torque disabled. Trunk upright: hip and
# ankle pitch each -knee/2.
shutdown:
  stand_s: 1.0
  crouch_pose_deg:
    left_hip_pitch: -40.0
    left_knee: 80.0
    left_ankle_pitch: -40.0
    right_hip_pitch: -40.0
    right_knee: 80.0
    right_ankle_pitch: -40.0
