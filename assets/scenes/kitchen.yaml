# A kitchen for the mobile robots (issue 19): a counter with a drawer cabinet 1.4 m ahead
# and a tall shelf 1.6 m to the left, both out of the arm's reach from where the robot
# starts, so opening the drawer or reaching the shelf needs the base (`trials --task
# far-drawer`). World frame W: the floor at z = 0, the robot starts at the origin facing
# +x; the counter top is at 0.75 m like the table scene's top.
name: kitchen
description: Kitchen with a counter carrying a drawer cabinet and a tall shelf, both out of reach from the start.
robot:
  # Robots with a mobile base start on the floor at the origin. A fixed arm has no base to
  # drive and no reach here; it stands at counter height where a wheelchair's arm would.
  mobile_base: {xyz: [0, 0, 0]}
  base: {xyz: [0, 0, 0.75]}

objects:
  - name: floor
    shape: box
    size: [6.0, 6.0, 0.1]
    mass: 0
    pose: {xyz: [0.5, 0, -0.05]}
    rgba: [0.60, 0.58, 0.55, 1]
    friction: 0.8

  # The counter: a solid cupboard block (front at x = 1.44) under a 0.70 m deep top
  # (front edge at x = 1.40, 0.75 m high).
  - name: counter
    mass: 0
    pose: {xyz: [1.75, -0.30, 0]}
    rgba: [0.85, 0.83, 0.78, 1]
    friction: 0.6
    parts:
      - {name: top, shape: box, size: [0.70, 1.20, 0.04], pose: {xyz: [0, 0, 0.73]}}
      - {name: block, shape: box, size: [0.62, 1.16, 0.71], pose: {xyz: [0.02, 0, 0.355]}}
    frames:
      top_centre: {xyz: [0, 0, 0.75]}

  # Cabinet on the counter, open towards the robot (-x); the drawer slides out along -x.
  # Its handle is 1.66 m ahead of the robot's start, 0.875 m above the floor.
  - name: cabinet
    mass: 0
    pose: {xyz: [1.85, -0.30, 0.75]}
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
    pose: {xyz: [1.84, -0.30, 0.775]}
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

  # A tall shelf against the left wall, open towards -y (the robot's side), 1.6 m to the
  # left of the start; its boards at 0.80 and 1.20 m.
  - name: shelf
    mass: 0
    pose: {xyz: [0.40, 1.60, 0]}
    rgba: [0.75, 0.62, 0.45, 1]
    friction: 0.6
    parts:
      - {name: bottom, shape: box, size: [0.60, 0.30, 0.02], pose: {xyz: [0, 0, 0.40]}}
      - {name: middle, shape: box, size: [0.60, 0.30, 0.02], pose: {xyz: [0, 0, 0.80]}}
      - {name: top, shape: box, size: [0.60, 0.30, 0.02], pose: {xyz: [0, 0, 1.20]}}
      - {name: side_left, shape: box, size: [0.02, 0.30, 1.30], pose: {xyz: [-0.29, 0, 0.65]}}
      - {name: side_right, shape: box, size: [0.02, 0.30, 1.30], pose: {xyz: [0.29, 0, 0.65]}}
      - {name: back, shape: box, size: [0.56, 0.02, 1.30], pose: {xyz: [0, 0.14, 0.65]}}
    frames:
      middle_board: {xyz: [0, 0, 0.81]}
      top_board: {xyz: [0, 0, 1.21]}
  - name: shelf_can
    shape: cylinder
    radius: 0.03
    length: 0.10
    mass: 0.2
    pose: {xyz: [0.40, 1.55, 0.86]}
    rgba: [0.80, 0.20, 0.50, 1]
    friction: 0.8
    graspable: true
    frames:
      top: {xyz: [0, 0, 0.05]}
