# Load + ground (+ count initial states of) every instance of the CLG suite; prints a table.
add_executable(kvp_pddl_suite_bench suite_bench.cc)
target_link_libraries(kvp_pddl_suite_bench PRIVATE kvp_pddl)
target_compile_definitions(kvp_pddl_suite_bench PRIVATE
  KVP_SHARED_DATA="${PROJECT_SOURCE_DIR}/../shared/data")
kvp_warnings(kvp_pddl_suite_bench)
