# DDS Security (issue 13): a deployment from deploy/security/make-deployment.sh, real server,
# simulator and agent processes with their own identities, and outsiders against them.
add_executable(kvp_security_intruder intruder.cc)
target_link_libraries(kvp_security_intruder PRIVATE kvp_idl)
kvp_warnings(kvp_security_intruder)

add_executable(kvp_security_tests security_test.cc)
target_link_libraries(kvp_security_tests PRIVATE kvp_client kvp_idl kvp_test_support GTest::gtest_main)
target_compile_definitions(kvp_security_tests PRIVATE
  KVP_DEPLOY_DIR="${PROJECT_SOURCE_DIR}/deploy"
  KVP_SERVER_BIN="$<TARGET_FILE:kvp-server>"
  KVP_SIM_BIN="$<TARGET_FILE:kvp-sim>"
  KVP_AGENT_BIN="$<TARGET_FILE:kvp-agent>"
  KVP_INTRUDER_BIN="$<TARGET_FILE:kvp_security_intruder>")
add_dependencies(kvp_security_tests kvp-server kvp-sim kvp-agent kvp_security_intruder)
kvp_warnings(kvp_security_tests)
kvp_discover_tests(kvp_security_tests LABELS integration security TIMEOUT 180)

# The server's application rules without DDS traffic.
add_executable(kvp_security_unit_tests request_origin_test.cc)
target_link_libraries(kvp_security_unit_tests PRIVATE kvp_server GTest::gtest_main)
kvp_warnings(kvp_security_unit_tests)
kvp_discover_tests(kvp_security_unit_tests LABELS unit security)
