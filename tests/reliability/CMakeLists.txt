# Reliability on real processes (issue 12): exactly-once execution under restarts, loss and
# adversarial input. kvp_fleet is the deployment fixture, shared with the loss benchmark.
find_package(nlohmann_json REQUIRED)

add_library(kvp_fleet STATIC fleet.cc)
target_link_libraries(kvp_fleet PUBLIC kvp_client kvp_idl kvp_test_support
  PRIVATE nlohmann_json::nlohmann_json)
target_include_directories(kvp_fleet PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(kvp_fleet PUBLIC
  KVP_DEPLOY_DIR="${PROJECT_SOURCE_DIR}/deploy"
  KVP_SERVER_BIN="$<TARGET_FILE:kvp-server>"
  KVP_SIM_BIN="$<TARGET_FILE:kvp-sim>"
  KVP_AGENT_BIN="$<TARGET_FILE:kvp-agent>"
  KVP_CLI_BIN="$<TARGET_FILE:kvp>")
add_dependencies(kvp_fleet kvp-server kvp-sim kvp-agent kvp)
kvp_warnings(kvp_fleet)

add_executable(kvp_reliability_tests exactly_once_test.cc)
target_link_libraries(kvp_reliability_tests PRIVATE kvp_fleet GTest::gtest_main)
kvp_warnings(kvp_reliability_tests)
kvp_discover_tests(kvp_reliability_tests LABELS integration reliability TIMEOUT 180)

# Standby servers (issue 14): takeover mid-step, resume from the journal.
add_executable(kvp_standby_tests standby_test.cc)
target_link_libraries(kvp_standby_tests PRIVATE kvp_fleet GTest::gtest_main)
kvp_warnings(kvp_standby_tests)
kvp_discover_tests(kvp_standby_tests LABELS integration reliability standby TIMEOUT 300)

# Repeated runs under loss: the soak test (label soak) and the loss benchmark share soak.cc.
add_library(kvp_soak STATIC soak.cc)
target_link_libraries(kvp_soak PUBLIC kvp_fleet)
kvp_warnings(kvp_soak)

add_executable(kvp_soak_tests soak_test.cc)
target_link_libraries(kvp_soak_tests PRIVATE kvp_soak GTest::gtest_main)
kvp_warnings(kvp_soak_tests)
kvp_discover_tests(kvp_soak_tests LABELS soak reliability slow TIMEOUT 900)
