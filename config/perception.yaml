# Simulated perception and walking for the localization experiment (sim/field/). Every key is
# required and checked at load time (sim/field/perception_config.cpp). Angles in degrees.
# Perception from the simulation, not from images: what the camera would see from the robot's
# pose, as distance and bearing in the robot frame, with noise, misses and false positives.
camera:
  fov_deg: 90.0                 # horizontal field of view
  min_distance_m: 0.3           # closer is below the image
  max_distance_m: 5.0           # farther is too small to detect
  head_pan_amplitude_deg: 60.0  # the head looks around: camera yaw = amplitude sin(2 pi t / period)
  head_pan_period_s: 4.0
  frame_rate_hz: 10.0           # detections (and localization updates) per second
detections:
  sigma_distance_m: 0.05        # distance noise: sigma_distance_m + sigma_distance_per_m * d
  sigma_distance_per_m: 0.06
  sigma_bearing_deg: 2.0
  sigma_orientation_deg: 8.0    # corners, T-junctions, X-crossings
  miss_rate: 0.2                # each visible landmark is missed with this probability
  false_positives_per_frame: 0.1  # detections of a random landmark type anywhere in view
ball:
  x_m: 1.0                      # where the ball lies on the field
  y_m: 0.5
compass:
  field_heading_deg: 0.0        # true heading of the field's +x axis
  declination_deg: 0.0          # as the attitude estimator applies it (config/robot.yaml)
  bias_deg: 5.0                 # a constant error: the hall's steel bends the magnetic field
  sigma_deg: 10.0               # noise of each reading
walker:
  step_s: 0.01                  # integration step of the kinematic walker
  command_interval_s: 3.0       # a new random velocity command this often
  speed_x_m_s: [-0.1, 0.3]      # range of the commanded forward speed
  speed_y_m_s: [-0.1, 0.1]      # sideways
  turn_rate_deg_s: [-30.0, 30.0]
  acceleration_m_s2: 0.3        # limits of the command's change
  angular_acceleration_deg_s2: 60.0
  field_margin_m: 0.3           # nearer the lines than this, the walker turns back into the field
  odometry_scale_sigma: 0.05    # per trial, the odometry's constant scale error
  odometry_sigma_per_m: 0.05    # noise of each increment per metre (and per radian) moved
