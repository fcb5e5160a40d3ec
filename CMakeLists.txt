cmake_minimum_required(VERSION 3.25)
project(KVP VERSION 0.1.0 LANGUAGES C CXX)

# KVP: knowledge-level contingent planning on volumes, served over DDS.
# Layering (../shared/design/KVP-DESIGN.md section 2) is enforced by target links:
#   kvp_knowledge, kvp_geometry : no DDS, never each other
#   kvp_server_core             : knowledge + geometry (no DDS)
#   kvp_server                  : server_core + idl
#   kvp_client                  : idl only
#   kvp_drivers                 : idl (agents, simulator)

set(CMAKE_CXX_STANDARD 23)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_C_STANDARD 11)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(KVP_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(KVP_FUZZ "Build libFuzzer targets (needs clang)" OFF)
option(KVP_BUILD_TESTS "Build tests and benchmarks" ON)

if(KVP_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

include(GNUInstallDirs)

find_package(Threads REQUIRED)
find_package(fmt REQUIRED)
find_package(spdlog REQUIRED)

# Warnings for project code only (third-party headers are included as SYSTEM by their targets).
function(kvp_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Werror
    # Designated initializers that rely on default member initializers are intended.
    -Wno-missing-field-initializers)
  if(KVP_SANITIZE)
    # GCC 12 with -fsanitize and -O2 reports maybe-uninitialized inside libstdc++'s std::regex
    # and std::function (false positives; the same code is clean without the sanitizers).
    target_compile_options(${target} PRIVATE -Wno-maybe-uninitialized)
  endif()
endfunction()

# Each layer's headers are reachable only through its own target: the folder is exposed to
# dependents via a per-layer include directory holding one symlink, so `#include "geometry/x.h"`
# from knowledge/ fails to compile rather than merely failing to link.
function(kvp_expose_headers target folder)
  set(dir ${PROJECT_BINARY_DIR}/include/${folder})
  file(MAKE_DIRECTORY ${dir})
  if(NOT EXISTS ${dir}/${folder})
    file(CREATE_LINK ${PROJECT_SOURCE_DIR}/${folder} ${dir}/${folder} SYMBOLIC)
  endif()
  # Installed, every layer's headers share one include folder (deploy/cmake/install.cmake): the
  # layering is the build's to enforce, not the embedding program's.
  get_target_property(type ${target} TYPE)
  if(type STREQUAL "INTERFACE_LIBRARY")
    target_include_directories(${target} INTERFACE $<BUILD_INTERFACE:${dir}>
                               $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  else()
    target_include_directories(${target} PUBLIC $<BUILD_INTERFACE:${dir}>
                               $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  endif()
endfunction()

# kvp_version: the generated header kvp/version.h (KVP_VERSION from project() above), for
# --version in every binary.
configure_file(deploy/cmake/version.h.in ${PROJECT_BINARY_DIR}/include/version/kvp/version.h @ONLY)
add_library(kvp_version INTERFACE)
target_include_directories(kvp_version INTERFACE
  $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include/version>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)

add_subdirectory(idl)
add_subdirectory(knowledge)
add_subdirectory(geometry)
add_subdirectory(server)
add_subdirectory(client)
add_subdirectory(drivers)

# cmake --install: libraries, headers, binaries, IDL, default configuration and the CMake
# package (find_package(kvp) -> kvp::server_core, ...).
include(deploy/cmake/install.cmake)

if(KVP_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
