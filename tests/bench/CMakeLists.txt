# Benchmarks print tables; they are built with the tests but not run by ctest
# (except a smoke run labelled "bench"). Each area has its own subfolder.
find_package(benchmark REQUIRED)
file(GLOB kvp_bench_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${kvp_bench_dirs})
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
