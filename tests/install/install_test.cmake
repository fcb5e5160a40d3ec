# ctest script: installs the build into a fresh prefix, configures and builds
# tests/install/consumer against it (find_package(kvp)), runs the program.
#   cmake -DBUILD_DIR=... -DSOURCE_DIR=... -DWORK_DIR=... [-DCOMPILER_LAUNCHER=ccache] -P install_test.cmake
file(REMOVE_RECURSE ${WORK_DIR})
set(prefix ${WORK_DIR}/prefix)

function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${ARGN}\n${out}")
  endif()
  set(last_output "${out}" PARENT_SCOPE)
endfunction()

run(${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})
foreach(f lib/cmake/kvp/kvpConfig.cmake bin/kvp-server bin/kvp bin/kvp-plan bin/kvp-agent
          bin/kvp-sim bin/kvp-scene include/server/core/planning_core.h include/kvp/version.h
          include/kvp_msgs/Plan.h share/kvp/idl/kvp_msgs/Plan.idl share/kvp/server.yaml
          share/kvp/cyclonedds/loopback.xml share/kvp/domains/force_sensing.kvp)
  if(NOT EXISTS ${prefix}/${f})
    message(FATAL_ERROR "not installed: ${f}")
  endif()
endforeach()
# Nothing of the build or source tree in the exported targets.
file(READ ${prefix}/lib/cmake/kvp/kvpTargets.cmake targets)
string(FIND "${targets}" "${BUILD_DIR}" at)
if(NOT at EQUAL -1)
  message(FATAL_ERROR "kvpTargets.cmake refers to the build tree ${BUILD_DIR}")
endif()

# The installed kvp-plan plans with geometry from the installed files (its default robot model
# is the one under share/kvp/models).
set(share ${prefix}/share/kvp)
run(${prefix}/bin/kvp-plan ${share}/domains/mobile_manipulation.kvp
    ${share}/domains/problems/stacking-03.kvp --world ${share}/scenarios/mobile_manipulation.yaml)
string(FIND "${last_output}" "moveCloseTo" move)
if(move EQUAL -1)
  message(FATAL_ERROR "installed kvp-plan: no plan:\n${last_output}")
endif()

set(launcher "")
if(COMPILER_LAUNCHER)
  set(launcher -DCMAKE_CXX_COMPILER_LAUNCHER=${COMPILER_LAUNCHER})
endif()
run(${CMAKE_COMMAND} -S ${SOURCE_DIR}/tests/install/consumer -B ${WORK_DIR}/build -G Ninja
    -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH=${prefix} ${launcher})
run(${CMAKE_COMMAND} --build ${WORK_DIR}/build -j 2)
run(${WORK_DIR}/build/plan_force_sensing)
message(STATUS "${last_output}")
string(FIND "${last_output}" "lift" lift)
if(lift EQUAL -1)
  message(FATAL_ERROR "the plan has no sensing lift step:\n${last_output}")
endif()
file(REMOVE_RECURSE ${WORK_DIR})
