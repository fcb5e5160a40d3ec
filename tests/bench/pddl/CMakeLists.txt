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

# The suite end to end through solve_pddl, one forked child per instance (time limit, peak RSS),
# every plan validated; coverage table per family.
add_executable(kvp_pddl_suite_runner suite_runner.cc)
target_link_libraries(kvp_pddl_suite_runner PRIVATE kvp_pddl)
target_compile_definitions(kvp_pddl_suite_runner PRIVATE
  KVP_SHARED_DATA="${PROJECT_SOURCE_DIR}/../shared/data")
kvp_warnings(kvp_pddl_suite_runner)
# Smoke: the small families only (a few seconds).
add_test(NAME kvp_pddl_suite_runner_smoke
  COMMAND kvp_pddl_suite_runner --time-limit 5 --family ebtcs --family elog --family unix)
set_tests_properties(kvp_pddl_suite_runner_smoke PROPERTIES LABELS "bench;pddl" SKIP_RETURN_CODE 77)
