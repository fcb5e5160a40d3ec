// Helpers shared by the motion tests: the project's models and small hand-written URDFs.
#pragma once

#include <gtest/gtest.h>

#include <string>

#include "geometry/motion/robot_model.h"
#include "geometry/motion/urdf_loader.h"

namespace kvp::geometry::testing {

inline std::string models_dir() { return KVP_MODELS_DIR; }

inline RobotModel load_model(const std::string& file) {
  auto model = load_robot_model(models_dir() + "/" + file);
  if (!model) {
    ADD_FAILURE() << model.error().message;
    throw std::runtime_error(model.error().message);
  }
  return std::move(*model);
}

inline RobotModel katana() { return load_model("katana_robotino.urdf"); }
inline RobotModel lwr() { return load_model("lwr_table.urdf"); }

}  // namespace kvp::geometry::testing
