add_executable(kvp_pddl_tests
  and_or_limit_test.cc
  belief_search_test.cc
  closure_reuse_test.cc
  lasting_goals_test.cc
  depth_limit_test.cc
  dot_reader_test.cc
  errors_test.cc
  ff_queue_test.cc
  gpt_form_test.cc
  grounder_test.cc
  inference_closure_test.cc
  no_overclaim_test.cc
  initial_states_test.cc
  parser_test.cc
  planner_integration_test.cc
  solve_test.cc
  suite_test.cc
  translate_test.cc
  validator_test.cc
)
find_package(nlohmann_json REQUIRED)
target_link_libraries(kvp_pddl_tests PRIVATE kvp_pddl kvp_test_support GTest::gtest_main
                                             nlohmann_json::nlohmann_json)
target_compile_definitions(kvp_pddl_tests PRIVATE
  KVP_PDDL_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
  KVP_SHARED_DATA="${PROJECT_SOURCE_DIR}/../shared/data")
kvp_warnings(kvp_pddl_tests)
# gtest_discover_tests(... PROPERTIES LABELS "unit;pddl") splits the list, leaving only
# "unit" (CMake 3.25); so the labels are set after discovery by an include file of our own.
gtest_discover_tests(kvp_pddl_tests TEST_LIST kvp_pddl_test_names)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/kvp_pddl_labels.cmake
  "foreach(t IN LISTS kvp_pddl_test_names)\n"
  "  set_tests_properties(\"\${t}\" PROPERTIES LABELS \"unit;pddl\")\n"
  "endforeach()\n")
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES
  ${CMAKE_CURRENT_BINARY_DIR}/kvp_pddl_labels.cmake)

# kvp-plan on PDDL as a process: limits (time, memory), statuses, exit codes. A few seconds
# per test on the suite's hardest instances, so labelled slow.
add_executable(kvp_pddl_cli_tests cli_limits_test.cc)
target_link_libraries(kvp_pddl_cli_tests PRIVATE GTest::gtest_main nlohmann_json::nlohmann_json)
target_compile_definitions(kvp_pddl_cli_tests PRIVATE
  KVP_PDDL_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
  KVP_SHARED_DATA="${PROJECT_SOURCE_DIR}/../shared/data"
  KVP_PLAN_BIN="$<TARGET_FILE:kvp-plan>")
add_dependencies(kvp_pddl_cli_tests kvp-plan)
kvp_warnings(kvp_pddl_cli_tests)
gtest_discover_tests(kvp_pddl_cli_tests TEST_LIST kvp_pddl_cli_test_names)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/kvp_pddl_cli_labels.cmake
  "foreach(t IN LISTS kvp_pddl_cli_test_names)\n"
  "  set_tests_properties(\"\${t}\" PROPERTIES LABELS \"pddl;slow\")\n"
  "endforeach()\n")
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES
  ${CMAKE_CURRENT_BINARY_DIR}/kvp_pddl_cli_labels.cmake)
