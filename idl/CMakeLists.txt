# kvp_idl: the DDS topic contract and the thin C++ layer over Cyclone's C API. (being built)
add_library(kvp_idl INTERFACE)
kvp_expose_headers(kvp_idl idl)
