# MOBILE MANIPULATION, n = 3: the simulator's ground truth for deploy/domains/problems/stacking-03.kvp
# (init "T1:b1 P0:b2,b3", goal "P0:b1,b2,b3": the new block b1 goes to the bottom of the stack
# b2, b3 at P0). A Robotino base with a Katana arm, robot "robotino1". Format: drivers/README.md.
# Object and location names are the problem's; the action names are the domain's
# (deploy/domains/mobile_manipulation.kvp): if either changes, change this file, not the code.
name: mobile_manipulation

# Named locations (world frame, metres). Table P0 (a 0.10 m platform: top at z = 0.10) at x = 1.0, y = 0; table T1
# at x = 1.0, y = 1.0; parking places p_* on P0's left. Blocks are 0.05 m cubes: a location's
# pose is the centre of the block placed there. `yaw` is the direction a base approaches from
# (moveCloseTo stands the base `standoff` metres before the location along it).
locations:
  - {name: home, pose: [0.0, -1.0, 0.0]}
  - {name: s_b1, pose: [1.0, 1.0, 0.125]}    # on T1
  - {name: s_b2, pose: [1.0, 0.0, 0.125]}    # P0, on the table
  - {name: s_b3, pose: [1.0, 0.0, 0.175]}    # P0, on b2
  - {name: g_b1, pose: [1.0, 0.0, 0.125]}    # P0, on the table (overlaps s_b2)
  - {name: g_b2, pose: [1.0, 0.0, 0.175]}    # P0, on b1
  - {name: g_b3, pose: [1.0, 0.0, 0.225]}    # P0, on b2
  - {name: p_b1, pose: [1.0, -0.30, 0.125]}  # parking places on P0
  - {name: p_b2, pose: [1.0, -0.45, 0.125]}
  - {name: p_b3, pose: [1.0, -0.60, 0.125]}

# `attributes` are observable (in WorldState "simulator"); `hidden` only in "simulator/truth".
objects:
  - {id: b1, type: block, shape: "box 0.05 0.05 0.05", at: s_b1,
     attributes: {color: red}, hidden: {weight: "0.12"}}
  - {id: b2, type: block, shape: "box 0.05 0.05 0.05", at: s_b2,
     attributes: {color: green}, hidden: {weight: "0.10"}}
  - {id: b3, type: block, shape: "box 0.05 0.05 0.05", at: s_b3,
     attributes: {color: blue}, hidden: {weight: "0.10"}}

robots:
  - id: robotino1
    base_pose: [0.0, -1.5, 0.0]   # x, y (m), theta (rad)
    joints: {katana_motor1_pan_joint: 0.0, katana_motor2_lift_joint: 2.0,
             katana_motor3_lift_joint: -2.0, katana_motor4_lift_joint: -1.0,
             katana_motor5_wrist_roll_joint: 0.0}

# Domain action -> the agent role that executes it and its simulated effect. *_arg are indices
# into the action's arguments; durations are simulated seconds (a commanded trajectory's own
# duration takes precedence).
actions:
  moveCloseTo:            {role: base, effect: move_base, location_arg: 0, standoff: 0.5, duration: 4.0}
  pickUp:                 {role: arm, effect: pick, object_arg: 0, duration: 3.0}
  putDown:                {role: arm, effect: place, object_arg: 0, location_arg: 1, duration: 3.0}
  perceive:               {role: base, effect: observe, object_arg: 0, location_arg: 1, duration: 1.0}
  checkFreeSpaceOnTable:  {role: arm, effect: none, duration: 0.5}
  checkFreeSpaceOnObject: {role: arm, effect: none, duration: 0.5}

# Injected faults: none here (see mobile_manipulation_faulty.yaml).
faults: []
