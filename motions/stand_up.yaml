# Stand up: from any posture with the feet on the ground (a crouch, the end of a get-up or of
# sit_down) to the standing pose of config/robot.yaml. Format: docs/motions.md.
description: to the standing pose, knees first slowly (they carry the weight)
bounds:
  all: {velocity_rad_s: 1.5, acceleration_rad_s2: 6.0}
keyframes:
  # Into the crouch of sit_down with the trunk 10 deg forward and the arms ahead, so the CoM stays
  # ahead of the heels while the knees straighten (from a crouch that is a small move; from
  # standing the robot first goes down).
  - duration_s: 1.5
    hold_s: 0.3
    joints_deg: {left_hip_pitch: -75, right_hip_pitch: -75, left_knee: 110, right_knee: 110,
                 left_ankle_pitch: -45,
                 right_ankle_pitch: -45, left_shoulder_pitch: -50, right_shoulder_pitch: -50}
  - duration_s: 1.5
    stiffness: 1.0
    hold_s: 0.3
    joints_deg:
      left_hip_yaw: 0
      left_hip_roll: 0
      left_hip_pitch: -20
      left_knee: 40
      left_ankle_pitch: -20
      left_ankle_roll: 0
      right_hip_yaw: 0
      right_hip_roll: 0
      right_hip_pitch: -20
      right_knee: 40
      right_ankle_pitch: -20
      right_ankle_roll: 0
      left_shoulder_pitch: 0
      left_shoulder_roll: 8
      left_elbow: -20
      right_shoulder_pitch: 0
      right_shoulder_roll: -8
      right_elbow: -20
      neck_yaw: 0
      head_pitch: 0
