add_executable(kvp_knowledge_tests
  language_test.cc
  planner_test.cc
  semantics_test.cc
  plan_tree_test.cc
  task_api_test.cc
)
target_link_libraries(kvp_knowledge_tests PRIVATE kvp_knowledge GTest::gtest_main)
target_compile_definitions(kvp_knowledge_tests PRIVATE
  KVP_DOMAINS_DIR="${PROJECT_SOURCE_DIR}/deploy/domains")
kvp_warnings(kvp_knowledge_tests)
gtest_discover_tests(kvp_knowledge_tests PROPERTIES LABELS "unit;knowledge")
