add_executable(kvp_idl_peer peer.cc)
target_link_libraries(kvp_idl_peer PRIVATE kvp_idl)
kvp_warnings(kvp_idl_peer)

set(kvp_idl_test_defs
  KVP_IDL_PEER="$<TARGET_FILE:kvp_idl_peer>"
  KVP_LOOPBACK_XML="${PROJECT_SOURCE_DIR}/deploy/cyclonedds/loopback.xml")

add_executable(kvp_idl_unit_tests unit_test.cc plan_depth_test.cc)
target_link_libraries(kvp_idl_unit_tests PRIVATE kvp_idl kvp_test_support GTest::gtest_main)
target_compile_definitions(kvp_idl_unit_tests PRIVATE ${kvp_idl_test_defs})
kvp_warnings(kvp_idl_unit_tests)
kvp_discover_tests(kvp_idl_unit_tests LABELS unit idl)

# Real Cyclone DDS between this process and kvp_idl_peer processes, over loopback.
add_executable(kvp_idl_dds_tests dds_test.cc)
target_link_libraries(kvp_idl_dds_tests PRIVATE kvp_idl kvp_test_support GTest::gtest_main)
target_compile_definitions(kvp_idl_dds_tests PRIVATE ${kvp_idl_test_defs})
add_dependencies(kvp_idl_dds_tests kvp_idl_peer)
kvp_warnings(kvp_idl_dds_tests)
kvp_discover_tests(kvp_idl_dds_tests LABELS integration idl TIMEOUT 120)
