# kvp_server_core: the planning core (knowledge + geometry joined through the extern interface;
# no DDS), callable in-process. kvp_server: the execution engine and the DDS shell around it.

add_library(kvp_server_core STATIC
  core/planning_core.cc
  core/plan_export.cc
  core/world_facts.cc
  core/geometric_world.cc
  core/geometric_oracle.cc
  core/motion_payload.cc core/swept_export.cc core/scene_export.cc core/support_tables.cc
  core/scene_picture.cc)
target_link_libraries(kvp_server_core PUBLIC kvp_knowledge kvp_geometry fmt::fmt)
target_link_libraries(kvp_server_core PUBLIC kvp_motion)
kvp_expose_headers(kvp_server_core server)
kvp_warnings(kvp_server_core)

add_library(kvp_server STATIC
  engine/agent_registry.cc
  engine/engine.cc
  engine/dispatch.cc
  shell/config.cc
  shell/supervision_config.cc
  shell/core_planner.cc
  shell/follower.cc
  shell/leadership.cc
  shell/resume_json.cc
  shell/robot_distances.cc
  shell/journal.cc
  shell/request_origin.cc
  shell/server.cc
  shell/slot_ring.cc
  shell/worker_pool.cc
  shell/world_file.cc
  shell/world_scene.cc)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json REQUIRED)
target_link_libraries(kvp_server PUBLIC kvp_server_core kvp_idl
                      PRIVATE kvp_util yaml-cpp nlohmann_json::nlohmann_json)
kvp_warnings(kvp_server)

find_package(CLI11 REQUIRED)
add_executable(kvp-server tools/kvp_server_main.cc)
target_link_libraries(kvp-server PRIVATE kvp_server kvp_version CLI11::CLI11)
kvp_warnings(kvp-server)

add_executable(kvp-scene tools/kvp_scene_main.cc)
target_link_libraries(kvp-scene PRIVATE kvp_server kvp_plan_schema kvp_version CLI11::CLI11)
target_compile_definitions(kvp-scene PRIVATE KVP_MODELS_DIR="${PROJECT_SOURCE_DIR}/deploy/models")
kvp_warnings(kvp-scene)

# kvp-plan: plan from files (KVP language or PDDL), optionally with geometry and motions.
add_executable(kvp-plan tools/kvp_plan_main.cc tools/plan_documents.cc tools/world_robot.cc
                        tools/process_age.cc)
target_link_libraries(kvp-plan PRIVATE kvp_server kvp_pddl kvp_plan_schema kvp_version CLI11::CLI11
                      yaml-cpp)
target_compile_definitions(kvp-plan PRIVATE KVP_MODELS_DIR="${PROJECT_SOURCE_DIR}/deploy/models")
kvp_warnings(kvp-plan)
