# Open the drawer (sct-integrated-autonomy §V-B): approach the handle, grasp it, pull
# along the drawer's axis (a 1-D mapping) with the hand's orientation locked.
name: drawer-open
description: Approach the drawer handle, grasp it and pull the drawer open.
objects: [drawer, cabinet]
initial: approach
goal: opened
frames:
  handle: {parent: drawer, xyz: [-0.18, 0, 0.10]}
  # The hand in front of the handle, approach axis along +x, fingers closing vertically.
  pregrasp: {parent: handle, xyz: [-0.08, 0, 0], rpy_deg: [90, 0, 90]}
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
      - {plane: {frame: handle, normal: [-1, 0, 0], offset: 0.0}, name: in front of the handle}
    transitions:
      - to: close
        when: {distance: {a: tcp, b: handle}, below: 0.02}
  close:
    description: The hand closes on the handle.
    on_enter: {gripper: close}
    mapping:
      axes: []
    transitions:
      - to: pull
        when: {gripper: {grasped: drawer}}
      - to: approach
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
    description: The drawer is open by 11 cm (the handle 30 cm in front of the cabinet centre).
    on_enter: {gripper: open}
    mapping:
      axes: []
robots:
  # The Jaco's tool frame is the Panda's turned half a turn about the approach axis.
  jaco: {frames: {pregrasp: {xyz: [-0.08, 0, 0], rpy_deg: [-90, 0, -90]}}}
