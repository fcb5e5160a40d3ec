# kvp_server_core: the planning core (knowledge + geometry joined through the extern interface; no DDS).
# kvp_server: the DDS shell around it.
add_library(kvp_server_core INTERFACE)
target_link_libraries(kvp_server_core INTERFACE kvp_knowledge kvp_geometry)

add_library(kvp_server INTERFACE)
target_link_libraries(kvp_server INTERFACE kvp_server_core kvp_idl)
