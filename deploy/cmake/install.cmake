# cmake --install <build> [--prefix P]: what an embedding program or a by-hand deployment needs.
#
#   P/lib/libkvp_*.a                    the libraries (static)
#   P/include/{knowledge,geometry,server,idl,client,drivers}/...   public headers
#   P/include/kvp_msgs/*.h              the IDL's generated C types, P/include/kvp/version.h
#   P/bin/kvp-server kvp-plan kvp-scene kvp kvp-agent kvp-sim
#   P/share/kvp/idl/kvp_msgs/*.idl      the topic contract
#   P/share/kvp/schema/kvp-plan-1.schema.json   the plan's JSON form
#   P/share/kvp/{server.yaml,domains,models,scenarios,cyclonedds}   the default configuration
#   P/lib/cmake/kvp/kvpConfig.cmake     find_package(kvp): kvp::knowledge, kvp::geometry,
#                                       kvp::plan_schema, kvp::motion, kvp::server_core, kvp::server, kvp::idl,
#                                       kvp::client, kvp::drivers, kvp::drivers_sim, kvp::pddl,
#                                       kvp::util, kvp::version
# tests/install/ builds a program against it (ctest -R install).
include(CMakePackageConfigHelpers)

# Target -> exported name (kvp::<name>). A library linked by an exported one, even PRIVATE
# (they are static), must be exported too.
set(kvp_exported
  kvp_util:util kvp_version:version kvp_idl:idl kvp_plan_schema:plan_schema kvp_knowledge:knowledge kvp_pddl:pddl
  kvp_geometry:geometry kvp_motion:motion kvp_server_core:server_core kvp_server:server
  kvp_client:client kvp_drivers:drivers kvp_drivers_sim:drivers_sim)
set(kvp_exported_targets "")
foreach(pair IN LISTS kvp_exported)
  string(REPLACE ":" ";" pair "${pair}")
  list(GET pair 0 target)
  list(GET pair 1 name)
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${name})
  list(APPEND kvp_exported_targets ${target})
endforeach()

install(TARGETS ${kvp_exported_targets} EXPORT kvpTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS kvp-server kvp-plan kvp-scene kvp kvp-agent kvp-sim kvp-web
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# Headers keep their folder ("server/core/planning_core.h"); private folders stay out.
foreach(folder idl knowledge geometry server client drivers)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${folder}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/${folder}
    FILES_MATCHING PATTERN "*.h"
    PATTERN "src" EXCLUDE PATTERN "fuzz" EXCLUDE PATTERN "tools" EXCLUDE PATTERN "apps" EXCLUDE)
endforeach()
install(DIRECTORY ${PROJECT_BINARY_DIR}/idl/kvp_msgs/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/kvp_msgs
  FILES_MATCHING PATTERN "*.h")
install(FILES ${PROJECT_BINARY_DIR}/include/version/kvp/version.h
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/kvp)

install(DIRECTORY ${PROJECT_SOURCE_DIR}/idl/kvp_msgs/ DESTINATION ${CMAKE_INSTALL_DATADIR}/kvp/idl/kvp_msgs
  FILES_MATCHING PATTERN "*.idl")
# The plan's JSON form (kvp plan/export/status --format json, kvp-plan --format json).
install(FILES ${PROJECT_SOURCE_DIR}/idl/schema/kvp-plan-1.schema.json
  DESTINATION ${CMAKE_INSTALL_DATADIR}/kvp/schema)
# server.yaml names its files relative to itself: the same layout under share/kvp.
install(FILES ${PROJECT_SOURCE_DIR}/deploy/server.yaml DESTINATION ${CMAKE_INSTALL_DATADIR}/kvp)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/deploy/domains ${PROJECT_SOURCE_DIR}/deploy/models
  ${PROJECT_SOURCE_DIR}/deploy/scenarios ${PROJECT_SOURCE_DIR}/deploy/cyclonedds
  DESTINATION ${CMAKE_INSTALL_DATADIR}/kvp)

install(EXPORT kvpTargets NAMESPACE kvp:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/kvp)
configure_package_config_file(${PROJECT_SOURCE_DIR}/deploy/cmake/kvpConfig.cmake.in
  ${PROJECT_BINARY_DIR}/cmake/kvpConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/kvp
  PATH_VARS CMAKE_INSTALL_DATADIR)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/cmake/kvpConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/cmake/kvpConfig.cmake
  ${PROJECT_BINARY_DIR}/cmake/kvpConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/kvp)
