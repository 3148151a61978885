# The Shelf scenario of adaptive-dof-heuristic-behaviors §5: two objects on a shelf to the
# robot's left front, a basket on the table near the Home pose, where the user puts them.
# World frame W as in table.yaml: the robot base at the origin on the table top (z = 0), x
# away from the robot, z up. The objects stand on the shelf's top board (16 cm), so both
# the Panda and the Jaco reach them from above; the basket sits under the Home pose.
name: shelf
description: Shelf with a can and a box on its top board, a basket on the table near Home.
robot:
  base: {xyz: [0, 0, 0]}
  # Robots with a mobile base stand on the floor (0.75 m below the top) in front of the
  # table, facing it. EDAN's wheelchair has its front under the table top, its arm mount
  # (0.75 m high, beside the seat) 3.5 cm behind the table's edge, the arm 0.1 m right of
  # the table's centre line; Justin's torso 5 cm behind the edge.
  mobile_base: {xyz: [-0.50, 0, -0.75]}
  robots:
    edan: {base: {xyz: [-0.50, 0.20, -0.75]}}
    justin: {base: {xyz: [-0.42, 0, -0.75]}}

objects:
  - name: floor
    shape: box
    size: [4.0, 4.0, 0.1]
    mass: 0
    pose: {xyz: [0, 0, -0.80]}
    rgba: [0.55, 0.55, 0.55, 1]
    friction: 0.8

  - name: table
    mass: 0
    pose: {xyz: [0.30, 0, 0]}
    rgba: [0.62, 0.46, 0.30, 1]
    friction: 0.6
    parts:
      - {name: top, shape: box, size: [1.2, 1.6, 0.04], pose: {xyz: [0, 0, -0.02]}}
      - {name: leg_fl, shape: box, size: [0.05, 0.05, 0.71], pose: {xyz: [0.55, 0.75, -0.395]}}
      - {name: leg_fr, shape: box, size: [0.05, 0.05, 0.71], pose: {xyz: [0.55, -0.75, -0.395]}}
      - {name: leg_bl, shape: box, size: [0.05, 0.05, 0.71], pose: {xyz: [-0.55, 0.75, -0.395]}}
      - {name: leg_br, shape: box, size: [0.05, 0.05, 0.71], pose: {xyz: [-0.55, -0.75, -0.395]}}

  # A low open shelf (frame at the centre of its footprint); the objects stand on its top.
  - name: shelf
    mass: 0
    pose: {xyz: [0.45, 0.30, 0]}
    rgba: [0.75, 0.62, 0.45, 1]
    friction: 0.6
    parts:
      - {name: board, shape: box, size: [0.30, 0.20, 0.02], pose: {xyz: [0, 0, 0.15]}}
      - {name: middle, shape: box, size: [0.30, 0.20, 0.02], pose: {xyz: [0, 0, 0.07]}}
      - {name: side_left, shape: box, size: [0.02, 0.20, 0.14], pose: {xyz: [-0.14, 0, 0.07]}}
      - {name: side_right, shape: box, size: [0.02, 0.20, 0.14], pose: {xyz: [0.14, 0, 0.07]}}
    frames:
      top_board: {xyz: [0, 0, 0.16]}

  - name: shelf_can
    shape: cylinder
    radius: 0.03
    length: 0.10
    mass: 0.2
    pose: {xyz: [0.38, 0.30, 0.21]}
    rgba: [0.80, 0.20, 0.50, 1]
    friction: 0.8
    graspable: true
    frames:
      top: {xyz: [0, 0, 0.05]}

  - name: shelf_box
    shape: box
    size: [0.05, 0.05, 0.10]
    mass: 0.15
    pose: {xyz: [0.52, 0.30, 0.21]}
    rgba: [0.25, 0.65, 0.80, 1]
    friction: 0.8
    graspable: true
    frames:
      top: {xyz: [0, 0, 0.05]}

  # Open basket under the Home pose (frame at the centre of its floor), 32 x 26 cm and 8 cm
  # deep like a shopping basket: room for both objects side by side with a hand between.
  - name: basket
    mass: 0.4
    pose: {xyz: [0.32, -0.12, 0]}
    rgba: [0.55, 0.35, 0.20, 1]
    friction: 0.8
    parts:
      - {name: bottom, shape: box, size: [0.32, 0.26, 0.01], pose: {xyz: [0, 0, 0.005]}}
      - {name: wall_front, shape: box, size: [0.01, 0.26, 0.08], pose: {xyz: [-0.155, 0, 0.04]}}
      - {name: wall_back, shape: box, size: [0.01, 0.26, 0.08], pose: {xyz: [0.155, 0, 0.04]}}
      - {name: wall_left, shape: box, size: [0.30, 0.01, 0.08], pose: {xyz: [0, 0.125, 0.04]}}
      - {name: wall_right, shape: box, size: [0.30, 0.01, 0.08], pose: {xyz: [0, -0.125, 0.04]}}
    frames:
      drop: {xyz: [0, 0, 0.15]}
