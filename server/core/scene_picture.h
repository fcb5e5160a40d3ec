#pragma once
/// @file
/// The picture of a world-state sample (kvp-scene): tables inferred from the supports the world
/// names (support_tables.h), the objects where the world puts them, and each robot with its real
/// links (its URDF's collision geometry) at the world's base pose and joint values.
///
/// The world state names robots and joints but not their model: a robot is drawn with the first
/// of the loaded models that has every joint the world reports for it (the shipped models have
/// disjoint joint names: katana_* for the Robotino + Katana, lwr_* for the LWR on its table).
/// A robot no model fits is drawn as nothing and reported, not guessed.
///
/// Ownership: a ModelSet owns its models; nodes refer to nothing (copies). Thread safety: a
/// ModelSet is immutable after load(); picture_nodes is reentrant.

#include <expected>
#include <memory>
#include <string>
#include <vector>

#include "geometry/export.h"
#include "geometry/motion/robot_geometry.h"
#include "geometry/motion/robot_model.h"
#include "server/core/motion_payload.h"
#include "server/core/support_tables.h"

namespace kvp::server::core {

class ModelSet {
 public:
  /// Errors name the file that does not load.
  static std::expected<ModelSet, std::string> load(const std::vector<std::string>& urdf_paths);

  struct Model {
    std::string path;
    std::unique_ptr<geometry::RobotModel> model;  // heap: geometry refers to it
    std::unique_ptr<geometry::RobotGeometry> geometry;
  };
  /// The first model with every name in `joint_names` as a movable joint; nullptr if none (or
  /// `joint_names` is empty and there is more than one model).
  const Model* match(const std::vector<std::string>& joint_names) const;
  const std::vector<Model>& models() const { return models_; }

 private:
  std::vector<Model> models_;
};

struct PictureRobot {
  std::string id;
  Se2 base;  ///< X_WB as (x, y, yaw): m, m, rad
  std::vector<std::string> joint_names;
  std::vector<double> joint_positions;  ///< rad or m, one per name
};

struct WorldPicture {
  std::vector<SupportObject> objects;  ///< drawn with role movable
  std::vector<SupportLocation> locations;
  std::vector<PictureRobot> robots;
};

/// A robot as drawn: its model (owned by the ModelSet) and configuration.
struct DrawnRobot {
  std::string id;
  const ModelSet::Model* model = nullptr;
  Eigen::VectorXd q;
  Se2 base;
};

struct PictureNodes {
  std::vector<geometry::ExportNode> nodes;
  std::vector<DrawnRobot> robots;
  std::vector<SupportTable> tables;
  std::vector<std::string> skipped;  ///< what was not drawn, and why
};

/// Tables (role static, "table_<location>"), objects (movable, by id), robots ("robot:<id>"
/// with its links). A robot whose joint values fall outside its model's limits is skipped with
/// the joint named.
PictureNodes picture_nodes(const WorldPicture& world, const ModelSet& models,
                           const SupportOptions& options = {});

/// A plan step's motion to sweep in a picture.
struct StepMotion {
  unsigned revision = 0;
  unsigned step = 0;
  std::string robot_id;  ///< "" when the plan names none: the picture's only robot
  MotionPayload motion;
  bool has_base =
      false;  ///< false: the arm moves where the robot stands now (motion.base_goal unused)
};

/// Adds "swept r<revision>-s<step>" (role swept) for each motion that moves the arm, with the
/// drawn robot's model, its joints not in the motion at their current values. Motions of a robot
/// not drawn, or that fail to sweep (naming the step), are reported in `picture.skipped`.
void append_plan_sweeps(PictureNodes& picture, const std::vector<StepMotion>& motions);

}  // namespace kvp::server::core
