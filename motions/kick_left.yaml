# Kick with the left foot: roll the trunk over the right foot with both feet down, lift the
# left foot, swing it forward fast, back, down, weight back to the middle. Format: docs/motions.md.
description: left-foot kick from the standing pose
bounds:
  all: {velocity_rad_s: 2.0, acceleration_rad_s2: 10.0}
  joints:
    left_hip_pitch: {velocity_rad_s: 4.5, acceleration_rad_s2: 60.0}
    left_knee: {velocity_rad_s: 3.1, acceleration_rad_s2: 60.0}  # XM540-W270: 3.14 rad/s no-load
    left_ankle_pitch: {velocity_rad_s: 4.5, acceleration_rad_s2: 60.0}
keyframes:
  # Roll the trunk 20 deg over the right leg with both feet down: the right knee bends, the left
  # leg straightens and pushes that side of the pelvis up (the right hip roll alone cannot: with
  # the trunk upright the upper body and a lifted leg hang ~11 N m on it, one MX-106 gives 8.4),
  # both legs tilt 4 deg to bring the CoM over the right foot; soles flat: hip + ankle roll = 20.
  - duration_s: 1.5
    hold_s: 0.3
    joints_deg: {right_hip_roll: -16, right_ankle_roll: -4, left_hip_roll: -16, left_ankle_roll: -4,
                 right_hip_pitch: -27, right_knee: 55, right_ankle_pitch: -28,
                 left_hip_pitch: -12, left_knee: 25, left_ankle_pitch: -13,
                 right_shoulder_roll: -60}
  # Lift the left foot.
  - duration_s: 0.8
    hold_s: 0.3
    joints_deg: {left_hip_pitch: -45, left_knee: 80, left_ankle_pitch: -35}
  # Wind up, then kick. The knee swings at up to 3.1 rad/s (two XM540-W270: 3.14 rad/s no-load);
  # at that speed the longer swing to hip -65, knee 30 tipped the robot forward on the way back,
  # the swing to hip -45, knee 40 does not.
  - duration_s: 0.3
    joints_deg: {left_hip_pitch: -30, left_knee: 90, left_ankle_pitch: -30}
  - fastest: true
    joints_deg: {left_hip_pitch: -45, left_knee: 40, left_ankle_pitch: -10}
  - duration_s: 0.5
    hold_s: 0.2
    joints_deg: {left_hip_pitch: -45, left_knee: 80, left_ankle_pitch: -35}
  # Foot down where the rolled stance has it, then both legs, the rolls and the arm back to the
  # standing pose: the weight back to the middle.
  - duration_s: 0.6
    hold_s: 0.2
    joints_deg: {left_hip_pitch: -12, left_knee: 25, left_ankle_pitch: -13}
  - duration_s: 1.5
    hold_s: 0.3
    joints_deg: {left_hip_roll: 0, left_ankle_roll: 0, right_hip_roll: 0, right_ankle_roll: 0,
                 left_hip_pitch: -20, left_knee: 40, left_ankle_pitch: -20,
                 right_hip_pitch: -20, right_knee: 40, right_ankle_pitch: -20,
                 right_shoulder_roll: -8}
