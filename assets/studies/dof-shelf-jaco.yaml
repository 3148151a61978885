# Adaptive DoF control against classic cardinal modes on the Jaco (adaptive-dof paper, §5):
# within-subject, both orders balanced, the two-object shelf task, NASA-TLX after each
# condition and the paper's preference question at the end.
id: dof-shelf-jaco
title: Adaptive DoF control vs classic modes (Jaco, shelf task)
design: within
order: latin_square
practice_trials: 1
trials_per_condition: 3
sample_rate_hz: 100
conditions:
  - id: classic
    robot: jaco
    scene: shelf
    control: {scheme: classic_modes}
    task: {kind: shelf, objects: [shelf_can, shelf_box], time_limit_s: 240}
    instructions: |
      Put the can and then the box from the shelf into the basket. The button cycles
      through the control modes; the screen shows which axes the stick moves now.
    questionnaires: [nasa_tlx]
  - id: adaptive
    robot: jaco
    scene: shelf
    control: {scheme: adaptive_dof}
    task: {kind: shelf, objects: [shelf_can, shelf_box], time_limit_s: 240}
    instructions: |
      Put the can and then the box from the shelf into the basket. The glasses suggest
      the motion the stick makes; the button accepts a suggestion or goes back to the
      cardinal modes.
    questionnaires: [nasa_tlx]
end_questionnaires: [preference]
questionnaires:
  preference:
    title: Your preference
    items:
      - id: preferred
        kind: choice
        text: Which control did you prefer?
        options: [classic modes, adaptive DoF]
      - id: why
        kind: text
        text: Why?
        optional: true
