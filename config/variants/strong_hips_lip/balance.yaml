# VARIANT (not shipped): two MX-106 per hip roll at 14.8 V, the lip sway, the gravity
# feed-forward in the pendulum's frame and a 1 cm learner bound. The robot of
# docs/capture_steps.md "The learner's bound" (four runs: falls 939 / 983 / 491 / 483 of 1600).
#   capstep push --pushes 400 --runs 4 --jobs 2 --robot-config config/variants/strong_hips_lip/robot.yaml \
#     --config config/variants/strong_hips_lip/balance.yaml \
#     --actuation-config config/variants/strong_hips_lip/actuation.yaml
# Differences from the shipped file are marked VARIANT.
# capstep balance configuration: the lateral capture-step controller, the online step-size learner
# and the stepping gait (control/balance, control/gait; loaded by control/balance/balance_config.cpp,
# which rejects unknown or missing keys naming this file, the line and the key).
# Maths and choices: docs/capture_steps.md.

# Which of the paper's four controllers runs: open_loop | timing | timing_step | timing_step_learning
mode: timing_step_learning
# Steps taken open-loop after a (re)start, so the sway builds the lateral oscillation before the
# feedback takes over (standing still, the CoM is at delta with no velocity: "step now" forever).
startup_open_loop_steps: 2

controller:
  # LIP parameters of models/teensize.urdf. omega = sqrt(g/h) with h = 0.626 m, the CoM height
  # above the sole in the standing pose (knees at 40 deg; checked against the model's kinematics by
  # tests/control/balance/balance_model_consistency_test.cpp). alpha (apex distance) and delta
  # (support exchange location) are PROVISIONAL: delta = half the 0.16 m hip width, alpha such that
  # the LIP's nominal step 2 tau matches the open-loop step time. `capstep identify` measures them
  # on the simulated robot (see docs/capture_steps.md for what it finds today).
  omega: 3.96              # 1/s
  # C of the single-support dynamics ydd = C (y - p) fitted on the robot by `capstep identify`
  # (1/s^2). When > 0 the lateral controller and the learner's energies use
  # omega = sqrt(identified_c) instead of sqrt(g/h) above; 0: not identified (or the fit found no
  # pendulum: C <= 0), the controller uses sqrt(g/h). The gait's lip sway, the feed-forward and
  # the sagittal foot placement keep sqrt(g/h): identifying must not change what it identified.
  identified_c: 0.0
  # p of the same fit (m, mirrored: from the support sole towards the swing side, < 0 outside the
  # foot): the controller's pendulum pivots there; alpha, delta and the step sizes stay measured
  # from the soles. 0 with identified_c 0.
  identified_pivot: 0.0
  alpha: 0.0549            # m  VARIANT: identified (capstep identify, 30 s, seed 1)
  delta: 0.0790            # m  VARIANT: identified; nominal step = 2 tau = 2 acosh(delta/alpha)/omega = 0.43 s
  open_loop_step_time: 0.43  # s, step duration of the open-loop gait (2.3 steps/s)
  nominal_step_size: 0.16  # m, foot-to-foot lateral distance without step-size feedback (hip width)
  crossing_wait_time: 0.43 # s, T while the CoM crosses over the support foot (2 tau, as Hebi's port)
  max_step_time: 1.0       # s
  min_step_size: 0.13      # m, feet are 0.12 m wide: closer would make them collide
  max_step_size: 0.35      # m, reachable with the legs' 0.56 m thigh + shank
  # Bounded lateral ZMP offset (the later capture-step model; docs/capture_steps.md): the pivot
  # the prediction assumes may sit up to this far from the sole centre. 0: the paper's point foot.
  zmp_limit: 0.0           # m, < alpha; the sole is 0.12 m wide (half width 0.06)

