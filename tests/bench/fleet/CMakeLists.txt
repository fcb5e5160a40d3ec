# Fleet load (issue 14): R robots, N execute requests spread by the dispatcher; prints a table
# (tests/bench/README.md, "fleet").
find_package(CLI11 REQUIRED)
add_executable(kvp_fleet_bench fleet_bench.cc)
target_link_libraries(kvp_fleet_bench PRIVATE kvp_robot_fleet CLI11::CLI11 fmt::fmt)
kvp_warnings(kvp_fleet_bench)
# Smoke run: 3 robots, 6 requests.
add_test(NAME bench.fleet.smoke COMMAND kvp_fleet_bench --robots 3 --requests 6 --domain 216
         --timeout 240)
set_tests_properties(bench.fleet.smoke PROPERTIES LABELS "bench;fleet" TIMEOUT 300)
