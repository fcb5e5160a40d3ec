# Server throughput, plan-request overhead and memory over real DDS (prints tables).
add_executable(kvp_server_bench server_bench.cc)
target_link_libraries(kvp_server_bench PRIVATE kvp_client kvp_test_support fmt::fmt)
target_compile_definitions(kvp_server_bench PRIVATE
  KVP_DEPLOY_DIR="${PROJECT_SOURCE_DIR}/deploy"
  KVP_SERVER_BIN="$<TARGET_FILE:kvp-server>")
add_dependencies(kvp_server_bench kvp-server)
kvp_warnings(kvp_server_bench)
# Smoke run: 2 clients x 5 requests, all answered.
add_test(NAME bench.server_smoke COMMAND kvp_server_bench 2 5 121)
set_tests_properties(bench.server_smoke PROPERTIES LABELS "bench;server" TIMEOUT 120)

# The engine's per-step world check (PlanningCore::contradiction) by problem size.
add_executable(kvp_world_check_bench world_check_bench.cc)
target_link_libraries(kvp_world_check_bench PRIVATE kvp_server benchmark::benchmark fmt::fmt)
target_compile_definitions(kvp_world_check_bench PRIVATE KVP_DEPLOY_DIR="${PROJECT_SOURCE_DIR}/deploy")
kvp_warnings(kvp_world_check_bench)
add_test(NAME bench.world_check_smoke
  COMMAND kvp_world_check_bench --benchmark_min_time=0.01 --benchmark_filter=/3$)
set_tests_properties(bench.world_check_smoke PROPERTIES LABELS "bench;server" TIMEOUT 120)
