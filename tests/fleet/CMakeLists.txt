# Fleets (issue 14): the dispatch policy without DDS (unit), and many robots on one domain in
# real processes. kvp_robot_fleet is the deployment fixture, shared with tests/bench/fleet.
find_package(nlohmann_json REQUIRED)

add_executable(kvp_fleet_unit_tests dispatch_test.cc)
target_link_libraries(kvp_fleet_unit_tests PRIVATE kvp_server GTest::gtest_main)
kvp_warnings(kvp_fleet_unit_tests)
kvp_discover_tests(kvp_fleet_unit_tests LABELS unit fleet)

add_library(kvp_robot_fleet STATIC robot_fleet.cc)
target_link_libraries(kvp_robot_fleet PUBLIC kvp_client kvp_idl kvp_test_support
  PRIVATE nlohmann_json::nlohmann_json)
target_include_directories(kvp_robot_fleet PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(kvp_robot_fleet PUBLIC
  KVP_DEPLOY_DIR="${PROJECT_SOURCE_DIR}/deploy"
  KVP_SERVER_BIN="$<TARGET_FILE:kvp-server>"
  KVP_SIM_BIN="$<TARGET_FILE:kvp-sim>"
  KVP_AGENT_BIN="$<TARGET_FILE:kvp-agent>"
  KVP_CLI_BIN="$<TARGET_FILE:kvp>")
add_dependencies(kvp_robot_fleet kvp-server kvp-sim kvp-agent kvp)
kvp_warnings(kvp_robot_fleet)

# The multi-role agent and dispatch with queues: a few processes, well under 30 s.
add_executable(kvp_fleet_tests fleet_dispatch_test.cc agent_roles_test.cc server_stall_test.cc)
target_link_libraries(kvp_fleet_tests PRIVATE kvp_robot_fleet GTest::gtest_main)
kvp_warnings(kvp_fleet_tests)
kvp_discover_tests(kvp_fleet_tests LABELS integration fleet TIMEOUT 300)

# Fleet50 starts 52 processes and runs 50 requests: over 30 s on two shared cores, so `slow`.
add_executable(kvp_fleet50_tests fleet50_test.cc)
target_link_libraries(kvp_fleet50_tests PRIVATE kvp_robot_fleet GTest::gtest_main)
kvp_warnings(kvp_fleet50_tests)
kvp_discover_tests(kvp_fleet50_tests LABELS integration fleet slow TIMEOUT 600)
