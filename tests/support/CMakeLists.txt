# Helpers shared by tests: child processes for multi-process tests.
add_library(kvp_test_support STATIC process.cc command.cc)
target_include_directories(kvp_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
kvp_warnings(kvp_test_support)
