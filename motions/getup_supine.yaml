# Get up from lying on the back (supine): a bridge onto feet and forearms, the reverse table on
# feet and hands, a sit-up on the feet into the deep squat, then stand. It needs the knees' two
# XM540-W270 (21.2 N m): with two MX-106 (16.8 N m) the knees sag in the reverse table and the
# robot sits back down (docs/motions.md, "Get-up: what ships"). Format: docs/motions.md.
description: from lying on the back through a bridge, the reverse table and a squat to standing
bounds:
  all: {velocity_rad_s: 1.5, acceleration_rad_s2: 6.0}
keyframes:
  # Knees up, feet flat, arms overhead and out sideways: the start of the bridge.
  - duration_s: 1.0
    hold_s: 0.3
    joints_deg: {left_hip_pitch: -60, right_hip_pitch: -60, left_knee: 120, right_knee: 120,
                 left_ankle_pitch: 30, right_ankle_pitch: 30, head_pitch: 0,
                 left_hip_roll: 0, right_hip_roll: 0, left_hip_yaw: 0, right_hip_yaw: 0,
                 left_ankle_roll: 0, right_ankle_roll: 0, neck_yaw: 0,
                 left_shoulder_pitch: 170, right_shoulder_pitch: 170,
                 left_shoulder_roll: 90, right_shoulder_roll: -90, left_elbow: 0, right_elbow: 0}
  # The sideways push-up (forearms turning down into the floor) with the hips soft towards +45, so
  # the hips follow what the arms and feet lift: up onto feet and forearms, head up (a bridge).
  - duration_s: 1.5
    hold_s: 0.3
    stiffness: {all: 1.0, left_hip_pitch: 0.01, right_hip_pitch: 0.01}
    joints_deg: {left_hip_pitch: 45, right_hip_pitch: 45, left_knee: 130, right_knee: 130,
                 left_ankle_pitch: -40, right_ankle_pitch: -40, left_elbow: -90, right_elbow: -90}
  # Ankles to their limit: the shanks lean over the feet and the feet carry most of the weight.
  - duration_s: 1.0
    hold_s: 0.3
    stiffness: 1.0
    joints_deg: {left_ankle_pitch: -74, right_ankle_pitch: -74}
  # The reverse table: knees 116, straight arms under the shoulders (pitch 90), trunk face up and
  # level, the CoM behind the ankles but over the heels (scripts/pose_statics.py: knee 18.8-20 N m
  # per side, within the two XM540-W270).
  - duration_s: 2.0
    hold_s: 0.3
    joints_deg: {left_hip_pitch: 45, right_hip_pitch: 45, left_knee: 116, right_knee: 116,
                 left_ankle_pitch: -71, right_ankle_pitch: -71,
                 left_shoulder_pitch: 90, right_shoulder_pitch: 90, left_shoulder_roll: 10,
                 right_shoulder_roll: -10, left_elbow: -10, right_elbow: -10}
  # Sit up on the feet: the hips flex with the knees and ankles held, the CoM moves towards the
  # toes (statics: CoM -0.038 -> -0.026 m, knee 18.1 N m).
  - duration_s: 1.5
    joints_deg: {left_hip_pitch: 20, right_hip_pitch: 20, left_knee: 116, right_knee: 116,
                 left_ankle_pitch: -71, right_ankle_pitch: -71}
  # Further (hip -30: CoM +0.057 m ahead of the ankle), the arms still pushing behind.
  - duration_s: 2.0
    joints_deg: {left_hip_pitch: -30, right_hip_pitch: -30, left_knee: 116, right_knee: 116,
                 left_ankle_pitch: -71, right_ankle_pitch: -71,
                 left_shoulder_pitch: 60, right_shoulder_pitch: 60, left_shoulder_roll: 8,
                 right_shoulder_roll: -8, left_elbow: -10, right_elbow: -10}
  # Into the deep squat with the trunk upright (knee 11.9 N m), arms coming forward.
  - duration_s: 1.5
    hold_s: 0.3
    joints_deg: {left_hip_pitch: -100, right_hip_pitch: -100, left_knee: 136, right_knee: 136,
                 left_ankle_pitch: -47, right_ankle_pitch: -47,
                 left_shoulder_pitch: 30, right_shoulder_pitch: 30, left_shoulder_roll: 8,
                 right_shoulder_roll: -8, left_elbow: -10, right_elbow: -10}
  # sit_down's crouch, then the standing pose of config/robot.yaml (stand_up's last keyframe).
  - duration_s: 1.5
    hold_s: 0.3
    joints_deg: {left_hip_pitch: -75, right_hip_pitch: -75, left_knee: 110, right_knee: 110,
                 left_ankle_pitch: -45, right_ankle_pitch: -45,
                 left_shoulder_pitch: -50, right_shoulder_pitch: -50, left_shoulder_roll: 8,
                 right_shoulder_roll: -8, left_elbow: -20, right_elbow: -20}
  - duration_s: 1.5
    hold_s: 0.3
    joints_deg: {left_hip_pitch: -20, right_hip_pitch: -20, left_knee: 40, right_knee: 40,
                 left_ankle_pitch: -20, right_ankle_pitch: -20,
                 left_shoulder_pitch: 0, right_shoulder_pitch: 0, left_shoulder_roll: 8,
                 right_shoulder_roll: -8, left_elbow: -20, right_elbow: -20}
