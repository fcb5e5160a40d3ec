# cmake --install into a temporary prefix, then an external program built against it with
# find_package(kvp) plans FORCE SENSING (consumer/). Needs the whole build (the install rules
# cover every binary), so it runs after the other targets are built; integration, not unit.
set(kvp_install_launcher "")
if(CMAKE_CXX_COMPILER_LAUNCHER)
  set(kvp_install_launcher -DCOMPILER_LAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER})
endif()
add_test(NAME install.find_package_and_plan
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/work ${kvp_install_launcher}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/install_test.cmake)
set_tests_properties(install.find_package_and_plan PROPERTIES
  LABELS "integration;install" TIMEOUT 900 RESOURCE_LOCK kvp_build_dir)
