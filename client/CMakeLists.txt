# kvp_client: the client library and the `kvp` command line. Sees idl/ only.
add_library(kvp_client INTERFACE)
target_link_libraries(kvp_client INTERFACE kvp_idl)
