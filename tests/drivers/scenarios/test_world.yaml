# Test world of tests/drivers: one robot "r1" with every role, two cups (one spillable), two
# locations, and one injected fault (the first execution of `faulty`).
name: test_world
locations:
  - {name: l1, pose: [1.0, 0.0, 0.0]}
  - {name: l2, pose: [3.0, 2.0, 0.5], yaw: 1.5707963267948966}
  - {name: shelf, pose: [2.0, 0.0, 0.8]}
objects:
  - {id: cup_full, type: container, at: l1, hidden: {spillable: "true", weight: "0.4"}}
  - {id: cup_empty, type: container, pose: [1.2, 0.0, 0.0], attributes: {color: white},
     hidden: {spillable: "false", weight: "0.1"}}
robots:
  - {id: r1, base_pose: [0.0, 0.0, 0.0], joints: {j1: 0.0, j2: 0.5}}
actions:
  move:      {role: base, effect: move_base, location_arg: 0, standoff: 0.5, duration: 2.0}
  longMove:  {role: base, effect: move_base, location_arg: 0, standoff: 0.5, duration: 120.0}
  noop:      {role: base, effect: none, duration: 0}
  pick:      {role: arm, effect: pick, object_arg: 0, duration: 0.4}
  place:     {role: arm, effect: place, object_arg: 0, location_arg: 1, duration: 0.4}
  faulty:    {role: arm, effect: none, duration: 1.0}
  sense:     {role: force_sensor, effect: sense_bool, object_arg: 0, attribute: spillable,
              duration: 0.2}
  weigh:     {role: force_sensor, effect: sense_value, object_arg: 0, attribute: weight,
              duration: 0.2}
faults:
  - {action: faulty, execution: 1, reason: "test fault: motor overcurrent", at: 0.5}
