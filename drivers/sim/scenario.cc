#include "drivers/sim/scenario.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include "drivers/role.h"

namespace kvp::drivers::sim {
namespace {

struct ParseError {
  std::string message;
};

[[noreturn]] void fail(const std::string& where, const std::string& why) {
  throw ParseError{fmt::format("{}: {}", where, why)};
}

std::vector<double> numbers(const YAML::Node& n, const std::string& where) {
  if (!n.IsSequence()) fail(where, "expected a list of numbers");
  std::vector<double> out;
  for (size_t i = 0; i < n.size(); ++i) {
    const double v = n[i].as<double>();
    if (!std::isfinite(v)) fail(where, "is not finite");
    out.push_back(v);
  }
  return out;
}

// [x, y, z] (identity orientation, or `yaw` radians about +z), or [x, y, z, qx, qy, qz, qw].
msg::Pose pose(const YAML::Node& parent, const std::string& where) {
  const auto v = numbers(parent["pose"], where + ".pose");
  msg::Pose p;
  if (v.size() != 3 && v.size() != 7) fail(where + ".pose", "expected 3 or 7 numbers");
  p.position = {v[0], v[1], v[2]};
  if (v.size() == 7) {
    const double n = std::sqrt(v[3] * v[3] + v[4] * v[4] + v[5] * v[5] + v[6] * v[6]);
    if (std::abs(n - 1) > 1e-3) fail(where + ".pose", "orientation is not a unit quaternion");
    p.orientation = {v[3] / n, v[4] / n, v[5] / n, v[6] / n};
  } else if (parent["yaw"]) {
    const double yaw = parent["yaw"].as<double>();
    p.orientation = {0, 0, std::sin(yaw / 2), std::cos(yaw / 2)};
  }
  return p;
}

std::vector<msg::KeyValue> attributes(const YAML::Node& n, const std::string& where) {
  std::vector<msg::KeyValue> out;
  if (!n) return out;
  if (!n.IsMap()) fail(where, "expected a map of attributes");
  for (const auto& kv : n) out.push_back({kv.first.as<std::string>(), kv.second.as<std::string>()});
  return out;
}

std::string required(const YAML::Node& n, const char* key, const std::string& where) {
  if (!n[key]) fail(where, fmt::format("'{}' is missing", key));
  return n[key].as<std::string>();
}

Scenario parse(const YAML::Node& root) {
  Scenario s;
  if (!root.IsMap()) fail("scenario", "expected a map at the top level");
  s.name = root["name"] ? root["name"].as<std::string>() : "";
  std::set<std::string> locations;
  for (size_t i = 0; root["locations"] && i < root["locations"].size(); ++i) {
    const auto n = root["locations"][i];
    const auto where = fmt::format("locations[{}]", i);
    msg::NamedLocation l{required(n, "name", where), pose(n, where)};
    if (!locations.insert(l.name).second) fail(where, fmt::format("duplicate '{}'", l.name));
    s.locations.push_back(std::move(l));
  }
  std::set<std::string> ids;
  for (size_t i = 0; root["objects"] && i < root["objects"].size(); ++i) {
    const auto n = root["objects"][i];
    const auto where = fmt::format("objects[{}]", i);
    ObjectSpec o;
    o.state.id = required(n, "id", where);
    if (!ids.insert(o.state.id).second) fail(where, fmt::format("duplicate '{}'", o.state.id));
    o.state.type = n["type"] ? n["type"].as<std::string>() : "object";
    o.state.shape = n["shape"] ? n["shape"].as<std::string>() : "";
    if (n["at"]) {
      // Placed at a named location: the location's pose.
      const auto at = n["at"].as<std::string>();
      auto it = std::find_if(s.locations.begin(), s.locations.end(),
                             [&](const auto& l) { return l.name == at; });
      if (it == s.locations.end()) fail(where + ".at", fmt::format("unknown location '{}'", at));
      o.state.pose = it->pose;
    } else {
      o.state.pose = pose(n, where);
    }
    o.state.attributes = attributes(n["attributes"], where + ".attributes");
    o.hidden = attributes(n["hidden"], where + ".hidden");
    s.objects.push_back(std::move(o));
  }
  for (size_t i = 0; root["robots"] && i < root["robots"].size(); ++i) {
    const auto n = root["robots"][i];
    const auto where = fmt::format("robots[{}]", i);
    msg::RobotState r;
    r.id = required(n, "id", where);
    if (n["base_pose"]) {
      const auto v = numbers(n["base_pose"], where + ".base_pose");
      if (v.size() != 3) fail(where + ".base_pose", "expected [x, y, theta]");
      r.base_pose = {v[0], v[1], v[2]};
    }
    if (n["joints"]) {
      for (const auto& kv : n["joints"]) {
        r.joint_names.push_back(kv.first.as<std::string>());
        r.joint_positions.push_back(kv.second.as<double>());
      }
    }
    s.robots.push_back(std::move(r));
  }
  if (root["actions"] && !root["actions"].IsMap()) fail("actions", "expected a map");
  for (const auto& kv : root["actions"]) {
    ActionSpec a;
    a.name = kv.first.as<std::string>();
    const auto n = kv.second;
    const auto where = fmt::format("actions.{}", a.name);
    const auto role = parse_role(required(n, "role", where));
    if (!role) fail(where + ".role", "expected base, arm or force_sensor");
    a.role = *role;
    const auto effect = parse_effect(required(n, "effect", where));
    if (!effect) {
      fail(where + ".effect",
           "expected none, move_base, pick, place, lift, transfer, sense_bool, sense_value or "
           "observe");
    }
    a.effect = *effect;
    if (n["object_arg"]) a.object_arg = n["object_arg"].as<int>();
    if (n["location_arg"]) a.location_arg = n["location_arg"].as<int>();
    if (n["attribute"]) a.attribute = n["attribute"].as<std::string>();
    if (n["duration"]) a.duration = n["duration"].as<double>();
    if (n["height"]) a.height = n["height"].as<double>();
    if (n["standoff"]) a.standoff = n["standoff"].as<double>();
    if (n["tolerance"]) a.tolerance = n["tolerance"].as<double>();
    a.sense_value = a.effect == Effect::kSenseValue;
    if ((a.effect == Effect::kSenseBool || a.effect == Effect::kSenseValue) && !a.senses()) {
      fail(where, "a sensing effect needs 'attribute'");
    }
    const bool needs_object = a.effect == Effect::kPick || a.effect == Effect::kPlace ||
                              a.effect == Effect::kLift || a.effect == Effect::kTransfer ||
                              a.effect == Effect::kObserve || a.senses();
    const bool needs_location = a.effect == Effect::kMoveBase || a.effect == Effect::kPlace ||
                                a.effect == Effect::kTransfer;
    if (needs_object && a.object_arg < 0) fail(where, "this effect needs 'object_arg'");
    if (needs_location && a.location_arg < 0) fail(where, "this effect needs 'location_arg'");
    if (!std::isfinite(a.duration) || a.duration < 0) fail(where + ".duration", "must be >= 0");
    s.actions.emplace(a.name, std::move(a));
  }
  for (size_t i = 0; root["faults"] && i < root["faults"].size(); ++i) {
    const auto n = root["faults"][i];
    const auto where = fmt::format("faults[{}]", i);
    FaultSpec f;
    f.action = required(n, "action", where);
    if (!s.actions.contains(f.action)) {
      fail(where + ".action", fmt::format("'{}' is not in actions", f.action));
    }
    if (n["execution"]) f.execution = n["execution"].as<uint32_t>();
    if (n["robot"]) f.robot = n["robot"].as<std::string>();
    if (n["reason"]) f.reason = n["reason"].as<std::string>();
    if (n["at"]) f.at = n["at"].as<double>();
    if (!(f.at >= 0 && f.at <= 1)) fail(where + ".at", "must be within 0..1");
    if (n["displace"] || n["to"]) {
      f.displace = required(n, "displace", where);
      f.to = required(n, "to", where);
      if (!locations.contains(f.to))
        fail(where + ".to", fmt::format("unknown location '{}'", f.to));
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
  } catch (const ParseError& e) {
    return std::unexpected(Error{fmt::format("{}: {}", origin, e.message)});
  } catch (const YAML::Exception& e) {
    return std::unexpected(Error{fmt::format("{}: {}", origin, e.what())});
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
