# Sit down: from standing into a crouch with the trunk 10 deg forward over the feet (the posture to wait
# in, or to switch the torque off in). stand_up.yaml brings the robot back. Format: docs/motions.md.
description: crouch with the trunk 10 deg forward, arms forward to keep the CoM over the feet
bounds:
  all: {velocity_rad_s: 1.5, acceleration_rad_s2: 6.0}
keyframes:
  - duration_s: 1.5
    hold_s: 0.5
    joints_deg:
      left_hip_pitch: -70
      left_knee: 110
      left_ankle_pitch: -50
      right_hip_pitch: -70
      right_knee: 110
      right_ankle_pitch: -50
      left_shoulder_pitch: -40
      right_shoulder_pitch: -40
