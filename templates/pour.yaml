# Pour from the grasped bottle into the mug: the four phases of sct-integrated-autonomy
# Fig. 2. Translational control of the bottle; tilt towards the mug with a maximum tilt;
# rotate about the bottle's tip with x1, x2 and move it vertically with x3; retreat.
name: pour
description: Pour from the grasped bottle into the mug, then move away.
objects: [bottle, mug, table]
initial: translate
goal: done
frames:
  tip: {parent: bottle, xyz: [0, 0, 0.24]}
  pour_point: {parent: mug, xyz: [0, 0, 0.36]}  # the bottle (24 cm) clears the mug
  rim: {parent: mug, xyz: [0, 0, 0.10]}
states:
  translate:
    description: Carry the bottle towards the mug, upright.
    mapping:
      controlled: tip
      axes:
        - {input: x1, translate: [1, 0, 0], frame: world, gain: 0.08}
        - {input: x2, translate: [0, 1, 0], frame: world, gain: 0.08}
        - {input: x3, translate: [0, 0, 1], frame: world, gain: 0.06}
    constraints:
      - {orientation_lock: {frame: world}, name: upright}
      - {plane: {frame: table, normal: [0, 0, 1], offset: 0.34}, name: above the mug}
    transitions:
      - to: tilt
        when: {distance: {a: tip, b: pour_point}, below: 0.08}
  tilt:
    description: Tilt the bottle towards the mug; the tip stays above the rim.
    mapping:
      controlled: tip
      axes:
        - {input: x1, rotate: [0, 1, 0], frame: world, gain_deg: 25}
        - {input: x2, rotate: [1, 0, 0], frame: world, gain_deg: 25}
        - {input: x3, translate: [0, 0, 1], frame: world, gain: 0.04}
    constraints:
      - {max_tilt: {axis: [0, 0, 1], reference: [0, 0, 1], max_deg: 110}, name: spill limit}
      - {cylinder: {frame: mug, radius: 0.06, z_min: 0.28, z_max: 0.45}, name: over the mug}
    transitions:
      - to: rotate_tip
        when: {angle: {a: bottle, axis_a: [0, 0, 1], b: world, axis_b: [0, 0, 1]}, above_deg: 60}
      - to: translate
        when: {distance: {a: tip, b: pour_point}, above: 0.12}
  rotate_tip:
    description: Pour; rotate about the tip, move it up or down.
    mapping:
      controlled: tip
      axes:
        - {input: x1, rotate: [0, 1, 0], frame: world, gain_deg: 20}
        - {input: x2, rotate: [1, 0, 0], frame: world, gain_deg: 20}
        - {input: x3, translate: [0, 0, 1], frame: world, gain: 0.03}
    constraints:
      - {max_tilt: {axis: [0, 0, 1], reference: [0, 0, 1], max_deg: 120}, name: spill limit}
      - {cylinder: {frame: mug, radius: 0.06, z_min: 0.28, z_max: 0.45}, name: over the mug}
    transitions:
      - to: retreat
        when: {angle: {a: bottle, axis_a: [0, 0, 1], b: world, axis_b: [0, 0, 1]}, below_deg: 20}
  retreat:
    description: Move the bottle away from the mug, upright.
    mapping:
      controlled: tip
      axes:
        - {input: x1, translate: [1, 0, 0], frame: world, gain: 0.08}
        - {input: x2, translate: [0, 1, 0], frame: world, gain: 0.08}
        - {input: x3, translate: [0, 0, 1], frame: world, gain: 0.06}
    constraints:
      - {max_tilt: {axis: [0, 0, 1], reference: [0, 0, 1], max_deg: 20}, name: upright}
      - {plane: {frame: table, normal: [0, 0, 1], offset: 0.34}, name: above the mug}
    transitions:
      - to: done
        when: {distance: {a: tip, b: rim}, above: 0.25}
  done:
    description: Poured and away from the mug.
    mapping:
      axes: []
