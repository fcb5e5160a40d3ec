# kvp_pddl: the contingent PDDL front end (CLG dialect): parser, checker, grounder,
# plan-tree validator. See README.md.
add_library(kvp_pddl
  belief_search.cc
  checker.cc
  dot_reader.cc
  error.cc
  ground_task.cc
  grounder.cc
  grounder_construction.cc
  grounder_reachability.cc
  grounder_schemas.cc
  initial_states.cc
  lexer.cc
  load.cc
  parser.cc
  plan_tree.cc
  solve.cc
  translate.cc
  translate_actions.cc
  translate_constraints.cc
  translate_formulas.cc
  translate_init_clauses.cc
  translate_links.cc
  types.cc
  validator.cc
  watchdog.cc
)
target_link_libraries(kvp_pddl PUBLIC kvp_knowledge fmt::fmt Threads::Threads)
kvp_warnings(kvp_pddl)

# Command-line validator of DOT plans against PDDL (see README.md).
add_executable(kvp-pddl-validate tools/validate_main.cc)
target_link_libraries(kvp-pddl-validate PRIVATE kvp_pddl)
kvp_warnings(kvp-pddl-validate)

# Command-line solver: PDDL in, validated plan out (summary, --json or --dot).
add_executable(kvp-pddl-solve tools/solve_main.cc)
target_link_libraries(kvp-pddl-solve PRIVATE kvp_pddl)
kvp_warnings(kvp-pddl-solve)
