# An external program embedding KVP's planning core through the installed package, as a user
# would: find_package(kvp), link kvp::server_core, plan FORCE SENSING from the installed files.
cmake_minimum_required(VERSION 3.25)
project(kvp_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 23)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(kvp 0.1 REQUIRED)

add_executable(plan_force_sensing plan_force_sensing.cc)
target_link_libraries(plan_force_sensing PRIVATE kvp::server_core kvp::version)
target_compile_definitions(plan_force_sensing PRIVATE KVP_DATA_DIR="${KVP_DATA_DIR}")
