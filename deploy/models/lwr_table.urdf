<?xml version="1.0"?>
<!--
  KVP force-sensing station: a 7-DoF light-weight arm (alternating roll/pitch axes, 0.40 m upper
  arm and forearm, in the style of the KUKA LBR iiwa 7 R800 whose public kinematic figures and
  position/velocity limits are used) with a wrist force/torque sensor and a parallel two-finger
  gripper, mounted on a fixed table. Written for KVP; collision geometry is KVP's own
  (cylinders and boxes).

  Frames: table_link is the robot base frame B (on the floor under the table, z up); the table
  top is at z = 0.75 m. lwr_ft_sensor_link is the sensor's measurement frame (z along the
  flange normal). lwr_tool_frame has z along the approach direction, at the fingertip centre.
  Units: metres, radians, seconds. Acceleration limits, the arm chain and the collision pairs
  to skip are in lwr_table.kvp.yaml beside this file.
-->
<robot name="lwr_table">
  <link name="table_link">
    <collision name="top">
      <origin xyz="0 0 0.725" rpy="0 0 0"/>
      <geometry><box size="0.9 0.7 0.05"/></geometry>
    </collision>
    <collision name="legs">
      <origin xyz="0 0 0.35" rpy="0 0 0"/>
      <geometry><box size="0.5 0.4 0.7"/></geometry>
    </collision>
  </link>
  <joint name="lwr_mount_joint" type="fixed">
    <parent link="table_link"/>
    <child link="lwr_link_0"/>
    <origin xyz="-0.3 0 0.75" rpy="0 0 0"/>
  </joint>
  <link name="lwr_link_0">
    <collision name="body">
      <origin xyz="0 0 0.07875" rpy="0 0 0"/>
      <geometry><cylinder radius="0.07" length="0.1475"/></geometry>
    </collision>
  </link>
  <joint name="lwr_joint_1" type="revolute">
    <parent link="lwr_link_0"/>
    <child link="lwr_link_1"/>
    <origin xyz="0 0 0.1575" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.967060" upper="2.967060" velocity="1.483530" effort="100"/>
  </joint>
  <link name="lwr_link_1">
    <collision name="body">
      <origin xyz="0 0 0.09125" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.1625"/></geometry>
    </collision>
  </link>
  <joint name="lwr_joint_2" type="revolute">
    <parent link="lwr_link_1"/>
    <child link="lwr_link_2"/>
    <origin xyz="0 0 0.1825" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.094395" upper="2.094395" velocity="1.483530" effort="100"/>
  </joint>
  <link name="lwr_link_2">
    <collision name="body">
      <origin xyz="0 0 0.10225" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.1845"/></geometry>
    </collision>
  </link>
  <joint name="lwr_joint_3" type="revolute">
    <parent link="lwr_link_2"/>
    <child link="lwr_link_3"/>
    <origin xyz="0 0 0.2045" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.967060" upper="2.967060" velocity="1.745329" effort="100"/>
  </joint>
  <link name="lwr_link_3">
    <collision name="body">
      <origin xyz="0 0 0.09775" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.1755"/></geometry>
    </collision>
  </link>
  <joint name="lwr_joint_4" type="revolute">
    <parent link="lwr_link_3"/>
    <child link="lwr_link_4"/>
    <origin xyz="0 0 0.1955" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-2.094395" upper="2.094395" velocity="1.308997" effort="100"/>
  </joint>
  <link name="lwr_link_4">
    <collision name="body">
      <origin xyz="0 0 0.10775" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.1955"/></geometry>
    </collision>
  </link>
  <joint name="lwr_joint_5" type="revolute">
    <parent link="lwr_link_4"/>
    <child link="lwr_link_5"/>
    <origin xyz="0 0 0.2155" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.967060" upper="2.967060" velocity="2.268928" effort="100"/>
  </joint>
  <link name="lwr_link_5">
    <collision name="body">
      <origin xyz="0 0 0.09225" rpy="0 0 0"/>
      <geometry><cylinder radius="0.05" length="0.1645"/></geometry>
    </collision>
  </link>
  <joint name="lwr_joint_6" type="revolute">
    <parent link="lwr_link_5"/>
    <child link="lwr_link_6"/>
    <origin xyz="0 0 0.1845" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.094395" upper="2.094395" velocity="2.356194" effort="100"/>
  </joint>
  <link name="lwr_link_6">
    <collision name="body">
      <origin xyz="0 0 0.04050" rpy="0 0 0"/>
      <geometry><cylinder radius="0.05" length="0.0610"/></geometry>
    </collision>
  </link>
  <joint name="lwr_joint_7" type="revolute">
    <parent link="lwr_link_6"/>
    <child link="lwr_link_7"/>
    <origin xyz="0 0 0.081" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.054326" upper="3.054326" velocity="2.356194" effort="100"/>
  </joint>
  <link name="lwr_link_7">
    <collision name="body">
      <origin xyz="0 0 0.02250" rpy="0 0 0"/>
      <geometry><cylinder radius="0.05" length="0.0250"/></geometry>
    </collision>
  </link>
  <!-- Flange 0.045 m beyond joint 7; the F/T sensor sits on it. -->
  <joint name="lwr_ft_sensor_joint" type="fixed">
    <parent link="lwr_link_7"/>
    <child link="lwr_ft_sensor_link"/>
    <origin xyz="0 0 0.045" rpy="0 0 0"/>
  </joint>
  <link name="lwr_ft_sensor_link">
    <collision name="sensor">
      <origin xyz="0 0 0.0175" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.035"/></geometry>
    </collision>
  </link>
  <joint name="lwr_gripper_joint" type="fixed">
    <parent link="lwr_ft_sensor_link"/>
    <child link="lwr_gripper_link"/>
    <origin xyz="0 0 0.035" rpy="0 0 0"/>
  </joint>
  <link name="lwr_gripper_link">
    <collision name="palm">
      <origin xyz="0 0 0.03" rpy="0 0 0"/>
      <geometry><box size="0.06 0.12 0.06"/></geometry>
    </collision>
  </link>
  <!-- Parallel gripper: each finger slides 0..0.04 m outward from the centre line. -->
  <joint name="lwr_finger_left_joint" type="prismatic">
    <parent link="lwr_gripper_link"/>
    <child link="lwr_finger_left_link"/>
    <origin xyz="0 0.008 0.06" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="0.04" velocity="0.1" effort="70"/>
  </joint>
  <link name="lwr_finger_left_link">
    <collision name="finger">
      <origin xyz="0 0.005 0.025" rpy="0 0 0"/>
      <geometry><box size="0.02 0.01 0.05"/></geometry>
    </collision>
  </link>
  <joint name="lwr_finger_right_joint" type="prismatic">
    <parent link="lwr_gripper_link"/>
    <child link="lwr_finger_right_link"/>
    <origin xyz="0 -0.008 0.06" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.04" velocity="0.1" effort="70"/>
  </joint>
  <link name="lwr_finger_right_link">
    <collision name="finger">
      <origin xyz="0 -0.005 0.025" rpy="0 0 0"/>
      <geometry><box size="0.02 0.01 0.05"/></geometry>
    </collision>
  </link>
  <joint name="lwr_tool_frame_joint" type="fixed">
    <parent link="lwr_gripper_link"/>
    <child link="lwr_tool_frame"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
  </joint>
  <link name="lwr_tool_frame"/>
</robot>
