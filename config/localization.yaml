# Particle-filter localization (control/localization/). Every key is required and checked at
# load time (control/localization/localization_config.cpp). Angles here in degrees, in code in
# radians. Frames: the field frame of config/field.yaml; detections in the robot frame.
particles: 1000                 # fixed: allocated once at start-up
association: sampled            # sampled (per particle, as the paper) or max_likelihood

# Linear motion model: each odometry increment u = (dx, dy, dtheta) is applied in the particle's
# own frame with zero-mean Gaussian noise whose standard deviation per component is
#   base + gain . (|dx|, |dy|, |dtheta|)   (metres, metres, radians).
motion:
  base_std_x_m: 0.02            # per update, also while standing (the robot sways)
  base_std_y_m: 0.02
  base_std_theta_deg: 1.5
  gain_x: [0.15, 0.05, 0.02]    # std of dx (m) per |dx| (m), |dy| (m), |dtheta| (rad)
  gain_y: [0.05, 0.2, 0.02]
  gain_theta: [0.1, 0.1, 0.15]  # std of dtheta (rad) per |dx| (m), |dy| (m), |dtheta| (rad)

# Observation models, per landmark type: distance noise grows with the observed distance
# (sigma_distance_m + sigma_distance_per_m * d); outlier is the weight of the uniform part of the
# uniform + Gaussian mixture (false detections and wrong associations cannot zero a particle).
# Corners, T-junctions and X-crossings also have an orientation (control/world/field_model.hpp).
observations:
  goal_post:    {sigma_distance_m: 0.1, sigma_distance_per_m: 0.1, sigma_bearing_deg: 5.0, outlier: 0.1}
  l_corner:     {sigma_distance_m: 0.1, sigma_distance_per_m: 0.1, sigma_bearing_deg: 5.0, sigma_orientation_deg: 20.0, outlier: 0.1}
  t_junction:   {sigma_distance_m: 0.1, sigma_distance_per_m: 0.1, sigma_bearing_deg: 5.0, sigma_orientation_deg: 20.0, outlier: 0.1}
  x_crossing:   {sigma_distance_m: 0.1, sigma_distance_per_m: 0.1, sigma_bearing_deg: 5.0, sigma_orientation_deg: 20.0, outlier: 0.1}
  penalty_mark: {sigma_distance_m: 0.1, sigma_distance_per_m: 0.1, sigma_bearing_deg: 5.0, outlier: 0.1}
  line:         {sigma_distance_m: 0.1, sigma_distance_per_m: 0.1, sigma_bearing_deg: 8.0, outlier: 0.2}
# The detections' log-likelihood is multiplied by this (NimbRo's code uses 0.4): one frame's
# detections share the camera's pose error, so they are not independent observations, and a
# softer likelihood keeps both hypotheses of the symmetric field alive while particles refine.
observation_discount: 0.4

# The compass as an observation of the global heading: the reading is the trunk's heading in the
# world frame (x true north), as the attitude estimator fuses it. Expected reading of a particle:
# theta + field_heading - declination.
compass:
  use: true
  field_heading_deg: 0.0        # true heading of the field's +x axis (calibrated on the field)
  declination_deg: 0.0          # added to a magnetic reading; 0: the estimator applies robot.yaml's
  sigma_deg: 25.0               # generous: the hall's steel disturbs the field by tens of degrees
  outlier: 0.05

resampling:
  ess_fraction: 0.5             # low-variance resampling when the effective sample size drops below
# Kidnap recovery (Augmented MCL): the mean observation likelihood is tracked by a slow and a fast
# average; when the fast one collapses below the slow one, 1 - fast/slow of the particles (at least
# min_injection, at most max_injection) are replaced by poses from which a detection of this frame
# would be seen (heading from the compass when it is used, else from the landmark's orientation),
# or random poses when the frame has none.
recovery:
  alpha_slow: 0.01
  alpha_fast: 0.2
  min_injection: 0.02
  max_injection: 0.2
# Particles this far outside the field lines keep only outside_weight of their weight per update.
outside_margin_m: 0.7
outside_weight: 0.01
# Modes: clusters of particles within mode_radius_m and mode_angle_deg of their weighted mean;
# a cluster with at least min_mode_weight of the total is a mode. The estimate is the heaviest.
modes:
  radius_m: 0.5
  angle_deg: 30.0
  min_weight: 0.1
  max_modes: 6
