# World of the step round-trip benchmark: one base agent whose `noop` does no work (zero
# duration, needs no simulator).
name: bench_world
robots:
  - {id: bench1, base_pose: [0, 0, 0]}
actions:
  noop: {role: base, effect: none, duration: 0}
