# Adaptive DoF control: the behaviors, their mixture and the DoF choice of
# adaptive-dof-heuristic-behaviors §3-4 (docs/adaptive-dof.md, "Behaviors and mixture").
# Every key is optional; an absent key keeps the default in
# core/adaptive_dof/adaptive_dof_settings.h, which equals this file (a test checks it).
#
# Weights are relative: eq. (14) divides by their sum, so only their ratios matter. A
# behavior's pull on the suggestion is its weight times the squared length of its sigma
# points in the metric below (unit points: 1 m, L for 1 rad, g for the gripper).

dofs: 2  # m of eq. (14): DoFs suggested at once = the input's axes (1 to 4)

metric:
  # A rotation of 1 rad weighs as much as a translation of this length (m), and a unit
  # input turns the TCP at 1/L rad/s. It decides whether turning towards objects outranks
  # driving to them. Tuned for Fig. 4 (tests/core/adaptive_dof/test_adaptive_dof_fig4.cpp: targets
  # 0.3 m apart): long enough that the balanced turn wins once both targets are more than
  # rho off the pointing axis, short enough that a 10-15 deg turn towards one target gives
  # the translation to it back; 0.18-0.24 m does both there.
  rotation_length_m: 0.21
  # A unit gripper motion weighs as much as this length (m).
  gripper_length_m: 0.1

continuity:
  # An axis overlapping last tick's axes less than this (|cos|) is shown as new: its sign
  # is chosen afresh (along the mixture mean) instead of continued.
  min_overlap: 0.5

look_around:      # eq. (21): yaw about the vertical, both ways
  weight: 0.002   # constant

forward:          # eq. (22): along E's z, leaning forwards ("light-weighted")
  weight: 0.002   # constant

grasp:            # eq. (23)
  close_weight_per_pixel: 0.005   # omega = this * close depth pixels between the fingers
  open_weight_per_s_m: 1.0        # holding: omega = this * t_s (s) * d_g (m), 1/(s m)

rotate_upright:   # eq. (24)
  weight_per_rad: 0.5             # omega = this * (|roll| + |pitch|), 1/rad
  x_E_along_vertical: 1           # upright: E's x points up (1) or down (-1), E's z level

liftoff:          # eq. (25), positive and fading (docs/paper-readings.md)
  weight: 0.05                    # omega = this * exp(-t_g / decay_time_s) * exp(-d_g / decay_distance_m)
  decay_time_s: 3.0
  decay_distance_m: 0.15
  base_gain: 1.0                  # point = vertical + base_gain * (base - E), in E

approach_object:  # eqs. (27)-(30), per remembered object
  reach_m: 0.9                    # v_max: objects farther than this get weight 0
  rho_deg: 40                     # rho: aligned within this, the turn-towards point ...
  f_rho: 0.1                      # ... is weighted by this factor (eq. (30))
  forget_time_s: 10.0             # unseen for t_o: weights times exp(-t_o / this)
  weight_scale: 1.0               # theta (m) times this (1/m) is the weight

approach_home:    # eq. (26): as approach_object, never forgotten
  weight_scale: 1.0
