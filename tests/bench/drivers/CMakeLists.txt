# Step dispatch round trip of a real kvp-agent against ddsperf's raw round trip.
find_package(CLI11 REQUIRED)
add_executable(kvp_bench_step_roundtrip step_roundtrip.cc)
target_link_libraries(kvp_bench_step_roundtrip PRIVATE kvp_idl kvp_test_support CLI11::CLI11)
target_compile_definitions(kvp_bench_step_roundtrip PRIVATE
  KVP_AGENT_EXE="$<TARGET_FILE:kvp-agent>"
  KVP_BENCH_SCENARIO="${CMAKE_CURRENT_SOURCE_DIR}/bench_world.yaml"
  KVP_LOOPBACK_XML="${PROJECT_SOURCE_DIR}/deploy/cyclonedds/loopback.xml")
add_dependencies(kvp_bench_step_roundtrip kvp-agent)
kvp_warnings(kvp_bench_step_roundtrip)

# Smoke run (a few seconds): both measurements complete and print their table.
add_test(NAME bench.drivers.step_roundtrip_smoke
  COMMAND kvp_bench_step_roundtrip --round-trips 50 --warmup 10 --ddsperf-seconds 4
          --domain-id 55 --ddsperf-domain-id 56)
set_tests_properties(bench.drivers.step_roundtrip_smoke PROPERTIES LABELS "bench;drivers"
  TIMEOUT 120 PASS_REGULAR_EXPRESSION "KVP / raw at p50")
