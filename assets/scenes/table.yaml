# The default scene: a table in front of the robot with everyday objects.
# World frame W: the robot base stands at the origin on the table top (z = 0),
# x points away from the robot, z up. Poses are xyz (m) + rpy (rad); an object's
# frame O is at the centre of its footprint on the table unless noted.
# Everything graspable lies within ~0.75 m of the shoulder of the Panda and the Jaco.
name: table
description: Table with a mug, a bottle, four coloured cubes, a basket, a cabinet with a drawer and a shelf.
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
    frames:
      top_centre: {xyz: [0, 0, 0]}

  # Four 5 cm cubes in a row in front of the robot (frame at the cube centre).
  - name: red_cube
    shape: box
    size: [0.05, 0.05, 0.05]
    mass: 0.1
    pose: {xyz: [0.35, -0.15, 0.025]}
    rgba: [0.85, 0.12, 0.10, 1]
    friction: 0.8
    graspable: true
    frames:
      top: {xyz: [0, 0, 0.025]}
  - name: green_cube
    shape: box
    size: [0.05, 0.05, 0.05]
    mass: 0.1
    pose: {xyz: [0.35, -0.05, 0.025]}
    rgba: [0.15, 0.70, 0.20, 1]
    friction: 0.8
    graspable: true
    frames:
      top: {xyz: [0, 0, 0.025]}
  - name: blue_cube
    shape: box
    size: [0.05, 0.05, 0.05]
    mass: 0.1
    pose: {xyz: [0.35, 0.05, 0.025]}
    rgba: [0.12, 0.30, 0.85, 1]
    friction: 0.8
    graspable: true
    frames:
      top: {xyz: [0, 0, 0.025]}
  - name: yellow_cube
    shape: box
    size: [0.05, 0.05, 0.05]
    mass: 0.1
    pose: {xyz: [0.35, 0.15, 0.025]}
    rgba: [0.95, 0.85, 0.10, 1]
    friction: 0.8
    graspable: true
    frames:
      top: {xyz: [0, 0, 0.025]}

  - name: mug
    mass: 0.3
    pose: {xyz: [0.50, -0.22, 0], rpy: [0, 0, -1.5708]}
    rgba: [0.90, 0.90, 0.85, 1]
    friction: 0.8
    graspable: true
    parts:
      - {name: body, shape: cylinder, radius: 0.04, length: 0.10, pose: {xyz: [0, 0, 0.05]}}
      - {name: handle, shape: box, size: [0.02, 0.012, 0.07], pose: {xyz: [0.05, 0, 0.05]}}
    frames:
      rim: {xyz: [0, 0, 0.10]}
      handle: {xyz: [0.05, 0, 0.05]}
      bottom: {xyz: [0, 0, 0]}

  - name: bottle
    mass: 0.5
    pose: {xyz: [0.52, 0.20, 0]}
    rgba: [0.20, 0.55, 0.35, 0.9]
    friction: 0.8
    graspable: true
    parts:
      - {name: body, shape: cylinder, radius: 0.035, length: 0.18, pose: {xyz: [0, 0, 0.09]}}
      - {name: neck, shape: cylinder, radius: 0.015, length: 0.06, pose: {xyz: [0, 0, 0.21]}}
    frames:
      tip: {xyz: [0, 0, 0.24]}
      neck: {xyz: [0, 0, 0.21]}
      grasp: {xyz: [0, 0, 0.09]}

  # Open box to drop things into (frame at the centre of its floor).
  - name: basket
    mass: 0.3
    pose: {xyz: [0.65, 0, 0]}
    rgba: [0.55, 0.35, 0.20, 1]
    friction: 0.8
    parts:
      - {name: bottom, shape: box, size: [0.20, 0.20, 0.01], pose: {xyz: [0, 0, 0.005]}}
      - {name: wall_front, shape: box, size: [0.01, 0.20, 0.08], pose: {xyz: [-0.095, 0, 0.04]}}
      - {name: wall_back, shape: box, size: [0.01, 0.20, 0.08], pose: {xyz: [0.095, 0, 0.04]}}
      - {name: wall_left, shape: box, size: [0.18, 0.01, 0.08], pose: {xyz: [0, 0.095, 0.04]}}
      - {name: wall_right, shape: box, size: [0.18, 0.01, 0.08], pose: {xyz: [0, -0.095, 0.04]}}
    frames:
      drop: {xyz: [0, 0, 0.12]}

  # Cabinet open towards the robot (-x); the drawer slides out along -x.
  - name: cabinet
    mass: 0
    pose: {xyz: [0.62, -0.48, 0]}
    rgba: [0.80, 0.78, 0.72, 1]
    friction: 0.6
    parts:
      - {name: bottom, shape: box, size: [0.30, 0.30, 0.02], pose: {xyz: [0, 0, 0.01]}}
      - {name: top, shape: box, size: [0.30, 0.30, 0.02], pose: {xyz: [0, 0, 0.24]}}
      - {name: side_left, shape: box, size: [0.30, 0.02, 0.21], pose: {xyz: [0, 0.14, 0.125]}}
      - {name: side_right, shape: box, size: [0.30, 0.02, 0.21], pose: {xyz: [0, -0.14, 0.125]}}
      - {name: back, shape: box, size: [0.02, 0.26, 0.21], pose: {xyz: [0.14, 0, 0.125]}}
    frames:
      top: {xyz: [0, 0, 0.25]}

  - name: drawer
    mass: 1.0
    pose: {xyz: [0.61, -0.48, 0.025]}
    rgba: [0.70, 0.55, 0.40, 1]
    friction: 0.6
    graspable: true    # by its handle: the hand holds on while pulling
    joint:
      type: prismatic
      parent: cabinet
      axis: [-1, 0, 0]   # in the drawer frame: pulling out moves towards the robot
      lower: 0.0
      upper: 0.20
      damping: 5.0
    parts:
      - {name: bottom, shape: box, size: [0.26, 0.24, 0.01], pose: {xyz: [0, 0, 0.005]}}
      - {name: front, shape: box, size: [0.02, 0.25, 0.15], pose: {xyz: [-0.14, 0, 0.075]}}
      - {name: back, shape: box, size: [0.01, 0.24, 0.10], pose: {xyz: [0.125, 0, 0.05]}}
      - {name: side_left, shape: box, size: [0.24, 0.01, 0.10], pose: {xyz: [0, 0.115, 0.05]}}
      - {name: side_right, shape: box, size: [0.24, 0.01, 0.10], pose: {xyz: [0, -0.115, 0.05]}}
      - {name: handle_post_l, shape: box, size: [0.025, 0.01, 0.015], pose: {xyz: [-0.1625, 0.05, 0.10]}}
      - {name: handle_post_r, shape: box, size: [0.025, 0.01, 0.015], pose: {xyz: [-0.1625, -0.05, 0.10]}}
      - {name: handle, shape: box, size: [0.015, 0.13, 0.015], pose: {xyz: [-0.18, 0, 0.10]}, rgba: [0.3, 0.3, 0.3, 1]}
    frames:
      handle: {xyz: [-0.18, 0, 0.10]}
      inside: {xyz: [0, 0, 0.01]}

  # Two-level shelf, open towards -y; its middle board carries two graspable objects.
  - name: shelf
    mass: 0
    pose: {xyz: [0.45, 0.50, 0]}
    rgba: [0.75, 0.62, 0.45, 1]
    friction: 0.6
    parts:
      - {name: bottom, shape: box, size: [0.34, 0.22, 0.02], pose: {xyz: [0, 0, 0.01]}}
      - {name: middle, shape: box, size: [0.34, 0.22, 0.02], pose: {xyz: [0, 0, 0.20]}}
      - {name: top, shape: box, size: [0.34, 0.22, 0.02], pose: {xyz: [0, 0, 0.40]}}
      - {name: side_left, shape: box, size: [0.02, 0.22, 0.41], pose: {xyz: [-0.17, 0, 0.205]}}
      - {name: side_right, shape: box, size: [0.02, 0.22, 0.41], pose: {xyz: [0.17, 0, 0.205]}}
      - {name: back, shape: box, size: [0.32, 0.02, 0.41], pose: {xyz: [0, 0.10, 0.205]}}
    frames:
      middle_board: {xyz: [0, 0, 0.21]}
      bottom_board: {xyz: [0, 0, 0.02]}
  - name: shelf_can
    shape: cylinder
    radius: 0.03
    length: 0.10
    mass: 0.2
    pose: {xyz: [0.38, 0.47, 0.26]}
    rgba: [0.80, 0.20, 0.50, 1]
    friction: 0.8
    graspable: true
    frames:
      top: {xyz: [0, 0, 0.05]}
  - name: shelf_box
    shape: box
    size: [0.05, 0.05, 0.10]
    mass: 0.15
    pose: {xyz: [0.52, 0.47, 0.26]}
    rgba: [0.25, 0.65, 0.80, 1]
    friction: 0.8
    graspable: true
    frames:
      top: {xyz: [0, 0, 0.05]}
