# KVP additions to katana_robotino.urdf that URDF cannot express (read by kvp_motion's loader).
# Acceleration limits (rad/s^2): the public description has none; these are KVP's choice,
# conservative for the Katana's harmonic drives.
joint_limits:
  katana_motor1_pan_joint: {max_acceleration: 2.0}
  katana_motor2_lift_joint: {max_acceleration: 1.5}
  katana_motor3_lift_joint: {max_acceleration: 1.5}
  katana_motor4_lift_joint: {max_acceleration: 2.0}
  katana_motor5_wrist_roll_joint: {max_acceleration: 2.0}
  katana_r_finger_joint: {max_acceleration: 1.0}
  katana_l_finger_joint: {max_acceleration: 1.0}
# Kinematic chains by name: from base link to tip link (the tip frame is the IK target).
chains:
  arm: {base: katana_base_link, tip: katana_gripper_tool_frame}
  camera: {base: base_link, tip: camera_optical_frame}
# The mobile base: its pose in the world X_WB is an SE(2) pose (x, y, yaw) of this link.
mobile_base: base_link
# Link pairs never checked against each other beyond the adjacent ones (which are always
# skipped): the fingers touch when the gripper closes.
disable_collisions:
  - [katana_r_finger_link, katana_l_finger_link]
