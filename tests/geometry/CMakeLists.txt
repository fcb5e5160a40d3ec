file(GLOB kvp_geometry_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
add_executable(kvp_geometry_tests ${kvp_geometry_test_sources})
kvp_warnings(kvp_geometry_tests)
target_link_libraries(kvp_geometry_tests PRIVATE kvp_geometry GTest::gtest_main)
target_compile_definitions(kvp_geometry_tests PRIVATE
  KVP_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../.."
  KVP_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}/tmp")
kvp_discover_tests(kvp_geometry_tests LABELS unit geometry)
