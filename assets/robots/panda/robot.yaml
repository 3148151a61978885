id: panda
display_name: Franka Emika Panda
urdf: panda.urdf            # relative to this yaml
base_link: panda_link0
flange_link: panda_link8
tcp_link: panda_hand_tcp
arm_joints: [panda_joint1, panda_joint2, panda_joint3, panda_joint4, panda_joint5, panda_joint6, panda_joint7]
home: [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785]   # ready pose: TCP at (0.307, 0, 0.487), pointing down
gripper:
  joints: [panda_finger_joint1, panda_finger_joint2]
  open: 0.04
  closed: 0.0
  finger_links: [panda_leftfinger, panda_rightfinger]
base_pose: {xyz: [0, 0, 0], rpy: [0, 0, 0]}   # robot base at the world origin; scenes are arranged around it
