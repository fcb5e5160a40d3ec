# KVP additions to lwr_table.urdf that URDF cannot express (read by kvp_motion's loader).
# Acceleration limits (rad/s^2, m/s^2 for the fingers): KVP's choice.
joint_limits:
  lwr_joint_1: {max_acceleration: 3.0}
  lwr_joint_2: {max_acceleration: 3.0}
  lwr_joint_3: {max_acceleration: 3.0}
  lwr_joint_4: {max_acceleration: 3.0}
  lwr_joint_5: {max_acceleration: 4.0}
  lwr_joint_6: {max_acceleration: 4.0}
  lwr_joint_7: {max_acceleration: 4.0}
  lwr_finger_left_joint: {max_acceleration: 0.5}
  lwr_finger_right_joint: {max_acceleration: 0.5}
chains:
  arm: {base: lwr_link_0, tip: lwr_tool_frame}
  # Wrench measurement frame: forces measured in lwr_ft_sensor_link.
  ft_sensor: {base: lwr_link_0, tip: lwr_ft_sensor_link}
disable_collisions:
  # Short wrist links: the cylinders of links 5 and 7 overlap near joint 6 at large bends,
  # where the real arm's spherical wrist does not.
  - [lwr_link_5, lwr_link_7]
  - [lwr_link_5, lwr_ft_sensor_link]
  - [lwr_finger_left_link, lwr_finger_right_link]
