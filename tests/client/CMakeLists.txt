# Tests of the client library and the `kvp` command line. The integration tests run a FAKE
# server (fake_server.cc) in a separate process over real DDS: it stands in for server/ in these
# tests only.
add_executable(kvp_client_fake_server fake_server.cc)
target_link_libraries(kvp_client_fake_server PRIVATE kvp_idl)
kvp_warnings(kvp_client_fake_server)

add_executable(kvp_client_unit_tests render_test.cc monitor_view_test.cc)
target_link_libraries(kvp_client_unit_tests PRIVATE kvp_client_graphviz GTest::gtest_main)
kvp_warnings(kvp_client_unit_tests)
kvp_discover_tests(kvp_client_unit_tests LABELS unit client)

add_executable(kvp_client_dds_tests client_test.cc cli_test.cc)
target_link_libraries(kvp_client_dds_tests PRIVATE kvp_cli kvp_test_support GTest::gtest_main)
target_include_directories(kvp_client_dds_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/schema)
target_compile_definitions(kvp_client_dds_tests PRIVATE
  KVP_FAKE_SERVER="$<TARGET_FILE:kvp_client_fake_server>"
  KVP_CLI="$<TARGET_FILE:kvp>"
  KVP_PLAN_SCHEMA="${KVP_PLAN_SCHEMA_FILE}"
  KVP_SCHEMA_VALIDATOR="${PROJECT_SOURCE_DIR}/tests/schema/validate_plan.py")
add_dependencies(kvp_client_dds_tests kvp_client_fake_server kvp)
kvp_warnings(kvp_client_dds_tests)
kvp_discover_tests(kvp_client_dds_tests LABELS integration client TIMEOUT 120)
