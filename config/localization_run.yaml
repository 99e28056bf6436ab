# The localization inside the robot process (`capstep run`, docs/localization.md): a thread at
# behaviour priority fed from the loop's state (the attitude estimator's heading, the gait's leg
# odometry) and, in simulation, the simulated camera on the robot's true pose. Every key is
# required and checked at load time (control/localization/localization_run_config.cpp).
in_simulation: true     # --hw sim: odometry, compass and simulated detections
on_robot: true          # --hw hil / real: no vision yet, so odometry and compass only
rate_hz: 10.0           # inputs a second (the camera's frame rate in simulation)
ring_capacity: 16       # inputs queued for the filter (a power of two); a full ring drops one
# Where the robot is put down (field frame of config/field.yaml: origin at the centre spot, x
# towards the opponent goal), and how well that is known: the particles start spread around it.
start_pose:
  x_m: -1.5
  y_m: -2.0
  theta_deg: 90.0
  sigma_xy_m: 0.3
  sigma_theta_deg: 15.0
seed: 7                 # the filter's random stream
