# DRAFT, falls when the kicking foot lifts (docs/motions.md, "Kicks: what was measured").
# Kick with the right foot: the weight onto the left foot (both hip and ankle rolls), lift the
# right foot, swing it forward fast, back, down, weight back to the middle. Format: docs/motions.md.
description: right-foot kick from the standing pose
bounds:
  all: {velocity_rad_s: 2.0, acceleration_rad_s2: 10.0}
  joints:
    right_hip_pitch: {velocity_rad_s: 4.5, acceleration_rad_s2: 60.0}
    right_knee: {velocity_rad_s: 4.5, acceleration_rad_s2: 60.0}
    right_ankle_pitch: {velocity_rad_s: 4.5, acceleration_rad_s2: 60.0}
keyframes:
  # Shift: both legs tilt a little, more weight on the left foot, the trunk still upright.
  - duration_s: 1.0
    hold_s: 0.2
    joints_deg: {left_hip_roll: -2, right_hip_roll: -2, left_ankle_roll: 2, right_ankle_roll: 2}
  # Roll the trunk 20 deg over the left leg while the right foot still carries a little (its
  # knee bends to shorten the leg as its hip rises), the left arm out: upright, the upper body
  # and the lifted leg would hang ~11 Nm on the left hip roll, more than one MX-106 holds.
  # Sole flat: trunk roll + hip roll + ankle roll = 0 on each leg.
  - duration_s: 1.2
    hold_s: 0.3
    joints_deg: {left_hip_roll: 16, left_ankle_roll: 4, right_hip_roll: 20, right_ankle_roll: 0,
                 left_shoulder_roll: 90,
                 right_hip_pitch: -32, right_knee: 65, right_ankle_pitch: -33}
  # Lift the right foot.
  - duration_s: 0.6
    hold_s: 0.3
    joints_deg: {right_hip_pitch: -45, right_knee: 80, right_ankle_pitch: -35}
  # Wind up, then kick.
  - duration_s: 0.3
    joints_deg: {right_hip_pitch: -30, right_knee: 90, right_ankle_pitch: -30}
  - fastest: true
    joints_deg: {right_hip_pitch: -65, right_knee: 30, right_ankle_pitch: -5}
  - duration_s: 0.5
    hold_s: 0.2
    joints_deg: {right_hip_pitch: -45, right_knee: 80, right_ankle_pitch: -35}
  # Foot down, weight back to the middle.
  - duration_s: 0.6
    hold_s: 0.2
    joints_deg: {right_hip_pitch: -20, right_knee: 40, right_ankle_pitch: -20}
  - duration_s: 1.5
    hold_s: 0.3
    joints_deg: {left_hip_roll: 23, left_ankle_roll: 2, right_hip_roll: 22, right_ankle_roll: 0,
                 left_shoulder_roll: 90}
