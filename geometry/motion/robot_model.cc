#include "geometry/motion/robot_model.h"

#include <fmt/format.h>
#include <cmath>
#include <limits>
#include <numeric>

namespace kvp::geometry {
namespace {

bool is_movable(JointType type) { return type != JointType::kFixed; }

int find_root(std::vector<int>& parent, int i) {
  while (parent[i] != i) {
    parent[i] = parent[parent[i]];
    i = parent[i];
  }
  return i;
}

Result<void> check_limits(const Joint& joint) {
  const JointLimits& l = joint.limits;
  if (joint.type == JointType::kContinuous) {
    if (!(l.max_velocity > 0.0) || !std::isfinite(l.max_velocity)) {
      return make_error(ErrorCode::kInvalidArgument,
                        fmt::format("joint '{}': velocity limit {} must be finite and > 0",
                                    joint.name, l.max_velocity));
    }
  } else {
    if (!std::isfinite(l.lower) || !std::isfinite(l.upper) || l.lower > l.upper) {
      return make_error(ErrorCode::kInvalidArgument,
                        fmt::format("joint '{}': position limits [{}, {}] must be finite with "
                                    "lower <= upper",
                                    joint.name, l.lower, l.upper));
    }
    if (!(l.max_velocity > 0.0) || !std::isfinite(l.max_velocity)) {
      return make_error(ErrorCode::kInvalidArgument,
                        fmt::format("joint '{}': velocity limit {} must be finite and > 0",
                                    joint.name, l.max_velocity));
    }
  }
  if (l.has_acceleration && (!(l.max_acceleration > 0.0) || !std::isfinite(l.max_acceleration))) {
    return make_error(ErrorCode::kInvalidArgument,
                      fmt::format("joint '{}': acceleration limit {} must be finite and > 0",
                                  joint.name, l.max_acceleration));
  }
  if (!joint.axis.allFinite() || std::abs(joint.axis.norm() - 1.0) > 1e-6) {
    return make_error(ErrorCode::kInvalidArgument,
                      fmt::format("joint '{}': axis must be a unit vector", joint.name));
  }
  return {};
}

}  // namespace

std::string_view to_string(JointType type) {
  switch (type) {
    case JointType::kFixed:
      return "fixed";
    case JointType::kRevolute:
      return "revolute";
    case JointType::kContinuous:
      return "continuous";
    case JointType::kPrismatic:
      return "prismatic";
  }
  return "unknown";
}

Result<RobotModel> RobotModel::create(RobotModelData data) {
  RobotModel model;
  model.name_ = std::move(data.name);
  model.links_ = std::move(data.links);
  model.joints_ = std::move(data.joints);
  model.chains_ = std::move(data.chains);
  model.mobile_base_link_ = std::move(data.mobile_base_link);

  if (model.links_.empty()) {
    return make_error(ErrorCode::kInvalidArgument,
                      fmt::format("robot '{}' has no links", model.name_));
  }
  for (int i = 0; i < static_cast<int>(model.links_.size()); ++i) {
    Link& link = model.links_[i];
    link.parent_joint = -1;
    link.child_joints.clear();
    if (!model.link_by_name_.emplace(link.name, i).second) {
      return make_error(ErrorCode::kDuplicateName,
                        fmt::format("robot '{}': link '{}' defined twice", model.name_, link.name));
    }
    for (const CollisionShape& shape : link.collision) {
      if (!shape.size.allFinite() || (shape.size.array() <= 0.0).any()) {
        return make_error(ErrorCode::kInvalidArgument,
                          fmt::format("link '{}': collision '{}' has a non-positive or "
                                      "non-finite size",
                                      link.name, shape.name));
      }
    }
  }
  for (int j = 0; j < static_cast<int>(model.joints_.size()); ++j) {
    Joint& joint = model.joints_[j];
    if (!model.joint_by_name_.emplace(joint.name, j).second) {
      return make_error(
          ErrorCode::kDuplicateName,
          fmt::format("robot '{}': joint '{}' defined twice", model.name_, joint.name));
    }
    if (joint.parent_link < 0 || joint.parent_link >= static_cast<int>(model.links_.size()) ||
        joint.child_link < 0 || joint.child_link >= static_cast<int>(model.links_.size())) {
      return make_error(ErrorCode::kNotFound,
                        fmt::format("joint '{}': parent or child link missing", joint.name));
    }
    Link& child = model.links_[joint.child_link];
    if (child.parent_joint >= 0) {
      return make_error(ErrorCode::kInvalidArgument,
                        fmt::format("link '{}' has two parent joints ('{}' and '{}')", child.name,
                                    model.joints_[child.parent_joint].name, joint.name));
    }
    child.parent_joint = j;
    model.links_[joint.parent_link].child_joints.push_back(j);
    if (is_movable(joint.type)) {
      if (auto ok = check_limits(joint); !ok) return std::unexpected(ok.error());
      if (joint.type == JointType::kContinuous) {
        joint.limits.lower = -std::numeric_limits<double>::infinity();
        joint.limits.upper = std::numeric_limits<double>::infinity();
      }
      joint.q_index = static_cast<int>(model.movable_joints_.size());
      model.movable_joints_.push_back(j);
    } else {
      joint.q_index = -1;
    }
  }

  // One root, and every link reachable from it (which also rules out cycles).
  int roots = 0;
  for (int i = 0; i < static_cast<int>(model.links_.size()); ++i) {
    if (model.links_[i].parent_joint < 0) {
      model.root_link_ = i;
      ++roots;
    }
  }
  if (roots != 1) {
    return make_error(
        ErrorCode::kInvalidArgument,
        fmt::format("robot '{}': {} root links, expected exactly one", model.name_, roots));
  }
  std::vector<int> stack{model.root_link_};
  std::vector<char> seen(model.links_.size(), 0);
  while (!stack.empty()) {
    const int l = stack.back();
    stack.pop_back();
    seen[l] = 1;
    // Reverse push keeps the URDF's child order in the traversal.
    const auto& children = model.links_[l].child_joints;
    for (auto it = children.rbegin(); it != children.rend(); ++it) {
      model.tree_order_.push_back(*it);
      stack.push_back(model.joints_[*it].child_link);
    }
  }
  // Depth-first order pushed joints when their parent was visited, so parents come first.
  for (int i = 0; i < static_cast<int>(model.links_.size()); ++i) {
    if (!seen[i]) {
      return make_error(ErrorCode::kInvalidArgument,
                        fmt::format("link '{}' is not connected to the root link '{}'",
                                    model.links_[i].name, model.links_[model.root_link_].name));
    }
  }

  for (const ChainSpec& chain : model.chains_) {
    for (const std::string* link : {&chain.base_link, &chain.tip_link}) {
      if (!model.find_link(*link)) {
        return make_error(
            ErrorCode::kNotFound,
            fmt::format("chain '{}': link '{}' not in robot '{}'", chain.name, *link, model.name_));
      }
    }
  }
  if (!model.mobile_base_link_.empty() && !model.find_link(model.mobile_base_link_)) {
    return make_error(ErrorCode::kNotFound, fmt::format("mobile base link '{}' not in robot '{}'",
                                                        model.mobile_base_link_, model.name_));
  }

  // Self-collision pairs: links rigidly joined through fixed joints form one body; bodies
  // joined by one movable joint are adjacent. Neither is checked.
  const int n = static_cast<int>(model.links_.size());
  std::vector<int> body(n);
  std::iota(body.begin(), body.end(), 0);
  for (const Joint& joint : model.joints_) {
    if (!is_movable(joint.type)) {
      body[find_root(body, joint.child_link)] = find_root(body, joint.parent_link);
    }
  }
  model.collision_enabled_.assign(static_cast<size_t>(n) * n, 1);
  auto disable = [&](int a, int b) {
    model.collision_enabled_[static_cast<size_t>(a) * n + b] = 0;
    model.collision_enabled_[static_cast<size_t>(b) * n + a] = 0;
  };
  std::vector<std::pair<int, int>> adjacent_bodies;
  for (const Joint& joint : model.joints_) {
    if (is_movable(joint.type)) {
      adjacent_bodies.emplace_back(find_root(body, joint.parent_link),
                                   find_root(body, joint.child_link));
    }
  }
  for (int a = 0; a < n; ++a) {
    for (int b = 0; b < n; ++b) {
      const int ba = find_root(body, a);
      const int bb = find_root(body, b);
      if (ba == bb) disable(a, b);
      for (const auto& [p, c] : adjacent_bodies) {
        if ((ba == p && bb == c) || (ba == c && bb == p)) disable(a, b);
      }
    }
  }
  for (const auto& [a, b] : data.disabled_collisions) {
    auto ia = model.find_link(a);
    auto ib = model.find_link(b);
    if (!ia || !ib) {
      return make_error(ErrorCode::kNotFound,
                        fmt::format("disabled collision pair ('{}', '{}'): link '{}' not in "
                                    "robot '{}'",
                                    a, b, ia ? b : a, model.name_));
    }
    disable(*ia, *ib);
  }
  return model;
}

std::optional<int> RobotModel::find_link(std::string_view name) const {
  auto it = link_by_name_.find(name);
  if (it == link_by_name_.end()) return std::nullopt;
  return it->second;
}

std::optional<int> RobotModel::find_joint(std::string_view name) const {
  auto it = joint_by_name_.find(name);
  if (it == joint_by_name_.end()) return std::nullopt;
  return it->second;
}

Result<int> RobotModel::link_index(std::string_view name) const {
  if (auto i = find_link(name)) return *i;
  return make_error(ErrorCode::kNotFound, fmt::format("link '{}' not in robot '{}'", name, name_));
}

Result<int> RobotModel::joint_index(std::string_view name) const {
  if (auto i = find_joint(name)) return *i;
  return make_error(ErrorCode::kNotFound, fmt::format("joint '{}' not in robot '{}'", name, name_));
}

const ChainSpec* RobotModel::find_chain(std::string_view name) const {
  for (const ChainSpec& chain : chains_) {
    if (chain.name == name) return &chain;
  }
  return nullptr;
}

Eigen::VectorXd RobotModel::lower_limits() const {
  Eigen::VectorXd v(dof());
  for (int i = 0; i < dof(); ++i) v[i] = joints_[movable_joints_[i]].limits.lower;
  return v;
}

Eigen::VectorXd RobotModel::upper_limits() const {
  Eigen::VectorXd v(dof());
  for (int i = 0; i < dof(); ++i) v[i] = joints_[movable_joints_[i]].limits.upper;
  return v;
}

Eigen::VectorXd RobotModel::max_velocities() const {
  Eigen::VectorXd v(dof());
  for (int i = 0; i < dof(); ++i) v[i] = joints_[movable_joints_[i]].limits.max_velocity;
  return v;
}

Eigen::VectorXd RobotModel::max_accelerations() const {
  Eigen::VectorXd v(dof());
  for (int i = 0; i < dof(); ++i) {
    const JointLimits& l = joints_[movable_joints_[i]].limits;
    v[i] = l.has_acceleration ? l.max_acceleration : std::numeric_limits<double>::infinity();
  }
  return v;
}

Eigen::VectorXd RobotModel::home_configuration() const {
  return Eigen::VectorXd::Zero(dof()).cwiseMax(lower_limits()).cwiseMin(upper_limits());
}

Result<void> RobotModel::check_configuration(const Eigen::VectorXd& q, double tolerance) const {
  if (q.size() != dof()) {
    return make_error(ErrorCode::kInvalidArgument,
                      fmt::format("robot '{}': configuration has {} entries, expected {}", name_,
                                  q.size(), dof()));
  }
  for (int i = 0; i < dof(); ++i) {
    const Joint& joint = joints_[movable_joints_[i]];
    if (!std::isfinite(q[i])) {
      return make_error(ErrorCode::kNonFinite,
                        fmt::format("joint '{}': position {} is not finite", joint.name, q[i]));
    }
    if (q[i] < joint.limits.lower - tolerance || q[i] > joint.limits.upper + tolerance) {
      return make_error(ErrorCode::kInvalidArgument,
                        fmt::format("joint '{}': position {} outside its limits [{}, {}]",
                                    joint.name, q[i], joint.limits.lower, joint.limits.upper));
    }
  }
  return {};
}

bool RobotModel::self_collision_enabled(int a, int b) const {
  const size_t n = links_.size();
  if (a < 0 || b < 0 || static_cast<size_t>(a) >= n || static_cast<size_t>(b) >= n) return false;
  return collision_enabled_[static_cast<size_t>(a) * n + b] != 0;
}

}  // namespace kvp::geometry
