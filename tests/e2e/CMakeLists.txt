# End-to-end: real server, simulator and agent processes over loopback DDS.
# secured_test.cc: the scenarios again under DDS Security (tests/security/secured_deployment.h).
add_executable(kvp_e2e_tests e2e_test.cc secured_test.cc)
target_include_directories(kvp_e2e_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/security)
target_link_libraries(kvp_e2e_tests PRIVATE kvp_client kvp_idl kvp_test_support GTest::gtest_main)
target_compile_definitions(kvp_e2e_tests PRIVATE
  KVP_DEPLOY_DIR="${PROJECT_SOURCE_DIR}/deploy"
  KVP_SERVER_BIN="$<TARGET_FILE:kvp-server>"
  KVP_SIM_BIN="$<TARGET_FILE:kvp-sim>"
  KVP_AGENT_BIN="$<TARGET_FILE:kvp-agent>")
add_dependencies(kvp_e2e_tests kvp-server kvp-sim kvp-agent)
kvp_warnings(kvp_e2e_tests)
kvp_discover_tests(kvp_e2e_tests LABELS integration e2e TIMEOUT 180)
