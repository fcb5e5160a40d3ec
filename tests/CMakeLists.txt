# One GoogleTest executable per folder under tests/<folder>/, labelled unit/integration/reliability/slow.
find_package(GTest REQUIRED)
include(GoogleTest)

# kvp_discover_tests(<gtest executable> LABELS <label>... [TIMEOUT <seconds>])
# Registers every GoogleTest case as its own ctest test with all the given labels (unit,
# integration, reliability, slow, bench, plus the folder). gtest_discover_tests' own PROPERTIES
# flatten a label list, so the labels are set by a script ctest runs after discovery.
function(kvp_discover_tests target)
  cmake_parse_arguments(arg "" "TIMEOUT" "LABELS" ${ARGN})
  if(NOT arg_TIMEOUT)
    set(arg_TIMEOUT 300)
  endif()
  set(env "")
  if(KVP_SANITIZE)
    set(env ENVIRONMENT "LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/tests/lsan.supp")
  endif()
  gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${arg_TIMEOUT} ${env})
  set(script ${CMAKE_CURRENT_BINARY_DIR}/${target}_labels.cmake)
  file(WRITE ${script}
    "if(${target}_TESTS)\n"
    "  set_tests_properties(\${${target}_TESTS} PROPERTIES LABELS \"${arg_LABELS}\")\n"
    "endif()\n")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${script})
endfunction()

foreach(sub support util layering idl schema knowledge geometry motion server client drivers pddl
    e2e reliability fleet security install bench web)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt)
    add_subdirectory(${sub})
  endif()
endforeach()
