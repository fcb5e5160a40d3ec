# One GoogleTest executable per folder under tests/<folder>/, labelled unit/integration/reliability/slow.
find_package(GTest REQUIRED)
include(GoogleTest)

foreach(sub layering idl knowledge geometry motion server client drivers pddl bench)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt)
    add_subdirectory(${sub})
  endif()
endforeach()
