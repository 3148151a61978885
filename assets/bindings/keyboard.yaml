# Default keyboard bindings. Key names are SDL's (docs/bindings.md), so the same file
# works from the GUI's key events and from a headless key script.
name: Default keyboard
device: keyboard
x:                        # forward/back, left/right, up/down
  - {positive: W, negative: S}
  - {positive: A, negative: D}
  - {positive: R, negative: F}
c:                        # DoF modes: left/right and up/down on the same keys
  - {positive: D, negative: A}
  - {positive: W, negative: S}
rotation:                 # roll, pitch, yaw
  - {positive: E, negative: Q}
  - {positive: Down, negative: Up}
  - {positive: Left, negative: Right}
discrete:
  +x: W
  -x: S
  +y: A
  -y: D
  +z: R
  -z: F
actions:
  gripper_open: O
  gripper_close: C
  next_mode: Tab
  previous_mode: Backspace
  accept_dof: Space
  cardinal_fallback: X
  autonomy_toggle: T
  pause: P
  abort: Escape
