# Motion micro-benchmarks: IK and path-planning calls for the Katana among boxes (a table).
add_executable(kvp_motion_bench motion_bench.cc)
target_link_libraries(kvp_motion_bench PRIVATE kvp_motion)
kvp_warnings(kvp_motion_bench)
add_test(NAME motion_bench_smoke COMMAND kvp_motion_bench --quick)
set_tests_properties(motion_bench_smoke PROPERTIES LABELS "bench" TIMEOUT 120)
