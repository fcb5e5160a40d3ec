add_executable(kvp_knowledge_bench knowledge_bench.cc)
target_link_libraries(kvp_knowledge_bench PRIVATE kvp_knowledge)
target_compile_definitions(kvp_knowledge_bench PRIVATE
  KVP_DOMAINS_DIR="${PROJECT_SOURCE_DIR}/deploy/domains")
kvp_warnings(kvp_knowledge_bench)
# Smoke run: small instances only (the full table: see tests/bench/README.md).
add_test(NAME knowledge_bench_smoke
  COMMAND kvp_knowledge_bench --max-stacking 8 --max-force 6 --validate-force-up-to 6)
set_tests_properties(knowledge_bench_smoke PROPERTIES LABELS "bench")

add_executable(kvp_stacking_bench stacking_bench.cc stacking_families.cc stacking_deadlocks.cc
  stacking_event_graph.cc)
target_link_libraries(kvp_stacking_bench PRIVATE kvp_knowledge)
target_compile_definitions(kvp_stacking_bench PRIVATE
  KVP_DOMAINS_DIR="${PROJECT_SOURCE_DIR}/deploy/domains")
kvp_warnings(kvp_stacking_bench)
add_test(NAME stacking_bench_smoke
  COMMAND kvp_stacking_bench --sizes 3,5 --seeds 2 --time-limit 20 --permute)
set_tests_properties(stacking_bench_smoke PROPERTIES LABELS "bench")
