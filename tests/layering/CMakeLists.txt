# Build-level checks of the layering (../shared/design/KVP-DESIGN.md section 2): a translation
# unit of one layer that includes a header of a layer it must not see fails to compile with
# "No such file or directory", while the same include from a layer allowed to see it compiles.
# The probe targets are EXCLUDE_FROM_ALL; the tests build them one at a time (RESOURCE_LOCK).

function(kvp_first_header out folder)
  file(GLOB headers RELATIVE ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/${folder}/*.h)
  list(SORT headers)
  list(LENGTH headers n)
  if(n GREATER 0)
    list(GET headers 0 first)
    set(${out} ${first} PARENT_SCOPE)
  else()
    set(${out} "" PARENT_SCOPE)
  endif()
endfunction()

# kvp_layering_probe(<from target> <header> <must compile: ON/OFF>)
function(kvp_layering_probe from header expect_ok)
  string(MAKE_C_IDENTIFIER "${from}_${header}" id)
  set(src ${CMAKE_CURRENT_BINARY_DIR}/${id}.cc)
  file(WRITE ${src} "#include \"${header}\"\n")
  add_library(layering_${id} OBJECT EXCLUDE_FROM_ALL ${src})
  target_link_libraries(layering_${id} PRIVATE ${from})
  if(expect_ok)
    set(name "layering.${from}_sees_${header}")
  else()
    set(name "layering.${from}_must_not_see_${header}")
  endif()
  add_test(NAME ${name}
    COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DTARGET=layering_${id}
            -DHEADER=${header} -DEXPECT_OK=${expect_ok}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/check_probe.cmake)
  set_tests_properties(${name} PROPERTIES LABELS "unit;layering" RESOURCE_LOCK kvp_build_dir)
endfunction()

kvp_first_header(knowledge_h knowledge)
kvp_first_header(geometry_h geometry)
set(idl_h idl/dds/typed.h)

if(knowledge_h AND geometry_h)
  kvp_layering_probe(kvp_knowledge ${geometry_h} OFF)
  kvp_layering_probe(kvp_geometry ${knowledge_h} OFF)
  kvp_layering_probe(kvp_server_core ${geometry_h} ON)
  kvp_layering_probe(kvp_server_core ${knowledge_h} ON)
  kvp_layering_probe(kvp_client ${knowledge_h} OFF)
  kvp_layering_probe(kvp_client ${geometry_h} OFF)
  # kvp-web is a client: the page's server sees idl/ and client/, not the planner's layers.
  kvp_layering_probe(kvp_web ${knowledge_h} OFF)
  kvp_layering_probe(kvp_web ${geometry_h} OFF)
  kvp_layering_probe(kvp_web server/engine/engine.h OFF)
endif()
kvp_layering_probe(kvp_knowledge ${idl_h} OFF)
kvp_layering_probe(kvp_geometry ${idl_h} OFF)
kvp_layering_probe(kvp_server_core ${idl_h} OFF)
kvp_layering_probe(kvp_client ${idl_h} ON)
# geometry/util (kvp_util) is used by geometry/motion, server/ and drivers/: it sees neither DDS
# nor knowledge/.
kvp_layering_probe(kvp_util ${idl_h} OFF)
if(knowledge_h)
  kvp_layering_probe(kvp_util ${knowledge_h} OFF)
endif()

# DDS headers live on the system include path, so no target can hide them: scan the sources.
add_test(NAME layering.knowledge_and_geometry_include_no_dds
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/check_no_dds.cmake)
set_tests_properties(layering.knowledge_and_geometry_include_no_dds PROPERTIES LABELS "unit;layering")
