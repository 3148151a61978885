# Two-switch scanning layout for users with very limited motor control. Most switch
# interfaces type a key; here Space scans to the next item and holding Return performs it.
# Motion items also drive the DoF-mode command (+x is c1 in a DoF mode).
name: Two-switch scanning
device: keyboard
x: [null, null, null]     # motion comes from the scan items only
c: [null]
scan:
  next: Space
  act: Return
  items: [+x, -x, +y, -y, +z, -z, gripper_close, gripper_open, next_mode, accept_dof,
          autonomy_toggle]
