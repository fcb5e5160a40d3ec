# kvp_drivers: the agent runtime (protocol over DDS, Backend interface); no simulator.
# kvp_drivers_sim: the simulated backend, the scenario model and the simulator core.
# Executables: kvp-agent (one agent: --role base|arm|force) and kvp-sim.
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)

add_library(kvp_drivers STATIC
  agent.cc
  command_ledger.cc
  role.cc
  shutdown_signal.cc)
target_link_libraries(kvp_drivers PUBLIC kvp_idl PRIVATE nlohmann_json::nlohmann_json)
kvp_expose_headers(kvp_drivers drivers)
kvp_warnings(kvp_drivers)

add_library(kvp_drivers_sim STATIC
  sim/scenario.cc
  sim/effects.cc
  sim/world.cc
  sim/sim_backend.cc
  sim/dds_truth_link.cc
  sim/simulator.cc)
target_link_libraries(kvp_drivers_sim PUBLIC kvp_drivers PRIVATE kvp_util yaml-cpp)
kvp_warnings(kvp_drivers_sim)

add_library(kvp_drivers_apps STATIC apps/common.cc)
target_link_libraries(kvp_drivers_apps PUBLIC kvp_idl CLI11::CLI11)
target_include_directories(kvp_drivers_apps PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
kvp_warnings(kvp_drivers_apps)

add_executable(kvp-agent apps/kvp_agent.cc)
target_link_libraries(kvp-agent PRIVATE kvp_drivers_sim kvp_drivers_apps kvp_version)
kvp_warnings(kvp-agent)

add_executable(kvp-sim apps/kvp_sim.cc)
target_link_libraries(kvp-sim PRIVATE kvp_drivers_sim kvp_drivers_apps kvp_version)
kvp_warnings(kvp-sim)

