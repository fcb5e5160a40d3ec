#include "drivers/sim/effects.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <fmt/format.h>

namespace kvp::drivers::sim {
namespace {

double yaw_of(const msg::Quaternion& q) {
  return std::atan2(2 * (q.w * q.z + q.x * q.y), 1 - 2 * (q.y * q.y + q.z * q.z));
}

msg::Quaternion mul(const msg::Quaternion& a, const msg::Quaternion& b) {
  return {
      a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y, a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x,
      a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w, a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z};
}

double wrap(double a) { return std::remainder(a, 2 * std::numbers::pi); }

const msg::ObjectState* find_object(const msg::WorldState& w, const std::string& id) {
  for (const auto& o : w.objects) {
    if (o.id == id && o.type != kFaultType) return &o;
  }
  return nullptr;
}

const msg::RobotState* find_robot(const msg::WorldState& w, const std::string& id) {
  for (const auto& r : w.robots) {
    if (r.id == id) return &r;
  }
  return nullptr;
}

const msg::NamedLocation* find_location(const msg::WorldState& w, const std::string& name) {
  for (const auto& l : w.locations) {
    if (l.name == name) return &l;
  }
  return nullptr;
}

Effects failed(std::string why) {
  Effects e;
  e.outcome = StepOutcome::failed(std::move(why));
  return e;
}

}  // namespace

const std::string* find_attribute(const msg::ObjectState& object, const std::string& key) {
  for (const auto& kv : object.attributes) {
    if (kv.key == key) return &kv.value;
  }
  return nullptr;
}

std::optional<bool> parse_bool(const std::string& value) {
  if (value == "true" || value == "yes" || value == "1") return true;
  if (value == "false" || value == "no" || value == "0") return false;
  return std::nullopt;
}

msg::Pose2D interpolate(const msg::Pose2D& a, const msg::Pose2D& b, double f) {
  f = std::clamp(f, 0.0, 1.0);
  return {a.x + (b.x - a.x) * f, a.y + (b.y - a.y) * f,
          wrap(a.theta + wrap(b.theta - a.theta) * f)};
}

msg::Pose carry(const msg::Pose& pose, const msg::Pose2D& from, const msg::Pose2D& to) {
  const double d = to.theta - from.theta;
  const double dx = pose.position.x - from.x, dy = pose.position.y - from.y;
  msg::Pose out = pose;
  out.position.x = to.x + std::cos(d) * dx - std::sin(d) * dy;
  out.position.y = to.y + std::sin(d) * dx + std::cos(d) * dy;
  out.orientation = mul({0, 0, std::sin(d / 2), std::cos(d / 2)}, pose.orientation);
  return out;
}

std::optional<msg::WorldState> displacement(const msg::WorldState& truth, const std::string& object,
                                            const std::string& location) {
  const auto* o = find_object(truth, object);
  const auto* l = find_location(truth, location);
  if (o == nullptr || l == nullptr) return std::nullopt;
  msg::WorldState change;
  msg::ObjectState moved;
  moved.id = o->id;
  moved.pose = l->pose;
  moved.attributes = {{kHeldBy, ""}};
  change.objects.push_back(std::move(moved));
  return change;
}

Effects compute_effects(const ActionSpec& spec, const std::vector<std::string>& arguments,
                        const msg::WorldState& truth, const std::string& robot_id,
                        const std::vector<msg::BaseTrajectoryPoint>& base_path) {
  const auto arg = [&](int i) -> const std::string* {
    return i >= 0 && static_cast<size_t>(i) < arguments.size() ? &arguments[i] : nullptr;
  };
  if ((spec.object_arg >= 0 && !arg(spec.object_arg)) ||
      (spec.location_arg >= 0 && !arg(spec.location_arg))) {
    return failed(fmt::format("{}: expected at least {} arguments, got {}", spec.name,
                              std::max(spec.object_arg, spec.location_arg) + 1, arguments.size()));
  }
  const msg::ObjectState* object = nullptr;
  if (spec.object_arg >= 0) {
    object = find_object(truth, *arg(spec.object_arg));
    if (!object) return failed(fmt::format("no object '{}' in the world", *arg(spec.object_arg)));
  }
  const msg::NamedLocation* location = nullptr;
  if (spec.location_arg >= 0) {
    location = find_location(truth, *arg(spec.location_arg));
    if (!location) {
      return failed(fmt::format("no location '{}' in the world", *arg(spec.location_arg)));
    }
  }
  const msg::RobotState* robot = find_robot(truth, robot_id);
  const auto held_by = [&](const msg::ObjectState& o) {
    const auto* h = find_attribute(o, kHeldBy);
    return h ? *h : std::string();
  };

  Effects e;
  switch (spec.effect) {
    case Effect::kNone:
      break;
    case Effect::kMoveBase: {
      if (!robot) return failed(fmt::format("no robot '{}' in the world", robot_id));
      msg::RobotState moved = *robot;
      if (!base_path.empty()) {
        moved.base_pose = base_path.back().pose;
      } else {
        const double yaw = yaw_of(location->pose.orientation);
        moved.base_pose = {location->pose.position.x - spec.standoff * std::cos(yaw),
                           location->pose.position.y - spec.standoff * std::sin(yaw), yaw};
      }
      e.base_start = robot->base_pose;
      e.moves_base = true;
      e.changes.robots.push_back(std::move(moved));
      break;
    }
    case Effect::kPick: {
      for (const auto& o : truth.objects) {
        if (o.type != kFaultType && held_by(o) == robot_id) {
          return failed(fmt::format("cannot pick '{}': the hand of {} holds '{}'", object->id,
                                    robot_id, o.id));
        }
      }
      if (const auto h = held_by(*object); !h.empty()) {
        return failed(fmt::format("cannot pick '{}': {} holds it", object->id, h));
      }
      msg::ObjectState picked;
      picked.id = object->id;
      picked.pose = object->pose;
      picked.attributes = {{kHeldBy, robot_id}};
      e.changes.objects.push_back(std::move(picked));
      break;
    }
    case Effect::kPlace:
    case Effect::kLift:
    case Effect::kTransfer: {
      if (held_by(*object) != robot_id) {
        return failed(fmt::format("cannot {} '{}': it is not in the hand of {}",
                                  effect_name(spec.effect), object->id, robot_id));
      }
      msg::ObjectState moved;
      moved.id = object->id;
      if (spec.effect == Effect::kPlace) {
        moved.pose = location->pose;
        moved.attributes = {{kHeldBy, ""}};
      } else if (spec.effect == Effect::kTransfer) {
        moved.pose = location->pose;
        moved.pose.position.z += spec.height;
        moved.attributes = {{kHeldBy, robot_id}};
      } else {
        moved.pose = object->pose;
        moved.pose.position.z += spec.height;
        moved.attributes = {{kHeldBy, robot_id}};
      }
      e.changes.objects.push_back(std::move(moved));
      break;
    }
    case Effect::kObserve: {
      if (location) {
        const auto& a = object->pose.position;
        const auto& b = location->pose.position;
        const double d = std::hypot(a.x - b.x, a.y - b.y, a.z - b.z);
        if (d > spec.tolerance) {
          return failed(
              fmt::format("'{}' is not at '{}' ({:.3f} m away)", object->id, location->name, d));
        }
      }
      break;
    }
    case Effect::kSenseBool:
    case Effect::kSenseValue:
      break;
  }
  if (spec.senses()) {
    const auto* value = find_attribute(*object, spec.attribute);
    if (!value) {
      return failed(fmt::format("'{}' has no attribute '{}' to sense", object->id, spec.attribute));
    }
    if (spec.sense_value) {
      e.outcome.outcome = {msg::OutcomeKind::kValue, false, *value};
    } else {
      const auto flag = parse_bool(*value);
      if (!flag) {
        return failed(fmt::format("attribute '{}' of '{}' is '{}', not a boolean", spec.attribute,
                                  object->id, *value));
      }
      e.outcome.outcome = {msg::OutcomeKind::kBool, *flag, ""};
    }
  }
  return e;
}

void add_joint_goal(Effects& effects, const msg::WorldState& truth, const std::string& robot_id,
                    const msg::JointTrajectory& trajectory) {
  if (trajectory.points.empty()) return;
  const msg::RobotState* robot = find_robot(truth, robot_id);
  if (!robot) return;
  auto it = std::find_if(effects.changes.robots.begin(), effects.changes.robots.end(),
                         [&](const auto& r) { return r.id == robot_id; });
  if (it == effects.changes.robots.end()) {
    effects.changes.robots.push_back(*robot);
    it = std::prev(effects.changes.robots.end());
  }
  const auto& goal = trajectory.points.back().positions;
  for (size_t i = 0; i < trajectory.joint_names.size() && i < goal.size(); ++i) {
    auto j = std::find(it->joint_names.begin(), it->joint_names.end(), trajectory.joint_names[i]);
    if (j == it->joint_names.end()) {
      it->joint_names.push_back(trajectory.joint_names[i]);
      it->joint_positions.push_back(goal[i]);
    } else {
      it->joint_positions[static_cast<size_t>(j - it->joint_names.begin())] = goal[i];
    }
  }
}

bool reflects(const msg::WorldState& truth, const msg::WorldState& changes) {
  const auto near = [](double a, double b) { return std::abs(a - b) <= 1e-6; };
  for (const auto& c : changes.objects) {
    const auto* o = find_object(truth, c.id);
    if (!o) return false;
    const auto& p = o->pose.position;
    if (!near(p.x, c.pose.position.x) || !near(p.y, c.pose.position.y) ||
        !near(p.z, c.pose.position.z)) {
      return false;
    }
    for (const auto& kv : c.attributes) {
      const auto* v = find_attribute(*o, kv.key);
      if (kv.value.empty() ? v != nullptr : (!v || *v != kv.value)) return false;
    }
  }
  for (const auto& c : changes.robots) {
    const auto* r = find_robot(truth, c.id);
    if (!r || !near(r->base_pose.x, c.base_pose.x) || !near(r->base_pose.y, c.base_pose.y) ||
        !near(r->base_pose.theta, c.base_pose.theta)) {
      return false;
    }
    for (size_t i = 0; i < c.joint_names.size() && i < c.joint_positions.size(); ++i) {
      auto j = std::find(r->joint_names.begin(), r->joint_names.end(), c.joint_names[i]);
      if (j == r->joint_names.end() ||
          !near(r->joint_positions[static_cast<size_t>(j - r->joint_names.begin())],
                c.joint_positions[i])) {
        return false;
      }
    }
  }
  return true;
}

}  // namespace kvp::drivers::sim
