# kvp_server_core: the planning core (knowledge + geometry joined through the extern interface;
# no DDS), callable in-process. kvp_server: the execution engine and the DDS shell around it.

add_library(kvp_server_core INTERFACE)
target_link_libraries(kvp_server_core INTERFACE kvp_knowledge kvp_geometry)
kvp_expose_headers(kvp_server_core server)

add_library(kvp_server STATIC
  engine/agent_registry.cc
  engine/engine.cc
  shell/server.cc
  shell/worker_pool.cc)
target_link_libraries(kvp_server PUBLIC kvp_server_core kvp_idl)
kvp_warnings(kvp_server)
