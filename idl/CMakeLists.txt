# kvp_idl: the DDS topic contract (kvp_msgs/*.idl) and the one thin C++ layer over Cyclone's C API.
find_package(CycloneDDS REQUIRED)

set(kvp_idl_files
  kvp_msgs/common.idl
  kvp_msgs/WorldState.idl
  kvp_msgs/PlanRequest.idl
  kvp_msgs/Plan.idl
  kvp_msgs/Step.idl
  kvp_msgs/ExecutionStatus.idl
  kvp_msgs/AgentStatus.idl
  kvp_msgs/Cancel.idl
  kvp_msgs/Server.idl)
idlc_generate(TARGET kvp_idl_types
  BASE_DIR ${CMAKE_CURRENT_SOURCE_DIR}
  INCLUDES ${CMAKE_CURRENT_SOURCE_DIR}
  FILES ${kvp_idl_files}
  WARNINGS no-implicit-extensibility)

add_library(kvp_idl STATIC
  dds/error.cc
  dds/origin.cc
  dds/participant.cc
  dds/qos.cc
  dds/waitset.cc
  msg/convert.cc
  msg/names.cc
  msg/plan_depth.cc
  msg/validate.cc
  msg/time.cc)
# The generated C sources compile into kvp_idl, their headers are public. The sources are taken
# from idlc_generate's INTERFACE target rather than linking it, so that kvp_idl can be exported
# (deploy/cmake/install.cmake) without a target whose sources live in this build tree.
get_target_property(kvp_idl_generated kvp_idl_types INTERFACE_SOURCES)
target_sources(kvp_idl PRIVATE ${kvp_idl_generated})
add_dependencies(kvp_idl kvp_idl_types_generate)
target_link_libraries(kvp_idl PUBLIC CycloneDDS::ddsc fmt::fmt spdlog::spdlog Threads::Threads)
target_include_directories(kvp_idl PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}>
                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_definitions(kvp_idl PRIVATE
  KVP_LOOPBACK_CONFIG_FILE="${PROJECT_SOURCE_DIR}/deploy/cyclonedds/loopback.xml")
kvp_expose_headers(kvp_idl idl)
kvp_warnings(kvp_idl)
add_subdirectory(schema)
