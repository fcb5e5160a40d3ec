# The seed paper's Table 1 (stacking with geometry); see tests/bench/README.md, section table1.
add_executable(kvp_table1_bench table1_bench.cc)
find_package(ompl REQUIRED)
# OMPL only to lower its log level (it prints every planning call at INFO).
target_include_directories(kvp_table1_bench SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
target_link_libraries(kvp_table1_bench PRIVATE kvp_server_core fmt::fmt ${OMPL_LIBRARIES})
target_compile_definitions(kvp_table1_bench PRIVATE KVP_DEPLOY_DIR="${PROJECT_SOURCE_DIR}/deploy")
kvp_warnings(kvp_table1_bench)
# Smoke run: n = 2 only, validated (the full table: tests/bench/README.md).
add_test(NAME table1_bench_smoke COMMAND kvp_table1_bench --min 2 --max 2 --time-limit 60 --validate)
set_tests_properties(table1_bench_smoke PROPERTIES LABELS "bench" TIMEOUT 120)