learner:
  # Grid over the mirrored lateral CoM state (support foot at y = 0, swing side y > 0).
  # y: from 5 cm over the outer edge (crossing states) to beyond a maximal step; 1 cm spacing gives
  # 2 cells across the nominal orbit (alpha..delta) and keeps the generalisation wide enough to learn
  # from a few hundred pushes. ydot: the nominal exchange speed omega*sqrt(delta^2-alpha^2) = 0.22 m/s
  # plus a 9 N*s push on 13.5 kg (0.67 m/s) is 0.89 m/s; +-1 m/s with 0.05 m/s spacing.
  y_min: -0.05
  y_max: 0.35
  y_nodes: 41
  ydot_min: -1.0
  ydot_max: 1.0
  ydot_nodes: 41
  eta: 0.2                 # learning rate (paper)
  # m, bound on |f|: keeps the capture step's efficiency at timing_step's with a higher tip-over
  # impulse than 3 cm. capstep push --runs 4 (1600 pushes, 2026-12-18;
  # docs/capture_steps.md "Bounds"): 0.03 592 falls, |J| at 10 % falls 3.75 N s, 17.1 %; 0.02 594,
  # 3.99 N s, 16.7 %; 0.01 546, 4.23 N s, 14.3 %; timing_step 545, 4.64 N s, 16.3 %. The step size
  # barely moves the feet on this robot, so the table's corrections are noisy.
  max_correction: 0.01     # VARIANT: 2 cm lets the learner diverge on this robot
  max_error: 0.05          # m, bound on one update's |y_apex - alpha|
  update_mode: per_cell    # per_cell (paper's rule, default) | per_sample
  # Gait phase from which a step's states are remembered for its update; the apex is tracked over
  # the whole step. 0: every state visited during the step (the paper's rule). 0.75: only the last
  # quarter, whose commands the swing foot lands on: capstep push --runs 4 (1600 pushes) gave
  # 558 falls and 25.3 % capture-step efficiency against 594 and 16.7 % (docs/capture_steps.md).
  record_from_phase: 0.0
  # A jump of the measured orbital energy within 40 ms of a step is a push: the states visited
  # before it and the update waiting for that step's apex are dropped (docs/capture_steps.md).
  # Undisturbed stepping changes E by at most 0.022 J/kg in 40 ms (p99 0.012); a 2 N*s push ~0.03.
  disturbance_energy: 0.025   # J/kg; 0: off
  table: learned_steps.txt # saved on exit, loaded on start; relative to the run's output folder

gait:
  hip_width: 0.16          # m, distance between the hip frames (models/teensize.urdf: 2 x 0.08)
  leg_height: 0.57         # m, hip centre to sole with the knees at 40 deg
  step_height: 0.03        # m, swing foot lift
  sway_amplitude: 0.06     # m, lateral trunk shift over the stance foot at mid-step
  min_step_time: 0.15      # s, fastest step
  max_step_time: 0.8       # s, slowest step: the phase always completes (see stepping_gait.hpp)
  touchdown_hysteresis: 0.005   # m
  early_touchdown_phase: 0.6
  lift_start_phase: 0.0    # double support [0, lift_start_phase) of each step before the lift
  # Sagittal foot placement, in every mode: nothing in the lateral controllers balances pitch, and
  # a robot stepping in place drifts forward or backward until it falls. The swing foot lands
  # sagittal_gain x the LIP capture point (x + xdot/omega, relative to the standing CoM) ahead of
  # the support foot, at most sagittal_max_step; 0 turns it off (docs/capture_steps.md).
  sagittal_gain: 0.5
  sagittal_max_step: 0.06  # m
  # Pull back to the spot where stepping started (leg odometry), as a fraction of the distance.
  sagittal_position_gain: 0.1
  trunk_lean: 0.0          # rad, trunk roll toward the stance leg at mid-step
  # s, first-order lag from the controller's T to the gait's phase rate; 0: none (the touchdown
  # lands T from now). Where the phase carries the CoM (stiff joints, the lip sway) an immediate
  # rate and the timing feed each other (docs/capture_steps.md, "The pendulum robot").
  step_rate_filter_s: 0.0
  # How the trunk moves over the stance foot: sine (a kinematic sway of sway_amplitude) or lip
  # (the pendulum's own orbit between the exchanges, omega and open_loop_step_time above).
  sway_profile: lip        # VARIANT
  # What the support leg does from the lift (lift_start_phase) to the touchdown: sway (follow the
  # sway profile all step) or hold (keep the posture it had at the lift: the body above the stance
  # ankle swings as one rigid pendulum; the sway acts only in double support).
  single_support: sway

# Walking (control/gait/walk_velocity.hpp): the velocity a behaviour commands (v_x forward, v_y to
# the left, omega_z turning left) is clamped to these speeds and reached at these accelerations.
# Each step the swing foot lands v_x T ahead (T the step's duration), turns omega_z T, and on the
# leading leg (the side v_y points to) steps 2 |v_y| T wider; v = 0 is stepping on the spot.
walk:
  max_forward_speed: 0.15        # m/s (a stride of 0.065 m at the 0.43 s step)
  max_sideways_speed: 0.05       # m/s
  max_turn_rate: 0.4             # rad/s (0.17 rad a step)
  max_acceleration: 0.1          # m/s^2
  max_angular_acceleration: 0.5  # rad/s^2
