# kvp-server configuration of the demo (format: server/shell/config.h).
dds:
  domain_id: 0
  config: ""              # empty: the embedded loopback configuration
workers: 2
default_time_limit: 10    # s per planning attempt
max_replans: 3
world_sources: [simulator]
robots: [robotino1, lwr1]
domains:
  - name: mobile_manipulation
    file: domains/mobile_manipulation.kvp
    # Externs answered by geometry: IK, collision, viewing cones and swept-checked arm motions
    # on the world the problem implies (server/core/geometric_oracle.h); plans carry the motions.
    geometry: {robot: models/katana_robotino.urdf}
    # What a goal-only request plans from (the demo's world: deploy/scenarios/*.yaml).
    standing_problem: domains/problems/stacking-03.kvp
    roles: {moveCloseTo: base, perceive: base, pickUp: arm, putDown: arm,
            checkFreeSpaceOnTable: arm, checkFreeSpaceOnObject: arm}
  - name: force_sensing
    file: domains/force_sensing.kvp
    standing_problem: domains/problems/force-03.kvp
    # A container the world state shows within 0.15 m of a table's location is on that table,
    # and one it shows held by the robot is held (the hand is then not empty): where that
    # contradicts what the plan assumes, the server replans before the next step, and a plan
    # starts from it (e.g. after an abort left a container in the hand).
    world_facts: {object_at: on, within: 0.15, held: holding, hand_empty: handEmpty}
    # lift is the force-sensor agent's: it lifts and weighs (see deploy/scenarios/force_sensing.yaml)
    roles: {grasp: arm, lift: force, transferFast: arm, transferUpright: arm, putDown: arm}
