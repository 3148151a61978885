# Default gamepad bindings (any controller SDL knows: Xbox, PlayStation, Switch Pro, ...).
# Format: docs/bindings.md. Directions are world axes for a user behind the robot:
# left stick up = forward (+x), left stick right = right (-y), right stick up = up (+z).
name: Default gamepad
device: gamepad
deadzone: 0.12            # fraction of full scale; sticks rest within a few percent
curve: {type: power, exponent: 2}   # fine control near the centre, full speed at the edge
gain: 1.0
x:                        # SCT command x in R^3
  - {axis: lefty, invert: true}
  - {axis: leftx, invert: true}
  - {axis: righty, invert: true}
c:                        # DoF-mode command c in R^2 (adaptive / cardinal modes)
  - {axis: leftx}
  - {axis: lefty, invert: true}
rotation:                 # roll, pitch, yaw (direct teleoperation)
  - {positive: dpright, negative: dpleft}
  - {positive: dpdown, negative: dpup}
  - {axis: rightx, invert: true}
discrete:                 # the six actions of the arbitration study: stick past half way
  +x: lefty-
  -x: lefty+
  +y: leftx-
  -y: leftx+
  +z: righty-
  -z: righty+
actions:
  gripper_open: lefttrigger+
  gripper_close: righttrigger+
  next_mode: rightshoulder
  previous_mode: leftshoulder
  accept_dof: a
  cardinal_fallback: b
  autonomy_toggle: y
  pause: start
  abort: back
