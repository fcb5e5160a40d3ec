# kvp_drivers: the agent runtime, the agents and the simulator.
add_library(kvp_drivers INTERFACE)
target_link_libraries(kvp_drivers INTERFACE kvp_idl kvp_client kvp_geometry)
