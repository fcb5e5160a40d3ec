# kvp_pddl: the contingent PDDL front end (CLG dialect): parser, checker, grounder,
# plan-tree validator. See README.md.
add_library(kvp_pddl
  checker.cc
  error.cc
  lexer.cc
  load.cc
  parser.cc
  types.cc
)
target_link_libraries(kvp_pddl PUBLIC kvp_knowledge fmt::fmt)
kvp_warnings(kvp_pddl)
