# Adaptive arbitration: the reach-and-grasp study of adaptive-arbitration-expertise §III-V
# (docs/arbitration.md). Every key is optional; an absent key keeps the default in
# core/arbitration/arbitration_settings.h, which equals this file (a test checks it).
# The paper states only the 0.1 s response threshold; the other values are ours.

seed: 1  # the annealer's random numbers and the goal order of a run

expertise:                   # Algorithm 1
  response_threshold_s: 0.1  # tau below this is a fast answer (the paper's value)
  high: 1.0                  # correct and fast
  medium: 0.75               # correct and slow
  low: 0.5                   # wrong and fast
  very_low: 0.25             # wrong and slow

annealing:                   # Algorithm 2
  # symmetric (ours, the default): alpha' = alpha + U(-1, 1) * step_size, alpha clipped to
  # [0, 1], the best alpha seen kept; alpha = 1 is scored first and ties go to the larger
  # alpha. printed: the pseudo-code as printed, alpha' = alpha + rand(0, 1) * step_size
  # (alpha never decreases), the last accepted alpha, beta clipped to [0, 1].
  # docs/arbitration.md compares the two.
  variant: symmetric
  # The cost is a distance in metres; one step moves 2 cm, so costs of different alphas
  # differ by millimetres. A start temperature of 1 cm accepts a 1 cm worse alpha with
  # probability 1/e at first; cooling by 0.93 per iteration leaves 7e-6 m after 100
  # iterations, a plain descent. 100 cost evaluations take about 2 us.
  iterations: 100
  initial_temperature_m: 0.01
  cooling: 0.93
  # With the symmetric proposal, 0.3 crosses the whole range in a few proposals and still
  # refines near the end.
  step_size: 0.3

discretized:                 # the discretized baseline (§V-B)
  # optimal_action (default): beta = 1 when a_H is a least-cost action of the six (ends
  # closest to the goal), else beta = 0: the agent takes over on "a nonoptimal action"
  # (§V-C). reduces_distance: beta = 1 when a_H brings the hand closer to the goal (§V-B's
  # wording, the correctness of Algorithm 1).
  rule: optimal_action

task:
  step_m: 0.02            # one action moves the hand 2 cm
  goal_tolerance_m: 0.018 # >= sqrt(3)/2 step_m: axis steps can always get this close
  # The box the hand stays in (W, m): above the table top, in front of the robot.
  workspace_min: [0.15, -0.45, 0.02]
  workspace_max: [0.75, 0.45, 0.60]
  step_speed_m_s: 0.1     # the hand travels a step in 0.2 s
  step_timeout_s: 1.5     # a step the arm cannot finish (blocked) ends after this
