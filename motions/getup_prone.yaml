# DRAFT, does not get the robot up yet (docs/motions.md, "Get-up: what was measured"): from
# lying on the front, the hips tuck the knees under the belly and lift the pelvis; the arms
# (MX-64) are then meant to lift the chest, which they cannot. Kept to play and measure with
# `capstep motion play getup_prone --from prone`. Format: docs/motions.md.
description: draft prone get-up (tuck, sphinx); the robot stays down
bounds:
  all: {velocity_rad_s: 3.0, acceleration_rad_s2: 20.0}
keyframes:
  # Tuck: knees under the belly, the pelvis up (the hips are strong, the arms are not).
  - duration_s: 1.0
    joints_deg: {left_hip_pitch: -110, right_hip_pitch: -110, left_knee: 140, right_knee: 140,
                 left_ankle_pitch: -70, right_ankle_pitch: -70, left_shoulder_roll: 10,
                 right_shoulder_roll: -10, left_shoulder_pitch: 0, right_shoulder_pitch: 0}
  # Sphinx: upper arms down under the shoulders, forearms forward on the ground.
  - duration_s: 1.5
    joints_deg: {left_shoulder_pitch: -90, right_shoulder_pitch: -90, left_elbow: -90,
                 right_elbow: -90}
