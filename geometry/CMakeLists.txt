# kvp_geometry: see geometry/README.md. Placeholder target until the layer lands.
add_library(kvp_geometry INTERFACE)
kvp_expose_headers(kvp_geometry geometry)

# Robot models, kinematics, IK, path planning and trajectories (kvp_motion) build on kvp_geometry.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/motion/CMakeLists.txt)
  add_subdirectory(motion)
endif()
