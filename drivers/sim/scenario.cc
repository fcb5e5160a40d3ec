#include "drivers/sim/scenario.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include "drivers/role.h"
#include "geometry/util/strict_yaml.h"

namespace kvp::drivers::sim {
namespace {

// The keys each section of a scenario allows (format: drivers/README.md). A new key is one
// line in its section's table plus the line that reads it; any other key is an error with the
// file, line and column, the closest allowed key and the list.
constexpr std::string_view kTopKeys[] = {"name",   "locations", "objects",
                                         "robots", "actions",   "faults"};
constexpr std::string_view kLocationKeys[] = {"name", "pose", "yaw"};
constexpr std::string_view kObjectKeys[] = {"id",   "type", "shape",      "at",
                                            "pose", "yaw",  "attributes", "hidden"};
constexpr std::string_view kRobotKeys[] = {"id", "base_pose", "joints"};
constexpr std::string_view kActionKeys[] = {"role",         "effect",    "object_arg",
                                            "location_arg", "attribute", "duration",
                                            "height",       "standoff",  "tolerance"};
constexpr std::string_view kFaultKeys[] = {"action", "execution", "robot", "reason",
                                           "at",     "displace",  "to"};

using util::value;

// Errors carry the node's position and the path of the entry ("objects[2].pose").
[[noreturn]] void fail(const YAML::Node& node, const std::string& where, const std::string& why) {
  util::fail(node, fmt::format("{}: {}", where, why));
}

std::vector<double> numbers(const YAML::Node& n, const std::string& where) {
  if (!n.IsSequence()) fail(n, where, "expected a list of numbers");
  std::vector<double> out;
  for (size_t i = 0; i < n.size(); ++i) {
    const double v = value<double>(n[i], where);
    if (!std::isfinite(v)) fail(n[i], where, "is not finite");
    out.push_back(v);
  }
  return out;
}

// [x, y, z] (identity orientation, or `yaw` radians about +z), or [x, y, z, qx, qy, qz, qw].
msg::Pose pose(const YAML::Node& parent, const std::string& where) {
  if (!parent["pose"]) fail(parent, where, "'pose' (or 'at') is missing");
  const auto v = numbers(parent["pose"], where + ".pose");
  msg::Pose p;
  if (v.size() != 3 && v.size() != 7)
    fail(parent["pose"], where + ".pose", "expected 3 or 7 numbers");
  p.position = {v[0], v[1], v[2]};
  if (v.size() == 7) {
    const double n = std::sqrt(v[3] * v[3] + v[4] * v[4] + v[5] * v[5] + v[6] * v[6]);
    if (std::abs(n - 1) > 1e-3) {
      fail(parent["pose"], where + ".pose", "orientation is not a unit quaternion");
    }
    p.orientation = {v[3] / n, v[4] / n, v[5] / n, v[6] / n};
  } else if (parent["yaw"]) {
    const double yaw = value<double>(parent["yaw"], where + ".yaw");
    p.orientation = {0, 0, std::sin(yaw / 2), std::cos(yaw / 2)};
  }
  return p;
}

std::vector<msg::KeyValue> attributes(const YAML::Node& n, const std::string& where) {
  std::vector<msg::KeyValue> out;
  if (!n) return out;
  if (!n.IsMap()) fail(n, where, "expected a map of attributes");
  for (const auto& kv : n) {
    out.push_back({value<std::string>(kv.first, where), value<std::string>(kv.second, where)});
  }
  return out;
}

std::string required(const YAML::Node& n, const char* key, const std::string& where) {
  if (!n[key]) fail(n, where, fmt::format("'{}' is missing", key));
  return value<std::string>(n[key], where + "." + key);
}

template <typename T>
void optional(const YAML::Node& n, const char* key, const std::string& where, T& out) {
  if (n[key]) out = value<T>(n[key], where + "." + key);
}

// A list section: absent, or a sequence (each entry a map of `keys`).
YAML::Node list(const YAML::Node& root, const char* key) {
  const YAML::Node n = root[key];
  if (n && !n.IsSequence() && !n.IsNull()) fail(n, key, "expected a list");
  return n;
}

Scenario parse(const YAML::Node& root) {
  Scenario s;
  if (!root.IsMap()) util::fail(root, "scenario: expected a map at the top level");
  util::check_keys(root, kTopKeys, "the top level");
  optional(root, "name", "name", s.name);
  std::set<std::string> locations;
  const YAML::Node location_list = list(root, "locations");
  for (size_t i = 0; location_list && i < location_list.size(); ++i) {
    const auto n = location_list[i];
    const auto where = fmt::format("locations[{}]", i);
    util::check_keys(n, kLocationKeys, where);
    msg::NamedLocation l{required(n, "name", where), pose(n, where)};
    if (!locations.insert(l.name).second) fail(n, where, fmt::format("duplicate '{}'", l.name));
    s.locations.push_back(std::move(l));
  }
  std::set<std::string> ids;
  const YAML::Node object_list = list(root, "objects");
  for (size_t i = 0; object_list && i < object_list.size(); ++i) {
    const auto n = object_list[i];
    const auto where = fmt::format("objects[{}]", i);
    util::check_keys(n, kObjectKeys, where);
    ObjectSpec o;
    o.state.id = required(n, "id", where);
    if (!ids.insert(o.state.id).second) fail(n, where, fmt::format("duplicate '{}'", o.state.id));
    o.state.type = "object";
    optional(n, "type", where, o.state.type);
    optional(n, "shape", where, o.state.shape);
    if (n["at"]) {
      // Placed at a named location: the location's pose.
      const auto at = value<std::string>(n["at"], where + ".at");
      auto it = std::find_if(s.locations.begin(), s.locations.end(),
                             [&](const auto& l) { return l.name == at; });
      if (it == s.locations.end()) {
        fail(n["at"], where + ".at", fmt::format("unknown location '{}'", at));
      }
      o.state.pose = it->pose;
    } else {
      o.state.pose = pose(n, where);
    }
    o.state.attributes = attributes(n["attributes"], where + ".attributes");
    o.hidden = attributes(n["hidden"], where + ".hidden");
    s.objects.push_back(std::move(o));
  }
  std::set<std::string> robot_ids;
  const YAML::Node robot_list = list(root, "robots");
  for (size_t i = 0; robot_list && i < robot_list.size(); ++i) {
    const auto n = robot_list[i];
    const auto where = fmt::format("robots[{}]", i);
    util::check_keys(n, kRobotKeys, where);
    msg::RobotState r;
    r.id = required(n, "id", where);
    if (!robot_ids.insert(r.id).second) fail(n, where, fmt::format("duplicate '{}'", r.id));
    if (n["base_pose"]) {
      const auto v = numbers(n["base_pose"], where + ".base_pose");
      if (v.size() != 3) fail(n["base_pose"], where + ".base_pose", "expected [x, y, theta]");
      r.base_pose = {v[0], v[1], v[2]};
    }
    if (const YAML::Node joints = n["joints"]) {
      if (!joints.IsMap()) fail(joints, where + ".joints", "expected a map of joint positions");
      for (const auto& kv : joints) {
        r.joint_names.push_back(value<std::string>(kv.first, where + ".joints"));
        r.joint_positions.push_back(
            value<double>(kv.second, where + ".joints." + r.joint_names.back()));
      }
    }
    s.robots.push_back(std::move(r));
  }
  const YAML::Node action_map = root["actions"];
  if (action_map && !action_map.IsMap() && !action_map.IsNull()) {
    fail(action_map, "actions", "expected a map");
  }
  for (const auto& kv : action_map) {
    ActionSpec a;
    a.name = value<std::string>(kv.first, "actions");
    const auto n = kv.second;
    const auto where = fmt::format("actions.{}", a.name);
    util::check_keys(n, kActionKeys, where);
    const auto role = parse_role(required(n, "role", where));
    if (!role) fail(n["role"], where + ".role", "expected base, arm or force_sensor");
    a.role = *role;
    const auto effect = parse_effect(required(n, "effect", where));
    if (!effect) {
      fail(n["effect"], where + ".effect",
           "expected none, move_base, pick, place, lift, transfer, sense_bool, sense_value or "
           "observe");
    }
    a.effect = *effect;
    optional(n, "object_arg", where, a.object_arg);
    optional(n, "location_arg", where, a.location_arg);
    optional(n, "attribute", where, a.attribute);
    optional(n, "duration", where, a.duration);
    optional(n, "height", where, a.height);
    optional(n, "standoff", where, a.standoff);
    optional(n, "tolerance", where, a.tolerance);
    a.sense_value = a.effect == Effect::kSenseValue;
    if ((a.effect == Effect::kSenseBool || a.effect == Effect::kSenseValue) && !a.senses()) {
      fail(n, where, "a sensing effect needs 'attribute'");
    }
    const bool needs_object = a.effect == Effect::kPick || a.effect == Effect::kPlace ||
                              a.effect == Effect::kLift || a.effect == Effect::kTransfer ||
                              a.effect == Effect::kObserve || a.senses();
    const bool needs_location = a.effect == Effect::kMoveBase || a.effect == Effect::kPlace ||
                                a.effect == Effect::kTransfer;
    if (needs_object && a.object_arg < 0) fail(n, where, "this effect needs 'object_arg'");
    if (needs_location && a.location_arg < 0) fail(n, where, "this effect needs 'location_arg'");
    if (!std::isfinite(a.duration) || a.duration < 0) {
      fail(n["duration"], where + ".duration", "must be >= 0");
    }
    s.actions.emplace(a.name, std::move(a));
  }
  const YAML::Node fault_list = list(root, "faults");
  for (size_t i = 0; fault_list && i < fault_list.size(); ++i) {
    const auto n = fault_list[i];
    const auto where = fmt::format("faults[{}]", i);
    util::check_keys(n, kFaultKeys, where);
    FaultSpec f;
    f.action = required(n, "action", where);
    if (!s.actions.contains(f.action)) {
      fail(n["action"], where + ".action", fmt::format("'{}' is not in actions", f.action));
    }
    optional(n, "execution", where, f.execution);
    optional(n, "robot", where, f.robot);
    if (!f.robot.empty() && !robot_ids.contains(f.robot)) {
      fail(n["robot"], where + ".robot", fmt::format("'{}' is not in robots", f.robot));
    }
    optional(n, "reason", where, f.reason);
    optional(n, "at", where, f.at);
    if (!(f.at >= 0 && f.at <= 1)) fail(n["at"], where + ".at", "must be within 0..1");
    if (n["displace"] || n["to"]) {
      f.displace = required(n, "displace", where);
      f.to = required(n, "to", where);
      if (!locations.contains(f.to)) {
        fail(n["to"], where + ".to", fmt::format("unknown location '{}'", f.to));
      }
    }
    s.faults.push_back(std::move(f));
  }
  return s;
}

}  // namespace

std::string_view effect_name(Effect effect) {
  switch (effect) {
    case Effect::kNone:
      return "none";
    case Effect::kMoveBase:
      return "move_base";
    case Effect::kPick:
      return "pick";
    case Effect::kPlace:
      return "place";
    case Effect::kLift:
      return "lift";
    case Effect::kTransfer:
      return "transfer";
    case Effect::kSenseBool:
      return "sense_bool";
    case Effect::kSenseValue:
      return "sense_value";
    case Effect::kObserve:
      return "observe";
  }
  return "none";
}

std::optional<Effect> parse_effect(std::string_view name) {
  for (auto e : {Effect::kNone, Effect::kMoveBase, Effect::kPick, Effect::kPlace, Effect::kLift,
                 Effect::kTransfer, Effect::kSenseBool, Effect::kSenseValue, Effect::kObserve}) {
    if (effect_name(e) == name) return e;
  }
  return std::nullopt;
}

std::vector<std::string> Scenario::actions_of(msg::Role role) const {
  std::vector<std::string> out;
  for (const auto& [name, a] : actions) {
    if (a.role == role) out.push_back(name);
  }
  return out;
}

Result<Scenario> parse_scenario(const std::string& yaml, const std::string& origin) {
  try {
    return parse(YAML::Load(yaml));
  } catch (const util::YamlError& e) {
    return std::unexpected(Error{util::located(origin, e)});
  } catch (const YAML::Exception& e) {
    return std::unexpected(Error{util::located(origin, e)});
  }
}

Result<Scenario> load_scenario(const std::string& path) {
  std::ifstream in(path);
  if (!in) return std::unexpected(Error{fmt::format("cannot read scenario '{}'", path)});
  std::stringstream text;
  text << in.rdbuf();
  return parse_scenario(text.str(), path);
}

msg::ObjectState fault_to_object(const FaultSpec& fault, size_t index) {
  msg::ObjectState o;
  o.id = fmt::format("fault/{}", index);
  o.type = kFaultType;
  o.attributes = {{"action", fault.action},
                  {"execution", std::to_string(fault.execution)},
                  {"robot", fault.robot},
                  {"reason", fault.reason},
                  {"at", fmt::format("{}", fault.at)},
                  {"displace", fault.displace},
                  {"to", fault.to}};
  return o;
}

std::optional<FaultSpec> fault_from_object(const msg::ObjectState& object) {
  if (object.type != kFaultType) return std::nullopt;
  FaultSpec f;
  try {
    for (const auto& kv : object.attributes) {
      if (kv.key == "action") f.action = kv.value;
      if (kv.key == "execution") f.execution = static_cast<uint32_t>(std::stoul(kv.value));
      if (kv.key == "robot") f.robot = kv.value;
      if (kv.key == "reason") f.reason = kv.value;
      if (kv.key == "at") f.at = std::stod(kv.value);
      if (kv.key == "displace") f.displace = kv.value;
      if (kv.key == "to") f.to = kv.value;
    }
  } catch (const std::exception&) {
    return std::nullopt;
  }
  if (f.action.empty()) return std::nullopt;
  return f;
}

}  // namespace kvp::drivers::sim
