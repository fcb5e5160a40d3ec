# Load + ground (+ count initial states of) every instance of the CLG suite; prints a table.
add_executable(kvp_pddl_suite_bench suite_bench.cc)
target_link_libraries(kvp_pddl_suite_bench PRIVATE kvp_pddl)
target_compile_definitions(kvp_pddl_suite_bench PRIVATE
  KVP_SHARED_DATA="${PROJECT_SOURCE_DIR}/../shared/data")
kvp_warnings(kvp_pddl_suite_bench)

# Validator throughput on sense-then-dunk plans (ebtcs and generated larger instances).
add_executable(kvp_pddl_validate_bench validate_bench.cc)
target_link_libraries(kvp_pddl_validate_bench PRIVATE kvp_pddl)
target_compile_definitions(kvp_pddl_validate_bench PRIVATE
  KVP_SHARED_DATA="${PROJECT_SOURCE_DIR}/../shared/data")
kvp_warnings(kvp_pddl_validate_bench)

# Smoke run of the suite table (a few seconds), labelled "bench".
add_test(NAME kvp_pddl_suite_bench_smoke COMMAND kvp_pddl_suite_bench)
set_tests_properties(kvp_pddl_suite_bench_smoke PROPERTIES LABELS "bench;pddl" SKIP_RETURN_CODE 77)

# The suite end to end through the knowledge planner, every plan validated.
add_executable(kvp_pddl_planner_suite_bench planner_suite_bench.cc)
target_link_libraries(kvp_pddl_planner_suite_bench PRIVATE kvp_pddl)
target_compile_definitions(kvp_pddl_planner_suite_bench PRIVATE
  KVP_SHARED_DATA="${PROJECT_SOURCE_DIR}/../shared/data")
kvp_warnings(kvp_pddl_planner_suite_bench)
