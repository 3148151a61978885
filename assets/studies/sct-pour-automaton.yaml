# Pouring with a Shared Control Template, with and without the automaton (sct paper, §V):
# within-subject, both orders balanced, NASA-TLX and SUS after each condition.
id: sct-pour-automaton
title: Pouring with a Shared Control Template, with and without the automaton (Panda)
design: within
order: latin_square
practice_trials: 1
trials_per_condition: 5
sample_rate_hz: 100
conditions:
  - id: template
    robot: panda
    scene: table
    control: {scheme: template, template: pour, automaton: false}
    task: {kind: template_goal, time_limit_s: 120}
    instructions: Grasp the bottle and pour into the mug. The template guides your motions.
    questionnaires: [nasa_tlx, sus]
  - id: template_automaton
    robot: panda
    scene: table
    control: {scheme: template, template: pour, automaton: true}
    task: {kind: template_goal, time_limit_s: 120}
    instructions: |
      Grasp the bottle and pour into the mug. Press the autonomy button whenever you
      want the robot to carry on by itself; press it again to take over.
    questionnaires: [nasa_tlx, sus]
