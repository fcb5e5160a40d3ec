add_executable(kvp_motion_tests
  model_test.cc
  kinematics_test.cc
  inverse_kinematics_test.cc
  robot_collision_test.cc
  planner_test.cc
  trajectory_test.cc
)
target_link_libraries(kvp_motion_tests PRIVATE kvp_motion GTest::gtest_main)
kvp_warnings(kvp_motion_tests)
gtest_discover_tests(kvp_motion_tests PROPERTIES LABELS "unit;motion")
