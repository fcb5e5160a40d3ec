add_executable(kvp_server_engine_tests engine_test.cc slot_ring_test.cc journal_test.cc
                                       robot_distances_test.cc process_age_test.cc
                                       ${PROJECT_SOURCE_DIR}/server/tools/process_age.cc)
target_link_libraries(kvp_server_engine_tests PRIVATE kvp_server GTest::gtest_main)
kvp_warnings(kvp_server_engine_tests)
kvp_discover_tests(kvp_server_engine_tests LABELS unit server)

add_executable(kvp_server_core_tests core_test.cc)
target_link_libraries(kvp_server_core_tests PRIVATE kvp_server_core GTest::gtest_main)
target_compile_definitions(kvp_server_core_tests PRIVATE KVP_DEPLOY_DIR="${PROJECT_SOURCE_DIR}/deploy")
kvp_warnings(kvp_server_core_tests)
kvp_discover_tests(kvp_server_core_tests LABELS unit server)

add_executable(kvp_server_geometric_tests geometric_oracle_test.cc)
target_link_libraries(kvp_server_geometric_tests PRIVATE kvp_server_core GTest::gtest_main)
target_compile_definitions(kvp_server_geometric_tests PRIVATE KVP_DEPLOY_DIR="${PROJECT_SOURCE_DIR}/deploy")
kvp_warnings(kvp_server_geometric_tests)
kvp_discover_tests(kvp_server_geometric_tests LABELS unit server)

find_package(nlohmann_json REQUIRED)
add_executable(kvp_server_motion_tests motion_payload_test.cc swept_export_test.cc
               scene_picture_test.cc)
target_link_libraries(kvp_server_motion_tests PRIVATE kvp_server_core GTest::gtest_main
                      nlohmann_json::nlohmann_json)
# tests/support/gltf_doc.h (header only): reads exported glTF back.
target_include_directories(kvp_server_motion_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
target_compile_definitions(kvp_server_motion_tests PRIVATE KVP_DEPLOY_DIR="${PROJECT_SOURCE_DIR}/deploy")
kvp_warnings(kvp_server_motion_tests)
kvp_discover_tests(kvp_server_motion_tests LABELS unit server)

add_executable(kvp_server_wire_tests server_wire_test.cc core_planner_test.cc)
target_link_libraries(kvp_server_wire_tests PRIVATE kvp_server GTest::gtest_main)
target_compile_definitions(kvp_server_wire_tests PRIVATE KVP_DEPLOY_DIR="${PROJECT_SOURCE_DIR}/deploy")
kvp_warnings(kvp_server_wire_tests)
kvp_discover_tests(kvp_server_wire_tests LABELS integration server)

find_package(nlohmann_json REQUIRED)
add_executable(kvp_plan_cli_tests kvp_plan_cli_test.cc)
target_link_libraries(kvp_plan_cli_tests PRIVATE kvp_test_support GTest::gtest_main
                      nlohmann_json::nlohmann_json)
target_compile_definitions(kvp_plan_cli_tests PRIVATE
  KVP_DEPLOY_DIR="${PROJECT_SOURCE_DIR}/deploy"
  KVP_PDDL_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/pddl/data"
  KVP_PLAN_BIN="$<TARGET_FILE:kvp-plan>")
add_dependencies(kvp_plan_cli_tests kvp-plan)
kvp_warnings(kvp_plan_cli_tests)
kvp_discover_tests(kvp_plan_cli_tests LABELS unit server cli)

# The pictures kvp-scene (over loopback DDS, domains 186-188, with kvp-sim) and kvp-plan --gltf
# write, read back.
add_executable(kvp_scene_cli_tests scene_cli_test.cc)
target_link_libraries(kvp_scene_cli_tests PRIVATE kvp_server_core kvp_test_support GTest::gtest_main
                      nlohmann_json::nlohmann_json)
target_include_directories(kvp_scene_cli_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
target_compile_definitions(kvp_scene_cli_tests PRIVATE
  KVP_DEPLOY_DIR="${PROJECT_SOURCE_DIR}/deploy"
  KVP_SIM_BIN="$<TARGET_FILE:kvp-sim>"
  KVP_SCENE_BIN="$<TARGET_FILE:kvp-scene>"
  KVP_PLAN_BIN="$<TARGET_FILE:kvp-plan>")
add_dependencies(kvp_scene_cli_tests kvp-sim kvp-scene kvp-plan)
kvp_warnings(kvp_scene_cli_tests)
kvp_discover_tests(kvp_scene_cli_tests LABELS integration server)
