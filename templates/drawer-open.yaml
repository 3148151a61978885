# Open the drawer (sct-integrated-autonomy §V-B): line up in front of the handle, reach
# in along the approach axis (1-D), grasp it, pull along the drawer's axis (1-D) with the
# hand's orientation locked.
name: drawer-open
description: Approach the drawer handle, grasp it and pull the drawer open.
objects: [drawer, cabinet]
initial: approach
goal: opened
frames:
  handle: {parent: drawer, xyz: [-0.18, 0, 0.10]}
  # The hand 8 cm in front of the handle, fingers closing vertically, the approach axis
  # pitched 35 deg down (a level approach at handle height puts the forearm on the table).
  pregrasp: {parent: handle, xyz: [-0.0655, 0, 0.0459], rpy_deg: [125, 0, 90]}
states:
  approach:
    description: Move in front of the handle; the hand turns to face it by itself first.
    auto_motion: {target: pregrasp, position: false, orientation: true, rate_deg: 30}
    mapping:
      axes:
        - {input: x1, translate: [1, 0, 0], frame: world, gain: 0.08}
        - {input: x2, translate: [0, 1, 0], frame: world, gain: 0.08}
        - {input: x3, translate: [0, 0, 1], frame: world, gain: 0.06}
    constraints:
      - {orientation_lock: {frame: drawer}, name: facing the handle}
      # Sliding sideways at the handle itself would run the fingers into its posts.
      - {plane: {frame: handle, normal: [-0.819, 0, 0.574], offset: 0.08}, name: 8 cm in front of the handle}
    transitions:
      - to: reach
        when: {distance: {a: tcp, b: pregrasp}, below: 0.02}
  reach:
    description: Straight in to the handle along the approach axis (x1), or back out; the
      path stops 12 mm short of the handle's centre, where the upper finger would touch the
      drawer front.
    mapping:
      path: {input: x1, frame: handle, points: [[-0.0819, 0, 0.0574], [-0.0098, 0, 0.0069]], gain: 0.05}
    constraints:
      - {orientation_lock: {frame: drawer}, name: facing the handle}
    transitions:
      - to: close
        when: {distance: {a: tcp, b: handle}, below: 0.015}
      - to: approach
        when: {distance: {a: tcp, b: handle}, above: 0.095}
  close:
    description: The hand closes on the handle.
    on_enter: {gripper: close}
    mapping:
      axes: []
    transitions:
      - to: pull
        when: {gripper: {grasped: drawer}}
      - to: reach
        when: {time: {}, above: 3.0}
  pull:
    description: Pull the drawer out along its axis (x1 or x3).
    mapping:
      controlled: handle
      path: {input: x1, frame: cabinet, points: [[-0.15, 0, 0.125], [-0.45, 0, 0.125]], gain: 0.05}
    constraints:
      - {orientation_lock: {frame: world}, name: hand orientation}
    transitions:
      - to: opened
        when: {axis_distance: {a: cabinet, b: handle, axis: [-1, 0, 0], frame: world}, above: 0.30}
  opened:
    # The hand keeps hold: its fingers close across the pitched approach axis, so opening
    # them would push the handle back in by ~2 cm. The user lets go with the gripper button.
    description: The drawer is open by 11 cm (the handle 30 cm in front of the cabinet centre).
    mapping:
      axes: []
robots:
  # The Jaco's tool frame is the Panda's turned a quarter turn about the approach axis.
  jaco: {frames: {pregrasp: {xyz: [-0.0655, 0, 0.0459], rpy_deg: [180, -55, 0]}}}
