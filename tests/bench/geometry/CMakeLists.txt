# Geometry benchmarks (tables and commands: tests/bench/README.md, section "geometry").
find_package(fcl REQUIRED)
add_executable(kvp_geometry_bench geometry_bench.cc)
kvp_warnings(kvp_geometry_bench)
# Raw FCL on the same pairs, for the overhead comparison.
target_link_libraries(kvp_geometry_bench PRIVATE kvp_geometry fcl benchmark::benchmark)
# The Katana meshes are read from the shared data folder beside the source tree, never copied.
target_compile_definitions(kvp_geometry_bench PRIVATE
  KVP_KATANA_MESH_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../../../../shared/data/models/katana/katana_description/meshes/katana")
add_test(NAME geometry_bench_smoke
  COMMAND kvp_geometry_bench --benchmark_min_time=0.01
          --benchmark_filter=Pair|SetVsScene|Decompose/gripper_link)
set_tests_properties(geometry_bench_smoke PROPERTIES LABELS "bench" TIMEOUT 120)
