#include <fmt/format.h>

#include "client/render.h"
#include "idl/msg/names.h"

namespace kvp::client {

using nlohmann::json;

namespace {

json outcome_to_json(const msg::Outcome& o) {
  json j{{"kind", to_string(o.kind)}};
  if (o.kind == msg::OutcomeKind::kBool) j["flag"] = o.flag;
  if (o.kind == msg::OutcomeKind::kValue) j["value"] = o.value;
  return j;
}

json motion_to_json(const msg::Motion& m) {
  json points = json::array();
  for (const auto& p : m.joints.points) {
    points.push_back({{"time_from_start", p.time_from_start},
                      {"positions", p.positions},
                      {"velocities", p.velocities}});
  }
  json base = json::array();
  for (const auto& p : m.base) {
    base.push_back({{"time_from_start", p.time_from_start},
                    {"pose", {{"x", p.pose.x}, {"y", p.pose.y}, {"theta", p.pose.theta}}}});
  }
  return {{"joints", {{"joint_names", m.joints.joint_names}, {"points", points}}}, {"base", base}};
}

// Reading: every accessor names its field in the error it throws; plan_from_json catches once.
struct Bad {
  std::string what;
};

const json& field(const json& j, const char* name, const std::string& where) {
  if (!j.is_object() || !j.contains(name)) throw Bad{fmt::format("{}.{} is missing", where, name)};
  return j.at(name);
}

template <class T>
T get(const json& j, const char* name, const std::string& where) {
  const json& f = field(j, name, where);
  try {
    return f.get<T>();
  } catch (const json::exception&) {
    throw Bad{fmt::format("{}.{} has the wrong type", where, name)};
  }
}

template <class T>
T get_or(const json& j, const char* name, const std::string& where, T fallback) {
  if (!j.is_object() || !j.contains(name)) return fallback;
  return get<T>(j, name, where);
}

template <class E>
E get_enum(const json& j, const char* name, const std::string& where,
           std::optional<E> (*parse)(std::string_view)) {
  const auto s = get<std::string>(j, name, where);
  auto e = parse(s);
  if (!e) throw Bad{fmt::format("{}.{}: unknown value \"{}\"", where, name, s)};
  return *e;
}

msg::Outcome outcome_from_json(const json& j, const std::string& where) {
  msg::Outcome o;
  o.kind = get_enum<msg::OutcomeKind>(j, "kind", where, msg::outcome_kind_from_string);
  if (o.kind == msg::OutcomeKind::kBool) o.flag = get<bool>(j, "flag", where);
  if (o.kind == msg::OutcomeKind::kValue) o.value = get<std::string>(j, "value", where);
  return o;
}

msg::Motion motion_from_json(const json& j, const std::string& where) {
  msg::Motion m;
  if (!j.is_object()) return m;
  if (j.contains("joints")) {
    const json& joints = j.at("joints");
    m.joints.joint_names =
        get_or<std::vector<std::string>>(joints, "joint_names", where + ".joints", {});
    if (joints.contains("points")) {
      for (const auto& p : joints.at("points")) {
        m.joints.points.push_back({get<double>(p, "time_from_start", where + ".points[]"),
                                   get_or<std::vector<double>>(p, "positions", where, {}),
                                   get_or<std::vector<double>>(p, "velocities", where, {})});
      }
    }
  }
  if (j.contains("base")) {
    for (const auto& p : j.at("base")) {
      const json& pose = field(p, "pose", where + ".base[]");
      m.base.push_back({get<double>(p, "time_from_start", where + ".base[]"),
                        {get<double>(pose, "x", where + ".base[].pose"),
                         get<double>(pose, "y", where + ".base[].pose"),
                         get<double>(pose, "theta", where + ".base[].pose")}});
    }
  }
  return m;
}

}  // namespace

json plan_to_json(const msg::Plan& plan) {
  json nodes = json::array();
  for (size_t i = 0; i < plan.nodes.size(); ++i) {
    const auto& n = plan.nodes[i];
    json edges = json::array();
    for (const auto& e : n.edges) {
      edges.push_back({{"outcome", outcome_to_json(e.outcome)}, {"child", e.child}});
    }
    nodes.push_back({{"index", i},
                     {"step_id", n.step_id},
                     {"kind", to_string(n.kind)},
                     {"action", n.action},
                     {"arguments", n.arguments},
                     {"robot_id", n.robot_id},
                     {"role", to_string(n.role)},
                     {"sensed", n.sensed},
                     {"motion", motion_to_json(n.motion)},
                     {"edges", edges}});
  }
  return {{"request_id", plan.request_id},
          {"revision", plan.revision},
          {"status", to_string(plan.status)},
          {"reason", plan.reason},
          {"planning_time", plan.planning_time},
          {"stamp", {{"sec", plan.stamp.sec}, {"nanosec", plan.stamp.nanosec}}},
          {"nodes", nodes}};
}

Result<msg::Plan> plan_from_json(const json& j) {
  try {
    msg::Plan plan;
    plan.request_id = get<std::string>(j, "request_id", "plan");
    plan.revision = get<uint32_t>(j, "revision", "plan");
    plan.status = get_enum<msg::PlanStatus>(j, "status", "plan", msg::plan_status_from_string);
    plan.reason = get_or<std::string>(j, "reason", "plan", "");
    plan.planning_time = get_or<double>(j, "planning_time", "plan", 0.0);
    if (j.contains("stamp")) {
      plan.stamp.sec = get<int32_t>(j.at("stamp"), "sec", "plan.stamp");
      plan.stamp.nanosec = get<uint32_t>(j.at("stamp"), "nanosec", "plan.stamp");
    }
    const json& nodes = field(j, "nodes", "plan");
    if (!nodes.is_array()) throw Bad{"plan.nodes is not an array"};
    for (size_t i = 0; i < nodes.size(); ++i) {
      const json& n = nodes[i];
      const std::string where = fmt::format("plan.nodes[{}]", i);
      msg::PlanNode node;
      node.step_id = get<uint32_t>(n, "step_id", where);
      node.kind = get_enum<msg::NodeKind>(n, "kind", where, msg::node_kind_from_string);
      node.action = get_or<std::string>(n, "action", where, "");
      node.arguments = get_or<std::vector<std::string>>(n, "arguments", where, {});
      node.robot_id = get_or<std::string>(n, "robot_id", where, "");
      node.sensed = get_or<std::string>(n, "sensed", where, "");
      node.role = n.contains("role") ? get_enum<msg::Role>(n, "role", where, msg::role_from_string)
                                     : msg::Role::kNone;
      if (n.contains("motion")) node.motion = motion_from_json(n.at("motion"), where + ".motion");
      if (n.contains("edges")) {
        const json& edges = n.at("edges");
        for (size_t e = 0; e < edges.size(); ++e) {
          const std::string ew = fmt::format("{}.edges[{}]", where, e);
          msg::PlanEdge edge;
          edge.outcome = outcome_from_json(field(edges[e], "outcome", ew), ew + ".outcome");
          edge.child = get<uint32_t>(edges[e], "child", ew);
          if (edge.child <= i || edge.child >= nodes.size()) {
            throw Bad{fmt::format("{}.child: {} is not a later node", ew, edge.child)};
          }
          node.edges.push_back(std::move(edge));
        }
      }
      plan.nodes.push_back(std::move(node));
    }
    return plan;
  } catch (const Bad& bad) {
    return fail(ErrorCode::kInvalidArgument, bad.what);
  }
}

}  // namespace kvp::client
