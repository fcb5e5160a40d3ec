# FORCE SENSING with a world change: deploy/scenarios/force_sensing.yaml, except that while the
# arm grasps its first container someone else moves c2 to the target table. The server sees c2
# there in the world state before the next step, which contradicts the plan's knowledge
# (c2 on source), and replans: c2 needs no moving any more.
# FORCE SENSING, 3 containers: the simulator's ground truth for deploy/domains/problems/force-03.kvp
# (c1, c2, c3 on table `source`, to be moved to table `target`). A 7-DoF LWR on a table, robot
# "lwr1", with a wrist force-torque sensor. Which containers are spillable (full) is hidden: only
# the force sensor's reading during `lift` reveals it, and the plan branches on it.
# Format: drivers/README.md. Action names are the domain's (deploy/domains/force_sensing.kvp).
name: force_sensing

locations:
  - {name: source, pose: [0.6, -0.4, 0.80]}   # table tops (z of a container's base)
  - {name: target, pose: [0.6, 0.4, 0.80]}

objects:
  - {id: c1, type: container, shape: "cylinder 0.04 0.12", pose: [0.60, -0.50, 0.80],
     hidden: {spillable: "true", weight: "0.35"}}
  - {id: c2, type: container, shape: "cylinder 0.04 0.12", pose: [0.60, -0.40, 0.80],
     hidden: {spillable: "false", weight: "0.05"}}
  - {id: c3, type: container, shape: "cylinder 0.04 0.12", pose: [0.60, -0.30, 0.80],
     hidden: {spillable: "true", weight: "0.30"}}

robots:
  - id: lwr1
    base_pose: [0.0, 0.0, 0.0]
    joints: {lwr_joint_1: 0.0, lwr_joint_2: 0.5, lwr_joint_3: 0.0, lwr_joint_4: -1.2,
             lwr_joint_5: 0.0, lwr_joint_6: 0.6, lwr_joint_7: 0.0}

# `lift` is executed by the force-sensor agent: the arm's lift is a short vertical motion, and
# the sensing outcome (spillable or not, from the weight) is the force sensor's. A deployment
# whose arm driver does the lift would map it to `arm` here.
actions:
  grasp:           {role: arm, effect: pick, object_arg: 0, duration: 2.0}
  lift:            {role: force_sensor, effect: lift, object_arg: 0, attribute: spillable,
                    height: 0.10, duration: 1.5}
  transferFast:    {role: arm, effect: transfer, object_arg: 0, location_arg: 2, height: 0.10,
                    duration: 2.0}
  transferUpright: {role: arm, effect: transfer, object_arg: 0, location_arg: 2, height: 0.10,
                    duration: 5.0}
  putDown:         {role: arm, effect: place, object_arg: 0, location_arg: 1, duration: 1.5}
  senseWeight:     {role: force_sensor, effect: sense_value, object_arg: 0, attribute: weight,
                    duration: 0.5}

faults:
  - {action: grasp, execution: 1, displace: c2, to: target}
