# The beginner preset: a participant new to the control (docs/synthetic-participants.md
# says where each number comes from). Equal to builtin_participant(true).
name: beginner
description: new to the control; slow and often wrong, any axis that helps
reaction_time_s:              # each press (reach task) or look (template by hand, direct)
  fast_probability: 0.3       # within the arbitration paper's tau = 0.1 s (Alg. 1)
  fast: [0.04, 0.09]
  slow: [0.2, 0.9]
error_rate: 0.35              # a press that does not bring the hand closer
axis_preference: any_helpful  # of the correct presses: any that helps
autonomy_button:
  delay_s: [0.2, 0.9]         # after a template starts: a decision, the slow range
direct:
  misjudge_max_rad: 0.8       # a wrong look is off by up to this
shelf:                        # the Shelf task: each seed draws one participant from these
  press_interval_s: [0.35, 0.6]
  press_reaction_max_s: 0.6
  approach_height_jitter_m: 0.03
  mode_switching:
    helps_cos: [0.2, 0.4]
    helps_min_m: 0.004
    accept_cos: [0.75, 0.9]
    accept_ratio: [2.5, 3.5]
