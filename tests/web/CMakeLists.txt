# kvp-web's tests (client/README.md, "kvp-web").
#  - kvp_web_unit_tests: the model, the SVG ids, the HTTP side (no DDS);
#  - kvp_web_dds_tests: the monitor-only participant over loopback DDS (domains 41..44);
#  - web.browser: a real headless Chromium (Debian's chromium + chromium-driver, driven by
#    python3-selenium) on the page during a real run (kvp-server, kvp-sim, agents, domain 45).
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB_TEST REQUIRED IMPORTED_TARGET cpp-httplib)

add_executable(kvp_web_unit_tests fleet_model_test.cc svg_ids_test.cc http_test.cc)
target_link_libraries(kvp_web_unit_tests PRIVATE kvp_web PkgConfig::HTTPLIB_TEST GTest::gtest_main)
kvp_warnings(kvp_web_unit_tests)
kvp_discover_tests(kvp_web_unit_tests LABELS unit web)

add_executable(kvp_web_dds_tests dds_monitor_test.cc)
target_link_libraries(kvp_web_dds_tests PRIVATE kvp_web kvp_idl kvp_test_support GTest::gtest_main)
kvp_warnings(kvp_web_dds_tests)
kvp_discover_tests(kvp_web_dds_tests LABELS integration web TIMEOUT 120)

# The browser test: Debian's python3 (the one python3-selenium installs into), not a PATH one.
add_test(NAME web.browser
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/browser_test.py
          --build ${PROJECT_BINARY_DIR} --deploy ${PROJECT_SOURCE_DIR}/deploy --domain 45)
set_tests_properties(web.browser PROPERTIES LABELS "integration;web;slow" TIMEOUT 600)

# The benchmarks' load generator (a stand-in for a server's plan/status writers, benchmarks
# only) and bench_web.py: page load of a 2000-step plan, memory under churn
# (tests/bench/README.md, "web"). ctest runs a short smoke of it (labels bench, web, slow).
add_executable(kvp_web_feeder feeder.cc)
target_link_libraries(kvp_web_feeder PRIVATE kvp_idl)
kvp_warnings(kvp_web_feeder)
add_test(NAME web.bench_smoke
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/bench_web.py
          --build ${PROJECT_BINARY_DIR} --feeder $<TARGET_FILE:kvp_web_feeder> --domain 46
          --loads 3 --churn 30)
set_tests_properties(web.bench_smoke PROPERTIES LABELS "bench;web;slow" TIMEOUT 600)

# The monitor beside real kvp-server processes: a standby takes over and the model follows it.
add_executable(kvp_web_standby_tests web_standby_test.cc)
target_link_libraries(kvp_web_standby_tests PRIVATE kvp_web kvp_fleet GTest::gtest_main)
kvp_warnings(kvp_web_standby_tests)
kvp_discover_tests(kvp_web_standby_tests LABELS integration web standby TIMEOUT 300)
