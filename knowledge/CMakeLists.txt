# kvp_knowledge: the PKS-style language, grounded tasks, knowledge states, the contingent
# planner, plan trees and the plan validator (see knowledge/README.md). Standard library + fmt.
add_library(kvp_knowledge
  error.cc
  lexer.cc
  parser.cc
  compile.cc
  task.cc
  state.cc
  semantics.cc
  extern_oracle.cc
  relaxation.cc
  goal_agenda.cc
  planner.cc
  plan_tree.cc
  validator.cc
)
target_link_libraries(kvp_knowledge PUBLIC fmt::fmt)
kvp_warnings(kvp_knowledge)
kvp_expose_headers(kvp_knowledge knowledge)

# kvp-plan: the command-line planner (CLI11 only here; the library stays std + fmt).
add_executable(kvp-plan tools/kvp_plan.cc)
target_link_libraries(kvp-plan PRIVATE kvp_knowledge)
kvp_warnings(kvp-plan)

# libFuzzer target for the parser (clang only, on request): see knowledge/README.md.
if(KVP_FUZZ AND CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  add_executable(kvp_knowledge_parser_fuzz fuzz/parser_fuzz.cc)
  target_compile_options(kvp_knowledge_parser_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(kvp_knowledge_parser_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(kvp_knowledge_parser_fuzz PRIVATE kvp_knowledge)
endif()

# The contingent PDDL front end (kvp_pddl) builds on kvp_knowledge.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/pddl/CMakeLists.txt)
  add_subdirectory(pddl)
endif()
