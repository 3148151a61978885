# The expert preset: a participant practised with the control (docs/synthetic-participants.md
# says where each number comes from). Equal to builtin_participant(false).
name: expert
description: practised with the control; quick, mostly right, the best axis
reaction_time_s:              # each press (reach task) or look (template by hand, direct)
  fast_probability: 0.9       # within the arbitration paper's tau = 0.1 s (Alg. 1)
  fast: [0.02, 0.08]
  slow: [0.12, 0.35]
error_rate: 0.05              # a press that does not bring the hand closer
axis_preference: best         # of the correct presses: the best axis
autonomy_button:
  delay_s: [0.12, 0.35]       # after a template starts: a decision, the slow range
direct:
  misjudge_max_rad: 0.8       # a wrong look is off by up to this
shelf:                        # the Shelf task: each seed draws one participant from these
  press_interval_s: [0.25, 0.4]
  press_reaction_max_s: 0.3
  approach_height_jitter_m: 0.02
  mode_switching:
    helps_cos: [0.2, 0.4]
    helps_min_m: 0.004
    accept_cos: [0.6, 0.8]
    accept_ratio: [1.5, 2.5]
