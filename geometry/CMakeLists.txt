# kvp_geometry: convex polyhedra and sets, queries (FCL + libccd), mesh pipeline (assimp,
# meshoptimizer, HACD, qhull), swept volumes, viewing cones, export. See geometry/README.md.
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(fcl REQUIRED)
find_package(Qhull REQUIRED)
find_package(assimp REQUIRED)
find_package(meshoptimizer REQUIRED)

# Bullet's HACD (libbullet-extras-dev) ships no CMake config: find its header and library.
find_path(KVP_HACD_INCLUDE_DIR hacdHACD.h PATHS /usr/include/bullet/HACD REQUIRED)
find_library(KVP_HACD_LIBRARY NAMES HACD PATHS /usr/lib/x86_64-linux-gnu REQUIRED)

set(kvp_geometry_sources
  src/error.cc
  src/pose.cc
  src/qhull_wrap.cc
  src/convex.cc
  src/convex_set.cc
  src/shapes.cc
  src/queries.cc
  src/scene.cc
)
foreach(optional_source src/mesh.cc src/decompose.cc src/swept.cc src/view.cc src/export.cc
                src/gltf_writer.cc)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${optional_source})
    list(APPEND kvp_geometry_sources ${optional_source})
  endif()
endforeach()

add_library(kvp_geometry ${kvp_geometry_sources})
kvp_expose_headers(kvp_geometry geometry)
kvp_warnings(kvp_geometry)
target_include_directories(kvp_geometry PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_include_directories(kvp_geometry SYSTEM PRIVATE ${KVP_HACD_INCLUDE_DIR})
# Public headers use Eigen and std only; FCL and the mesh libraries stay private.
target_link_libraries(kvp_geometry
  PUBLIC Eigen3::Eigen
  PRIVATE fcl Qhull::qhull_r assimp::assimp meshoptimizer::meshoptimizer ${KVP_HACD_LIBRARY}
          fmt::fmt spdlog::spdlog Threads::Threads)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/tools/kvp_geometry_main.cc)
  find_package(CLI11 REQUIRED)
  add_executable(kvp-geometry tools/kvp_geometry_main.cc)
  kvp_warnings(kvp-geometry)
  target_link_libraries(kvp-geometry PRIVATE kvp_geometry CLI11::CLI11 fmt::fmt)
endif()

# Strict YAML reading (kvp_util), used by kvp_motion and by the layers above.
add_subdirectory(util)

# Robot models, kinematics, IK, path planning and trajectories (kvp_motion) build on kvp_geometry.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/motion/CMakeLists.txt AND NOT KVP_GEOMETRY_WITHOUT_MOTION)
  add_subdirectory(motion)
endif()
