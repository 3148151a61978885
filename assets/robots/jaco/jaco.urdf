<?xml version="1.0"?>
<!--
  Kinova Jaco Gen2, 7-DoF spherical wrist, 3-finger hand (j2s7s300),
  for Shared Control Studio.  Written for this project.

  Kinematics: Kinova Gen2 7-DoF spherical user guide, classic DH
    (T_i = Rz(theta_i) Tz(d_i) Tx(a_i) Rx(alpha_i), all a_i = 0):
      i   alpha   d
      1   pi/2   -D1            D1 = 0.2755
      2   pi/2    0             D2 = D3 = 0.2050
      3   pi/2   -(D2+D3)       D4 = 0.2073
      4   pi/2   -e2            D5 = D6 = 0.1038
      5   pi/2   -(D4+D5)       D7 = 0.1600
      6   pi/2    0             e2 = 0.0098
      7   pi     -(D6+D7)
  Link frames, joint zero positions, directions and limits follow the
  kinova-ros j2s7s300 description (kinova_description), so joint values are
  the robot's actuator angles (e.g. joint 2 = pi is the arm pointing up).
  Deviation from kinova-ros: the 1.6 mm lateral offset kinova-ros puts at
  joint 2 is folded into joint 5 so that the elbow offset equals e2 = 9.8 mm
  exactly, and D5/D6 use the guide's 0.1038 (kinova-ros: 0.10375); with this
  the end-effector pose equals the DH table above to machine precision.
  Limits: joints 2, 4, 6 revolute with 47..313, 30..330, 65..295 deg; 1, 3,
  5, 7 continuous.  Velocity 36 deg/s (joints 1-4) and 48 deg/s (5-7);
  effort limits as in kinova-ros.
  Inertia: masses / centres of mass / tensors of kinova-ros
  (kinova_inertial.xacro).
  Fingers: j2s7s300_joint_finger_1..3 revolute 0 (open) .. 1.51 rad (closed).
  The finger tips (distal phalanges) are attached with FIXED joints
  (j2s7s300_joint_finger_tip_1..3): the real tips are under-actuated and
  follow the proximal phalanx, so a rigid two-segment finger is the closest
  simple model; it keeps the gripper at three actuated joints.
  Visual meshes: meshes/*.obj from tools/generate_robot_meshes.py.
  Collision: 1-3 primitives per link; finger phalanges are boxes whose
  inner (+y) faces are planar.
-->
<robot name="j2s7s300">
  <material name="jaco_carbon"><color rgba="0.10 0.10 0.11 1"/></material>
  <material name="jaco_silver"><color rgba="0.75 0.76 0.78 1"/></material>
  <material name="jaco_finger"><color rgba="0.16 0.16 0.17 1"/></material>

  <!-- base (fixed to the world) -->
  <link name="j2s7s300_link_base">
    <visual>
      <geometry><mesh filename="meshes/base.obj"/></geometry>
      <material name="jaco_carbon"/>
    </visual>
    <visual>
      <geometry><mesh filename="meshes/base_accent.obj"/></geometry>
      <material name="jaco_silver"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.078375" rpy="0 0 0"/>
      <geometry><cylinder radius="0.05" length="0.15675"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 0.1255" rpy="0 0 0"/>
      <mass value="0.46784"/>
      <inertia ixx="0.000951270861568" ixy="0" ixz="0" iyy="0.000951270861568" iyz="0" izz="0.000374272"/>
    </inertial>
  </link>
  <!-- shoulder -->
  <link name="j2s7s300_link_1">
    <visual>
      <geometry><mesh filename="meshes/link_1.obj"/></geometry>
      <material name="jaco_carbon"/>
    </visual>
    <visual>
      <geometry><mesh filename="meshes/link_1_accent.obj"/></geometry>
      <material name="jaco_silver"/>
    </visual>
    <!-- J1 ring and column -->
    <collision>
      <origin xyz="0 0 -0.0225" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0445" length="0.045"/></geometry>
    </collision>
    <!-- curved shoulder -->
    <collision>
      <origin xyz="0 -0.039 -0.0675" rpy="2.3653685447374548 0 0"/>
      <geometry><cylinder radius="0.037" length="0.077078"/></geometry>
    </collision>
    <!-- J2 actuator -->
    <collision>
      <origin xyz="0 -0.0745 -0.11875" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.044" length="0.067"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 -0.002 -0.0605" rpy="0 0 0"/>
      <mass value="0.7477"/>
      <inertia ixx="0.00152031725204" ixy="0" ixz="0" iyy="0.00152031725204" iyz="0" izz="0.00059816"/>
    </inertial>
  </link>
  <joint name="j2s7s300_joint_1" type="continuous">
    <parent link="j2s7s300_link_base"/>
    <child link="j2s7s300_link_1"/>
    <origin xyz="0 0 0.15675" rpy="0 3.141592653589793 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="40" velocity="0.6283"/>
  </joint>
  <!-- arm half 1 -->
  <link name="j2s7s300_link_2">
    <visual>
      <geometry><mesh filename="meshes/link_2.obj"/></geometry>
      <material name="jaco_carbon"/>
    </visual>
    <visual>
      <geometry><mesh filename="meshes/link_2_accent.obj"/></geometry>
      <material name="jaco_silver"/>
    </visual>
    <!-- J2 knuckle -->
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.042" length="0.082"/></geometry>
    </collision>
    <!-- arm -->
    <collision>
      <origin xyz="0 -0.1025 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.0395" length="0.205"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 -0.103563 0" rpy="0 0 0"/>
      <mass value="0.8447"/>
      <inertia ixx="0.0024707475" ixy="0" ixz="0" iyy="0.000380115" iyz="0" izz="0.0024707475"/>
    </inertial>
  </link>
  <joint name="j2s7s300_joint_2" type="revolute">
    <parent link="j2s7s300_link_1"/>
    <child link="j2s7s300_link_2"/>
    <origin xyz="0 0 -0.11875" rpy="-1.5707963267948966 0 3.141592653589793"/>
    <axis xyz="0 0 1"/>
    <limit lower="0.820305" upper="5.462881" effort="80" velocity="0.6283"/>
  </joint>
  <!-- arm half 2 -->
  <link name="j2s7s300_link_3">
    <visual>
      <geometry><mesh filename="meshes/link_3.obj"/></geometry>
      <material name="jaco_carbon"/>
    </visual>
    <!-- arm -->
    <collision>
      <origin xyz="0 0 -0.1025" rpy="0 0 0"/>
      <geometry><cylinder radius="0.037" length="0.205"/></geometry>
    </collision>
    <!-- elbow knuckle -->
    <collision>
      <origin xyz="0 0 -0.205" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.041" length="0.08"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 -0.102245" rpy="0 0 0"/>
      <mass value="0.8447"/>
      <inertia ixx="0.0024707475" ixy="0" ixz="0" iyy="0.0024707475" iyz="0" izz="0.000380115"/>
    </inertial>
  </link>
  <joint name="j2s7s300_joint_3" type="continuous">
    <parent link="j2s7s300_link_2"/>
    <child link="j2s7s300_link_3"/>
    <origin xyz="0 -0.205 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="40" velocity="0.6283"/>
  </joint>
  <!-- forearm -->
  <link name="j2s7s300_link_4">
    <visual>
      <geometry><mesh filename="meshes/link_4.obj"/></geometry>
      <material name="jaco_carbon"/>
    </visual>
    <visual>
      <geometry><mesh filename="meshes/link_4_accent.obj"/></geometry>
      <material name="jaco_silver"/>
    </visual>
    <!-- J4 actuator -->
    <collision>
      <origin xyz="0 0 0.0745" rpy="0 0 0"/>
      <geometry><cylinder radius="0.038" length="0.067"/></geometry>
    </collision>
    <!-- curved forearm root -->
    <collision>
      <origin xyz="0 0.0575 0.0251" rpy="2.3202983137654489 0 3.1415926535897931"/>
      <geometry><cylinder radius="0.031" length="0.102455"/></geometry>
    </collision>
    <!-- forearm -->
    <collision>
      <origin xyz="0 0.14365 -0.0098" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.0315" length="0.1273"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 0.081 -0.0086" rpy="0 0 0"/>
      <mass value="0.6763"/>
      <inertia ixx="0.00142022431908" ixy="0" ixz="0" iyy="0.000304335" iyz="0" izz="0.00142022431908"/>
    </inertial>
  </link>
  <joint name="j2s7s300_joint_4" type="revolute">
    <parent link="j2s7s300_link_3"/>
    <child link="j2s7s300_link_4"/>
    <origin xyz="0 0 -0.205" rpy="1.5707963267948966 0 3.141592653589793"/>
    <axis xyz="0 0 1"/>
    <limit lower="0.523599" upper="5.759587" effort="40" velocity="0.6283"/>
  </joint>
  <!-- spherical wrist 1 -->
  <link name="j2s7s300_link_5">
    <visual>
      <geometry><mesh filename="meshes/link_5.obj"/></geometry>
      <material name="jaco_carbon"/>
    </visual>
    <visual>
      <geometry><mesh filename="meshes/link_5_accent.obj"/></geometry>
      <material name="jaco_silver"/>
    </visual>
    <!-- J5 ring -->
    <collision>
      <origin xyz="0 0 -0.015" rpy="0 0 0"/>
      <geometry><cylinder radius="0.03" length="0.03"/></geometry>
    </collision>
    <!-- curved wrist -->
    <collision>
      <origin xyz="0 0.033 -0.0525" rpy="2.4037775934693282 0 3.1415926535897931"/>
      <geometry><cylinder radius="0.029" length="0.07433"/></geometry>
    </collision>
    <!-- J6 actuator -->
    <collision>
      <origin xyz="0 0.064 -0.1038" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.034" length="0.06"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 0.002885 -0.054193" rpy="0 0 0"/>
      <mass value="0.463"/>
      <inertia ixx="0.0004321316048" ixy="0" ixz="0" iyy="0.0004321316048" iyz="0" izz="9.26e-05"/>
    </inertial>
  </link>
  <joint name="j2s7s300_joint_5" type="continuous">
    <parent link="j2s7s300_link_4"/>
    <child link="j2s7s300_link_5"/>
    <origin xyz="0 0.2073 -0.0098" rpy="-1.5707963267948966 0 3.141592653589793"/>
    <axis xyz="0 0 1"/>
    <limit effort="20" velocity="0.8378"/>
  </joint>
  <!-- spherical wrist 2 -->
  <link name="j2s7s300_link_6">
    <visual>
      <geometry><mesh filename="meshes/link_6.obj"/></geometry>
      <material name="jaco_carbon"/>
    </visual>
    <visual>
      <geometry><mesh filename="meshes/link_6_accent.obj"/></geometry>
      <material name="jaco_silver"/>
    </visual>
    <!-- J6 knuckle -->
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.034" length="0.068"/></geometry>
    </collision>
    <!-- wrist tube -->
    <collision>
      <origin xyz="0 0.0519 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.0335" length="0.1038"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 0.049721 -0.002856" rpy="0 0 0"/>
      <mass value="0.463"/>
      <inertia ixx="0.0004321316048" ixy="0" ixz="0" iyy="9.26e-05" iyz="0" izz="0.0004321316048"/>
    </inertial>
  </link>
  <joint name="j2s7s300_joint_6" type="revolute">
    <parent link="j2s7s300_link_5"/>
    <child link="j2s7s300_link_6"/>
    <origin xyz="0 0 -0.1038" rpy="1.5707963267948966 0 3.141592653589793"/>
    <axis xyz="0 0 1"/>
    <limit lower="1.134464" upper="5.148721" effort="20" velocity="0.8378"/>
  </joint>
  <!-- 3-finger hand -->
  <link name="j2s7s300_link_7">
    <visual>
      <geometry><mesh filename="meshes/link_7.obj"/></geometry>
      <material name="jaco_carbon"/>
    </visual>
    <visual>
      <geometry><mesh filename="meshes/link_7_accent.obj"/></geometry>
      <material name="jaco_silver"/>
    </visual>
    <!-- hand body -->
    <collision>
      <origin xyz="0 0 -0.0625" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.125"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 -0.06" rpy="0 0 0"/>
      <mass value="0.99"/>
      <inertia ixx="0.0003453236187" ixy="0" ixz="0" iyy="0.0003453236187" iyz="0" izz="0.0005816"/>
    </inertial>
  </link>
  <joint name="j2s7s300_joint_7" type="continuous">
    <parent link="j2s7s300_link_6"/>
    <child link="j2s7s300_link_7"/>
    <origin xyz="0 0.1038 0" rpy="-1.5707963267948966 0 3.141592653589793"/>
    <axis xyz="0 0 1"/>
    <limit effort="20" velocity="0.8378"/>
  </joint>
  <!-- flange / tool frame (virtual), 0.16 m below joint 7 -->
  <link name="j2s7s300_end_effector"/>
  <joint name="j2s7s300_joint_end_effector" type="fixed">
    <parent link="j2s7s300_link_7"/>
    <child link="j2s7s300_end_effector"/>
    <origin xyz="0 0 -0.16" rpy="3.141592653589793 0 1.5707963267948966"/>
  </joint>
  <link name="j2s7s300_link_finger_1">
    <visual>
      <geometry><mesh filename="meshes/finger_proximal.obj"/></geometry>
      <material name="jaco_finger"/>
    </visual>
    <!-- proximal phalanx -->
    <collision>
      <origin xyz="0.021 -0.00105 0" rpy="0 0 0"/>
      <geometry><box size="0.054 0.0131 0.023"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0.022 0 0" rpy="0 0 0"/>
      <mass value="0.01"/>
      <inertia ixx="7.8999684e-07" ixy="0" ixz="0" iyy="7.8999684e-07" iyz="0" izz="8e-08"/>
    </inertial>
  </link>
  <joint name="j2s7s300_joint_finger_1" type="revolute">
    <parent link="j2s7s300_link_7"/>
    <child link="j2s7s300_link_finger_1"/>
    <origin xyz="0.00279 0.03126 -0.11467" rpy="-1.7047873384941834 0.6476144647144773 1.67317415161155"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="1.51" effort="2" velocity="1"/>
  </joint>
  <link name="j2s7s300_link_finger_tip_1">
    <visual>
      <geometry><mesh filename="meshes/finger_distal.obj"/></geometry>
      <material name="jaco_finger"/>
    </visual>
    <!-- distal phalanx -->
    <collision>
      <origin xyz="0.02 -0.0005 0" rpy="0 0 0"/>
      <geometry><box size="0.048 0.011 0.021"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0.022 0 0" rpy="0 0 0"/>
      <mass value="0.01"/>
      <inertia ixx="7.8999684e-07" ixy="0" ixz="0" iyy="7.8999684e-07" iyz="0" izz="8e-08"/>
    </inertial>
  </link>
  <joint name="j2s7s300_joint_finger_tip_1" type="fixed">
    <parent link="j2s7s300_link_finger_1"/>
    <child link="j2s7s300_link_finger_tip_1"/>
    <origin xyz="0.044 -0.003 0" rpy="0 0 0"/>
  </joint>
  <link name="j2s7s300_link_finger_2">
    <visual>
      <geometry><mesh filename="meshes/finger_proximal.obj"/></geometry>
      <material name="jaco_finger"/>
    </visual>
    <!-- proximal phalanx -->
    <collision>
      <origin xyz="0.021 -0.00105 0" rpy="0 0 0"/>
      <geometry><box size="0.054 0.0131 0.023"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0.022 0 0" rpy="0 0 0"/>
      <mass value="0.01"/>
      <inertia ixx="7.8999684e-07" ixy="0" ixz="0" iyy="7.8999684e-07" iyz="0" izz="8e-08"/>
    </inertial>
  </link>
  <joint name="j2s7s300_joint_finger_2" type="revolute">
    <parent link="j2s7s300_link_7"/>
    <child link="j2s7s300_link_finger_2"/>
    <origin xyz="0.02226 -0.02707 -0.11482" rpy="-1.570796327 0.649262481663582 -1.38614049188413"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="1.51" effort="2" velocity="1"/>
  </joint>
  <link name="j2s7s300_link_finger_tip_2">
    <visual>
      <geometry><mesh filename="meshes/finger_distal.obj"/></geometry>
      <material name="jaco_finger"/>
    </visual>
    <!-- distal phalanx -->
    <collision>
      <origin xyz="0.02 -0.0005 0" rpy="0 0 0"/>
      <geometry><box size="0.048 0.011 0.021"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0.022 0 0" rpy="0 0 0"/>
      <mass value="0.01"/>
      <inertia ixx="7.8999684e-07" ixy="0" ixz="0" iyy="7.8999684e-07" iyz="0" izz="8e-08"/>
    </inertial>
  </link>
  <joint name="j2s7s300_joint_finger_tip_2" type="fixed">
    <parent link="j2s7s300_link_finger_2"/>
    <child link="j2s7s300_link_finger_tip_2"/>
    <origin xyz="0.044 -0.003 0" rpy="0 0 0"/>
  </joint>
  <link name="j2s7s300_link_finger_3">
    <visual>
      <geometry><mesh filename="meshes/finger_proximal.obj"/></geometry>
      <material name="jaco_finger"/>
    </visual>
    <!-- proximal phalanx -->
    <collision>
      <origin xyz="0.021 -0.00105 0" rpy="0 0 0"/>
      <geometry><box size="0.054 0.0131 0.023"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0.022 0 0" rpy="0 0 0"/>
      <mass value="0.01"/>
      <inertia ixx="7.8999684e-07" ixy="0" ixz="0" iyy="7.8999684e-07" iyz="0" izz="8e-08"/>
    </inertial>
  </link>
  <joint name="j2s7s300_joint_finger_3" type="revolute">
    <parent link="j2s7s300_link_7"/>
    <child link="j2s7s300_link_finger_3"/>
    <origin xyz="-0.02226 -0.02707 -0.11482" rpy="-1.570796327 0.649262481663582 -1.75545216211587"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="1.51" effort="2" velocity="1"/>
  </joint>
  <link name="j2s7s300_link_finger_tip_3">
    <visual>
      <geometry><mesh filename="meshes/finger_distal.obj"/></geometry>
      <material name="jaco_finger"/>
    </visual>
    <!-- distal phalanx -->
    <collision>
      <origin xyz="0.02 -0.0005 0" rpy="0 0 0"/>
      <geometry><box size="0.048 0.011 0.021"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0.022 0 0" rpy="0 0 0"/>
      <mass value="0.01"/>
      <inertia ixx="7.8999684e-07" ixy="0" ixz="0" iyy="7.8999684e-07" iyz="0" izz="8e-08"/>
    </inertial>
  </link>
  <joint name="j2s7s300_joint_finger_tip_3" type="fixed">
    <parent link="j2s7s300_link_finger_3"/>
    <child link="j2s7s300_link_finger_tip_3"/>
    <origin xyz="0.044 -0.003 0" rpy="0 0 0"/>
  </joint>
</robot>
