# kvp_knowledge: see knowledge/README.md. Placeholder target until the layer lands.
add_library(kvp_knowledge INTERFACE)
kvp_expose_headers(kvp_knowledge knowledge)
