<?xml version="1.0"?>
<!--
  KVP mobile manipulator: a Katana 450-style 5-DoF arm with a two-finger gripper on a
  Robotino-style omnidirectional base, written for KVP (not a copy of a vendor description).

  Kinematic figures (link lengths, joint axes, position and velocity limits) follow the public
  Katana 450 description (uos/katana_driver, katana_450_6m90b: base height 0.2015 m, links 0.19,
  0.139, 0.1473, tool 0.1505 m) with the joint frames re-expressed without the vendor's frame
  flips: every joint frame here is parallel to its parent's at zero. The base radius follows the
  public Robotino description (0.18 m). Collision geometry is KVP's own: primitives only.

  Frames: base_link is the robot base frame B (on the floor, x forward, z up); its pose in the
  world, X_WB, is an SE(2) pose (x, y, yaw) given by the motion layer, not a URDF joint.
  The arm's tool frame katana_gripper_tool_frame has z along the approach direction.
  Units: metres, radians, seconds (URDF convention). Acceleration limits, the arm chain and
  the collision pairs to skip are in katana_robotino.kvp.yaml beside this file.
-->
<robot name="katana_robotino">
  <!-- Robotino-style base: body, top plate, camera mast. -->
  <link name="base_link">
    <collision name="body">
      <origin xyz="0 0 0.11" rpy="0 0 0"/>
      <geometry><cylinder radius="0.185" length="0.2"/></geometry>
    </collision>
  </link>

  <joint name="camera_mast_joint" type="fixed">
    <parent link="base_link"/>
    <child link="camera_mast_link"/>
    <origin xyz="-0.13 0 0.21" rpy="0 0 0"/>
  </joint>
  <link name="camera_mast_link">
    <collision name="mast">
      <origin xyz="0 0 0.19" rpy="0 0 0"/>
      <geometry><box size="0.03 0.03 0.38"/></geometry>
    </collision>
  </link>

  <!-- Camera for perception, looking forward over the arm, pitched 0.45 rad down (with a 1.0 rad
       vertical field of view it sees from 0.95 rad below to 0.05 rad above the horizon). -->
  <joint name="camera_joint" type="fixed">
    <parent link="camera_mast_link"/>
    <child link="camera_link"/>
    <origin xyz="0.03 0 0.40" rpy="0 0.45 0"/>
  </joint>
  <link name="camera_link">
    <collision name="housing">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.04 0.18 0.04"/></geometry>
    </collision>
  </link>
  <!-- Optical frame: z along the line of sight, x right, y down (camera convention). -->
  <joint name="camera_optical_joint" type="fixed">
    <parent link="camera_link"/>
    <child link="camera_optical_frame"/>
    <origin xyz="0.02 0 0" rpy="-1.5707963267948966 0 -1.5707963267948966"/>
  </joint>
  <link name="camera_optical_frame"/>

  <!-- Katana-style arm mounted at the front of the top plate. -->
  <joint name="katana_mount_joint" type="fixed">
    <parent link="base_link"/>
    <child link="katana_base_link"/>
    <origin xyz="0.09 0 0.21" rpy="0 0 0"/>
  </joint>
  <link name="katana_base_link">
    <collision name="base_column">
      <origin xyz="0 0 0.085" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.17"/></geometry>
    </collision>
  </link>

  <!-- Joint 1: pan about the vertical axis. -->
  <joint name="katana_motor1_pan_joint" type="revolute">
    <parent link="katana_base_link"/>
    <child link="katana_motor1_pan_link"/>
    <origin xyz="0 0 0.2015" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.025528" upper="2.891097" velocity="2.208932" effort="1.5"/>
  </joint>
  <link name="katana_motor1_pan_link">
    <collision name="shoulder">
      <origin xyz="0 0 -0.012" rpy="0 0 0"/>
      <geometry><box size="0.07 0.09 0.045"/></geometry>
    </collision>
  </link>

  <!-- Joint 2: shoulder lift; at zero the upper arm is horizontal along x, positive lifts it. -->
  <joint name="katana_motor2_lift_joint" type="revolute">
    <parent link="katana_motor1_pan_link"/>
    <child link="katana_motor2_lift_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.135228" upper="2.168572" velocity="1.190799" effort="0.6"/>
  </joint>
  <link name="katana_motor2_lift_link">
    <collision name="upper_arm">
      <origin xyz="0.095 0 0" rpy="0 0 0"/>
      <geometry><box size="0.15 0.05 0.045"/></geometry>
    </collision>
  </link>

  <!-- Joint 3: elbow. -->
  <joint name="katana_motor3_lift_joint" type="revolute">
    <parent link="katana_motor2_lift_link"/>
    <child link="katana_motor3_lift_link"/>
    <origin xyz="0.19 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-2.221804" upper="2.054223" velocity="1.190799" effort="0.25"/>
  </joint>
  <link name="katana_motor3_lift_link">
    <collision name="forearm">
      <origin xyz="0.0695 0 0" rpy="0 0 0"/>
      <geometry><box size="0.10 0.045 0.04"/></geometry>
    </collision>
  </link>

  <!-- Joint 4: wrist lift (the vendor frame is flipped about x, so the axis is +y here). -->
  <joint name="katana_motor4_lift_joint" type="revolute">
    <parent link="katana_motor3_lift_link"/>
    <child link="katana_motor4_lift_link"/>
    <origin xyz="0.139 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.033309" upper="1.876133" velocity="2.208932" effort="0.1"/>
  </joint>
  <link name="katana_motor4_lift_link">
    <collision name="wrist">
      <origin xyz="0.07 0 0" rpy="0 0 0"/>
      <geometry><box size="0.10 0.045 0.04"/></geometry>
    </collision>
  </link>

  <!-- Joint 5: wrist roll about the arm's last axis. -->
  <joint name="katana_motor5_wrist_roll_joint" type="revolute">
    <parent link="katana_motor4_lift_link"/>
    <child link="katana_motor5_wrist_roll_link"/>
    <origin xyz="0.1473 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-2.993240" upper="2.870985" velocity="2.208932" effort="0.01"/>
  </joint>
  <link name="katana_motor5_wrist_roll_link">
    <collision name="roll_housing">
      <origin xyz="0.022 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.03" length="0.044"/></geometry>
    </collision>
  </link>

  <joint name="katana_gripper_joint" type="fixed">
    <parent link="katana_motor5_wrist_roll_link"/>
    <child link="katana_gripper_link"/>
    <origin xyz="0.0323 0 0" rpy="0 0 0"/>
  </joint>
  <link name="katana_gripper_link">
    <collision name="palm">
      <origin xyz="0.022 0 0" rpy="0 0 0"/>
      <geometry><box size="0.03 0.07 0.035"/></geometry>
    </collision>
  </link>

  <!-- Fingers: revolute, closing towards the approach axis; positive opens. -->
  <joint name="katana_r_finger_joint" type="revolute">
    <parent link="katana_gripper_link"/>
    <child link="katana_r_finger_link"/>
    <origin xyz="0.037 -0.022 0" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-0.44" upper="0.30" velocity="0.718834" effort="0.5"/>
  </joint>
  <link name="katana_r_finger_link">
    <collision name="finger">
      <origin xyz="0.04 0 0" rpy="0 0 0"/>
      <geometry><box size="0.08 0.012 0.02"/></geometry>
    </collision>
  </link>
  <joint name="katana_l_finger_joint" type="revolute">
    <parent link="katana_gripper_link"/>
    <child link="katana_l_finger_link"/>
    <origin xyz="0.037 0.022 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.44" upper="0.30" velocity="0.718834" effort="0.5"/>
  </joint>
  <link name="katana_l_finger_link">
    <collision name="finger">
      <origin xyz="0.04 0 0" rpy="0 0 0"/>
      <geometry><box size="0.08 0.012 0.02"/></geometry>
    </collision>
  </link>

  <!-- Tool frame: the grasp point between the fingertips, z along the approach direction. -->
  <joint name="katana_gripper_tool_frame_joint" type="fixed">
    <parent link="katana_motor5_wrist_roll_link"/>
    <child link="katana_gripper_tool_frame"/>
    <origin xyz="0.1505 0 0" rpy="0 1.5707963267948966 0"/>
  </joint>
  <link name="katana_gripper_tool_frame"/>
</robot>
