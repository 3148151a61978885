# One-handed gamepad layout: everything on the left half of the controller.
name: One-handed (left)
device: gamepad
deadzone: 0.15
curve: {type: power, exponent: 2}
x:
  - {axis: lefty, invert: true}
  - {axis: leftx, invert: true}
  - {positive: leftshoulder, negative: lefttrigger+}   # up / down
c:
  - {axis: leftx}
  - {axis: lefty, invert: true}
discrete:
  +x: lefty-
  -x: lefty+
  +y: leftx-
  -y: leftx+
  +z: leftshoulder
  -z: lefttrigger+
actions:
  gripper_open: dpleft
  gripper_close: dpright
  next_mode: leftstick
  accept_dof: dpup
  autonomy_toggle: dpdown
  pause: back
