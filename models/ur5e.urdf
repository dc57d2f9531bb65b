<?xml version="1.0"?>
<!--
  The UR5e of models/ur5e.xml written as a URDF, from the same figures (the MuJoCo Menagerie's
  universal_robots_ur5e at commit 1b428b08bb26ca6024e7b21e8ff21a59f847eb87 for the body frames,
  axes, ranges and inertials; Universal Robots' published limits as <limit effort velocity>;
  the friction assumptions of models/ur5e.xml as <dynamics friction damping>; the bent nozzle
  as a fixed link). No geometry: contact is off and the masses are the inertials.
  What a URDF cannot say (task, Sigma, start, the hand site, servo gains, armature) is in its
  sidecar, ur5e.urdf.toml. Generated once; body quaternions written as roll/pitch/yaw.
-->
<robot name="ur5e_nozzle">
  <link name="ur5e_root">
  </link>
  <link name="base">
    <inertial>
      <origin xyz="0.0 0.0 0.0" rpy="0.0 -0.0 0.0"/>
      <mass value="4.0"/>
      <inertia ixx="0.00443333156" ixy="0" ixz="0" iyy="0.00443333156" iyz="0" izz="0.0072"/>
    </inertial>
  </link>
  <link name="shoulder_link">
    <inertial>
      <origin xyz="0.0 0.0 0.0" rpy="0.0 -0.0 0.0"/>
      <mass value="3.7"/>
      <inertia ixx="0.0102675" ixy="0" ixz="0" iyy="0.0102675" iyz="0" izz="0.00666"/>
    </inertial>
  </link>
  <link name="upper_arm_link">
    <inertial>
      <origin xyz="0.0 0.0 0.2125" rpy="0.0 -0.0 0.0"/>
      <mass value="8.393"/>
      <inertia ixx="0.133886" ixy="0" ixz="0" iyy="0.133886" iyz="0" izz="0.0151074"/>
    </inertial>
  </link>
  <link name="forearm_link">
    <inertial>
      <origin xyz="0.0 0.0 0.196" rpy="0.0 -0.0 0.0"/>
      <mass value="2.275"/>
      <inertia ixx="0.0311796" ixy="0" ixz="0" iyy="0.0311796" iyz="0" izz="0.004095"/>
    </inertial>
  </link>
  <link name="wrist_1_link">
    <inertial>
      <origin xyz="0.0 0.127 0.0" rpy="0.0 -0.0 0.0"/>
      <mass value="1.219"/>
      <inertia ixx="0.0025599" ixy="0" ixz="0" iyy="0.0025599" iyz="0" izz="0.0021942"/>
    </inertial>
  </link>
  <link name="wrist_2_link">
    <inertial>
      <origin xyz="0.0 0.0 0.1" rpy="0.0 -0.0 0.0"/>
      <mass value="1.219"/>
      <inertia ixx="0.0025599" ixy="0" ixz="0" iyy="0.0025599" iyz="0" izz="0.0021942"/>
    </inertial>
  </link>
  <link name="wrist_3_link">
    <inertial>
      <origin xyz="0.0 0.0771683 0.0" rpy="0.0 -0.0 1.5707963267948963"/>
      <mass value="0.1889"/>
      <inertia ixx="0.000132134" ixy="0" ixz="0" iyy="9.90863e-05" iyz="0" izz="9.90863e-05"/>
    </inertial>
  </link>
  <link name="nozzle">
    <inertial>
      <origin xyz="0.035355 0.0 0.035355" rpy="0.0 -0.0 0.0"/>
      <mass value="0.2"/>
      <inertia ixx="9.0833e-05" ixy="0" ixz="-8.0833e-05" iyy="0.00017167" iyz="0" izz="9.0833e-05"/>
    </inertial>
  </link>
  <joint name="base_mount" type="fixed">
    <parent link="ur5e_root"/>
    <child link="base"/>
    <origin xyz="0.0 0.0 0.0" rpy="0.0 -0.0 1.5707963267948963"/>
  </joint>
  <joint name="shoulder_pan_joint" type="revolute">
    <parent link="base"/>
    <child link="shoulder_link"/>
    <origin xyz="0.0 0.0 0.163" rpy="0.0 -0.0 0.0"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit lower="-6.28319" upper="6.28319" effort="150" velocity="3.141593"/>
    <dynamics damping="0.955" friction="3.0"/>
  </joint>
  <joint name="shoulder_lift_joint" type="revolute">
    <parent link="shoulder_link"/>
    <child link="upper_arm_link"/>
    <origin xyz="0.0 0.138 0.0" rpy="0.0 1.5707963057214724 0.0"/>
    <axis xyz="0.0 1.0 0.0"/>
    <limit lower="-6.28319" upper="6.28319" effort="150" velocity="3.141593"/>
    <dynamics damping="0.955" friction="3.0"/>
  </joint>
  <joint name="elbow_joint" type="revolute">
    <parent link="upper_arm_link"/>
    <child link="forearm_link"/>
    <origin xyz="0.0 -0.131 0.425" rpy="0.0 -0.0 0.0"/>
    <axis xyz="0.0 1.0 0.0"/>
    <limit lower="-3.1415" upper="3.1415" effort="150" velocity="3.141593"/>
    <dynamics damping="0.955" friction="3.0"/>
  </joint>
  <joint name="wrist_1_joint" type="revolute">
    <parent link="forearm_link"/>
    <child link="wrist_1_link"/>
    <origin xyz="0.0 0.0 0.392" rpy="0.0 1.5707963057214724 0.0"/>
    <axis xyz="0.0 1.0 0.0"/>
    <limit lower="-6.28319" upper="6.28319" effort="28" velocity="3.141593"/>
    <dynamics damping="0.178" friction="0.56"/>
  </joint>
  <joint name="wrist_2_joint" type="revolute">
    <parent link="wrist_1_link"/>
    <child link="wrist_2_link"/>
    <origin xyz="0.0 0.127 0.0" rpy="0.0 -0.0 0.0"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit lower="-6.28319" upper="6.28319" effort="28" velocity="3.141593"/>
    <dynamics damping="0.178" friction="0.56"/>
  </joint>
  <joint name="wrist_3_joint" type="revolute">
    <parent link="wrist_2_link"/>
    <child link="wrist_3_link"/>
    <origin xyz="0.0 0.0 0.1" rpy="0.0 -0.0 0.0"/>
    <axis xyz="0.0 1.0 0.0"/>
    <limit lower="-6.28319" upper="6.28319" effort="28" velocity="3.141593"/>
    <dynamics damping="0.178" friction="0.56"/>
  </joint>
  <joint name="nozzle_mount" type="fixed">
    <parent link="wrist_3_link"/>
    <child link="nozzle"/>
    <origin xyz="0.0 0.1 0.0" rpy="-1.5707963267948963 0.0 0.0"/>
  </joint>
</robot>
