# kvp_knowledge: see knowledge/README.md. Placeholder target until the layer lands.
add_library(kvp_knowledge INTERFACE)
kvp_expose_headers(kvp_knowledge knowledge)

# The contingent PDDL front end (kvp_pddl) builds on kvp_knowledge.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/pddl/CMakeLists.txt)
  add_subdirectory(pddl)
endif()
