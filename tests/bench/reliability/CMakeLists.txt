# Completion time and replans against transmit loss, both scenarios (prints a table).
add_executable(kvp_loss_bench loss_bench.cc)
target_link_libraries(kvp_loss_bench PRIVATE kvp_soak fmt::fmt)
kvp_warnings(kvp_loss_bench)
# Smoke run: one run of FORCE SENSING without loss.
add_test(NAME bench.reliability.loss_smoke COMMAND kvp_loss_bench --runs 1 --loss 0
         --scenario force_sensing --domain 175)
set_tests_properties(bench.reliability.loss_smoke PROPERTIES LABELS "bench;reliability"
                     TIMEOUT 180)
