# Tests of geometry/util/ and of the strict reading of every configuration format built on it
# (server.yaml, scenarios, robot-model sidecars), plus the binaries refusing bad inputs.
add_executable(kvp_util_tests strict_inputs_test.cc yaml_walk.cc version_test.cc)
target_link_libraries(kvp_util_tests PRIVATE kvp_util kvp_server kvp_drivers_sim kvp_motion
                      kvp_version kvp_test_support GTest::gtest_main)
target_compile_definitions(kvp_util_tests PRIVATE
  KVP_DEPLOY_DIR="${PROJECT_SOURCE_DIR}/deploy"
  KVP_SERVER_BIN="$<TARGET_FILE:kvp-server>"
  KVP_AGENT_BIN="$<TARGET_FILE:kvp-agent>"
  KVP_BINARIES="kvp-server=$<TARGET_FILE:kvp-server>,kvp-plan=$<TARGET_FILE:kvp-plan>,kvp-scene=$<TARGET_FILE:kvp-scene>,kvp-agent=$<TARGET_FILE:kvp-agent>,kvp-sim=$<TARGET_FILE:kvp-sim>,kvp=$<TARGET_FILE:kvp>")
add_dependencies(kvp_util_tests kvp-server kvp-agent kvp-plan kvp-scene kvp-sim kvp)
kvp_warnings(kvp_util_tests)
kvp_discover_tests(kvp_util_tests LABELS unit util)
