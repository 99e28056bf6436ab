# VARIANT (not shipped): the pendulum robot of docs/capture_steps.md "Whole-step fits, a
# corrected estimate and the pivot": two MX-106 per hip roll at 14.8 V, the lip sway, 20 %
# double support, a limp stance ankle roll that stiffens over its own sole
# (stance_stiff_within_m 0.04), the gravity feed-forward in the pendulum's frame, the shipped
# estimator. identify fits C = +7.1 1/s^2 about p = -0.063 m (R^2 0.96); one push run (seed 1):
# falls 249 / 181 / 159 / 146 of 400.
#   capstep push --pushes 400 --runs 1 --jobs 2 --robot-config config/variants/pendulum_ankle/robot.yaml \
#     --config config/variants/pendulum_ankle/balance.yaml \
#     --actuation-config config/variants/pendulum_ankle/actuation.yaml
# Differences from the shipped file are marked VARIANT.

# How the feed-forward torque reaches the servos:
#   position_substitution  position mode; q_goal = q_ref + tau_ff / (s K_s), K_s the servo's
#                          position stiffness at P gain s * position_p_gain (servo_compliance.hpp)
#   goal_current           current-based position mode (Operating Mode 5); q_goal = q_ref and
#                          Goal Current = (|tau_ff| + goal_current_margin_nm) / k_t per servo
#                          (joints with feed_forward: false get the stall current)
mode: position_substitution
gravity_scale: 1.0              # multiplies the gravity torques (0: no gravity feed-forward)
limp_stiffness_below: 0.02      # effective stiffness (round(s P) / P) below this: limp, goal = q_ref
goal_current_margin_nm: 0.5     # torque budget on top of |tau_ff| in goal_current mode, per joint
# share_left (the fraction of the weight on the left sole) >= this: left leg stance, right leg
# swing; <= 1 - this: right leg stance, left leg swing; in between both legs are stance.
single_support_share: 0.9
stance_stiff_within_m: 0.04   # VARIANT

# Per servo model (every model in config/robot.yaml must be listed):
#   position_p_gain  the Position P Gain (addr 84, KpP = P/128) at stiffness 1, which the driver
#                    scales by ActuatorCommand::stiffness. It MUST match what the drivers and the
#                    simulator use as nominal: today config/sim.yaml servo.model_gains gives
#                    MX-106-2.0 p 6000, and its default position_p_gain 850 applies to the MX-64.
#                    If the two disagree the substituted offsets produce the wrong torque.
#   stall_current_a  one servo's stall current at 12 V (scaled by supply_voltage_v / 12), for
#                    k_t = stall torque / stall current (the simulator's figures: MX-106 5.2 A,
#                    MX-64 4.1 A, MX-28 1.4 A)
#   stand, stance, swing  stiffness scales in [0, 1] per role: stand when standing still and for
#                    arms and head always; stance for a leg carrying weight; swing for a leg in
#                    the air
#   feed_forward     send the gravity feed-forward (true) or not (false)
#
# Shipped: stiff, no feed-forward, which sends the gait's references unchanged. On this robot (one
# MX-106 per hip roll, sine sway) the gravity feed-forward, held in the pendulum's accelerating
# frame, made the open loop and timing fall more: capstep push, 400 pushes, seed 1, falls
# 223 / 160 / 148 / 137 with it against 185 / 146 / 133 / 142 without (docs/capture_steps.md,
# "The pendulum robot"). With two hip-roll servos and the lip sway it puts the feet within 2 mm of
# the command.
servo_models:
  MX-106-2.0: {position_p_gain: 6000, stall_current_a: 5.2, stand: 1.0, stance: 1.0, swing: 1.0, double_support: 1.0,
               feed_forward: true}  # VARIANT
  XM540-W270: {position_p_gain: 6000, stall_current_a: 4.4, stand: 1.0, stance: 1.0, swing: 1.0, double_support: 1.0,
               feed_forward: true}  # the knees, as shipped
  MX-64-2.0:  {position_p_gain: 850, stall_current_a: 4.1, stand: 1.0, stance: 1.0, swing: 1.0, double_support: 1.0,
               feed_forward: true}  # VARIANT

# Per joint by name: overrides of any of the keys above, e.g. a compliant stance ankle roll (the
# lateral pendulum's pivot): `left_ankle_roll: {stance: 0.3}`.
# Empty as shipped: every joint runs at its servo model's settings.
joints: {left_ankle_roll: {stance: 0.0}, right_ankle_roll: {stance: 0.0}}  # VARIANT: limp stance ankles
