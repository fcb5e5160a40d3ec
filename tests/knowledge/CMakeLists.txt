add_executable(kvp_knowledge_tests
  language_test.cc
  planner_test.cc
  semantics_test.cc
  plan_tree_test.cc
  task_api_test.cc
  cli_test.cc
  kx_reuse_test.cc
  validator_dag_test.cc
  explain_test.cc
  stacking_random_test.cc
  stacking_scale_test.cc
  role_ranks_test.cc
  plan_shortcut_test.cc
  goal_agenda_test.cc
  stacking_deadlocks_test.cc
  ${PROJECT_SOURCE_DIR}/tests/bench/knowledge/stacking_families.cc
  ${PROJECT_SOURCE_DIR}/tests/bench/knowledge/stacking_deadlocks.cc
  ${PROJECT_SOURCE_DIR}/tests/bench/knowledge/stacking_event_graph.cc
)
# stacking_random_test.cc and stacking_deadlocks_test.cc use the benchmark's stack generator,
# exhaustive optimum and deadlock optimum.
target_include_directories(kvp_knowledge_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/bench/knowledge)
find_package(nlohmann_json REQUIRED)
target_link_libraries(kvp_knowledge_tests PRIVATE kvp_knowledge kvp_test_support
                      GTest::gtest_main nlohmann_json::nlohmann_json)
add_dependencies(kvp_knowledge_tests kvp-plan)
target_compile_definitions(kvp_knowledge_tests PRIVATE
  KVP_DOMAINS_DIR="${PROJECT_SOURCE_DIR}/deploy/domains"
  KVP_PLAN_BIN="$<TARGET_FILE:kvp-plan>")
kvp_warnings(kvp_knowledge_tests)
# gtest_discover_tests(... PROPERTIES LABELS "unit;knowledge") splits the list (CMake 3.25),
# leaving only "unit": the labels are set after discovery by an include file instead.
gtest_discover_tests(kvp_knowledge_tests TEST_LIST kvp_knowledge_test_names)
# Suites named *Slow (100-block stacks: seconds on a loaded box) are `slow`, not `unit`.
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/kvp_knowledge_labels.cmake
  "foreach(t IN LISTS kvp_knowledge_test_names)\n"
  "  if(t MATCHES \"^[A-Za-z]*Slow\\\\.\")\n"
  "    set_tests_properties(\"\${t}\" PROPERTIES LABELS \"slow;knowledge\")\n"
  "  else()\n"
  "    set_tests_properties(\"\${t}\" PROPERTIES LABELS \"unit;knowledge\")\n"
  "  endif()\n"
  "endforeach()\n")
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES
  ${CMAKE_CURRENT_BINARY_DIR}/kvp_knowledge_labels.cmake)
