# The plan schema (idl/schema/) and every producer's output against it (python3-jsonschema).
add_executable(kvp_schema_tests schema_test.cc)
target_link_libraries(kvp_schema_tests PRIVATE kvp_plan_schema GTest::gtest_main)
target_include_directories(kvp_schema_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(kvp_schema_tests PRIVATE
  KVP_PLAN_SCHEMA="${KVP_PLAN_SCHEMA_FILE}"
  KVP_SCHEMA_VALIDATOR="${CMAKE_CURRENT_SOURCE_DIR}/validate_plan.py"
  KVP_PLAN_BIN="$<TARGET_FILE:kvp-plan>"
  KVP_DOMAINS_DIR="${PROJECT_SOURCE_DIR}/deploy/domains"
  KVP_PDDL_DATA="${PROJECT_SOURCE_DIR}/tests/pddl/data")
add_dependencies(kvp_schema_tests kvp-plan)
kvp_warnings(kvp_schema_tests)
kvp_discover_tests(kvp_schema_tests LABELS unit schema)
