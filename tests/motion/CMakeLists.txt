add_executable(kvp_motion_tests
  model_test.cc
  kinematics_test.cc
  inverse_kinematics_test.cc
  robot_collision_test.cc
  planner_test.cc
  trajectory_test.cc
  swept_check_test.cc
  arm_motion_test.cc
  ompl_logging_test.cc
)
target_link_libraries(kvp_motion_tests PRIVATE kvp_motion spdlog::spdlog GTest::gtest_main)
kvp_warnings(kvp_motion_tests)
# gtest_discover_tests(... PROPERTIES LABELS "unit;motion") splits the list, leaving only
# "unit" (CMake 3.25); so the labels are set after discovery by an include file of our own.
gtest_discover_tests(kvp_motion_tests TEST_LIST kvp_motion_test_names)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/kvp_motion_labels.cmake
  "foreach(t IN LISTS kvp_motion_test_names)\n"
  "  set_tests_properties(\"\${t}\" PROPERTIES LABELS \"unit;motion\")\n"
  "endforeach()\n")
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES
  ${CMAKE_CURRENT_BINARY_DIR}/kvp_motion_labels.cmake)
