# Protective pose while falling (`capstep run --fall-protect`): knees bend to lower the CoM, arms
# forward and bent to take the impact, head tucked; played as fast as the bounds allow from the
# command of the moment. The run caps the stiffness at protect_stiffness (config/falls.yaml).
description: lower the CoM, arms forward and bent, head tucked
keyframes:
  - fastest: true
    stiffness: 0.3
    joints_deg: {left_hip_pitch: -45, right_hip_pitch: -45, left_knee: 90, right_knee: 90,
                 left_ankle_pitch: -40, right_ankle_pitch: -40, left_shoulder_pitch: -60,
                 right_shoulder_pitch: -60, left_elbow: -60, right_elbow: -60, head_pitch: 30}
