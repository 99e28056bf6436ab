# Fall monitor (control/behavior/fall_monitor.hpp): when the robot is falling, when it lies, and
# on which side. Every key is required and checked at load time (control/behavior/fall_config.cpp).
# The simulator's own fall detection (config/sim.yaml, fall:) is ground truth for experiments;
# this monitor sees only the estimated attitude, as on the real robot.
early_tilt_deg: 20.0            # leaning this far ...
falling_tilt_rate_deg_s: 60.0   # ... and tipping faster than this: falling
falling_tilt_deg: 40.0          # past this tilt: falling whatever the rate
lying_tilt_deg: 65.0            # down: the trunk tilted past this ...
still_rate_deg_s: 15.0          # ... turning slower than this ...
still_time_s: 0.5               # ... for this long
side_margin_deg: 30.0           # trunk x axis within this of the horizontal: lying on a side
rate_filter_tau_s: 0.02         # low-pass of the tilt rate (the IMU shakes at tens of Hz)
protect_stiffness: 0.3          # stiffness scale while falling: a softer impact
protect_timeout_s: 1.5          # capstep run --fall-protect: still protecting after this: down, reset
