# kvp_motion: robot models (URDF via urdfdom), kinematics, IK (Ceres), path planning (OMPL) and
# trajectories. See README.md in this folder.
find_package(Eigen3 REQUIRED)
find_package(urdfdom REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(Ceres REQUIRED)
find_package(ompl REQUIRED)

add_library(kvp_motion
  robot_model.cc
  urdf_loader.cc
  kinematics.cc
  inverse_kinematics.cc
  robot_geometry.cc
  robot_collision.cc
  ompl_support.cc
  ompl_logging.cc
  arm_planner.cc
  base_planner.cc
  trajectory.cc
  swept_check.cc
  arm_motion.cc
)
target_link_libraries(kvp_motion
  PUBLIC kvp_geometry Eigen3::Eigen fmt::fmt
  PRIVATE kvp_util spdlog::spdlog yaml-cpp Ceres::ceres ${OMPL_LIBRARIES} ${urdfdom_LIBRARIES}
)
target_include_directories(kvp_motion SYSTEM PRIVATE ${urdfdom_INCLUDE_DIRS} ${OMPL_INCLUDE_DIRS})
kvp_warnings(kvp_motion)
# Models shipped with the project, for tests, benchmarks and tools.
target_compile_definitions(kvp_motion PUBLIC
  $<BUILD_INTERFACE:KVP_MODELS_DIR="${PROJECT_SOURCE_DIR}/deploy/models">
  $<INSTALL_INTERFACE:KVP_MODELS_DIR="${CMAKE_INSTALL_FULL_DATADIR}/kvp/models">)
