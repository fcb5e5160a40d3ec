# Tests of drivers/: the agent runtime's logic and the simulation without DDS (unit), and real
# kvp-sim / kvp-agent processes over loopback DDS (integration).
set(kvp_drivers_test_defs
  KVP_AGENT_EXE="$<TARGET_FILE:kvp-agent>"
  KVP_SIM_EXE="$<TARGET_FILE:kvp-sim>"
  KVP_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/deploy/scenarios"
  KVP_TEST_SCENARIO="${CMAKE_CURRENT_SOURCE_DIR}/scenarios/test_world.yaml")

add_executable(kvp_drivers_unit_tests ledger_test.cc sim_test.cc)
target_link_libraries(kvp_drivers_unit_tests PRIVATE kvp_drivers_sim GTest::gtest_main)
target_compile_definitions(kvp_drivers_unit_tests PRIVATE ${kvp_drivers_test_defs})
kvp_warnings(kvp_drivers_unit_tests)
kvp_discover_tests(kvp_drivers_unit_tests LABELS unit drivers TIMEOUT 60)

add_library(kvp_drivers_test_harness STATIC harness.cc)
target_link_libraries(kvp_drivers_test_harness PUBLIC kvp_idl kvp_test_support)
target_compile_definitions(kvp_drivers_test_harness PUBLIC ${kvp_drivers_test_defs})
target_include_directories(kvp_drivers_test_harness PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
kvp_warnings(kvp_drivers_test_harness)

add_executable(kvp_drivers_integration_tests agents_test.cc agent_inprocess_test.cc
  scenarios_test.cc)
target_link_libraries(kvp_drivers_integration_tests PRIVATE kvp_drivers kvp_drivers_test_harness
  GTest::gtest_main)
add_dependencies(kvp_drivers_integration_tests kvp-agent kvp-sim)
kvp_warnings(kvp_drivers_integration_tests)
kvp_discover_tests(kvp_drivers_integration_tests LABELS integration drivers TIMEOUT 120)
