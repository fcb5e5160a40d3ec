file(GLOB kvp_geometry_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
add_executable(kvp_geometry_tests ${kvp_geometry_test_sources})
kvp_warnings(kvp_geometry_tests)
find_package(nlohmann_json REQUIRED)
target_link_libraries(kvp_geometry_tests PRIVATE kvp_geometry GTest::gtest_main
                      nlohmann_json::nlohmann_json fmt::fmt)
# tests/support/gltf_doc.h (header only): reads exported glTF back.
target_include_directories(kvp_geometry_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
target_compile_definitions(kvp_geometry_tests PRIVATE
  KVP_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../.."
  KVP_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}/tmp")
kvp_discover_tests(kvp_geometry_tests LABELS unit geometry)
