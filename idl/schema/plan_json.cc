#include "idl/schema/plan_json.h"

#include <charconv>

#include <fmt/format.h>

#include "idl/msg/names.h"

namespace kvp::schema {

using nlohmann::json;

std::string step_ref(uint32_t revision, uint32_t step_id) {
  return fmt::format("r{}:{}", revision, step_id);
}

std::optional<std::pair<uint32_t, uint32_t>> parse_step_ref(std::string_view ref) {
  if (ref.size() < 4 || ref[0] != 'r') return std::nullopt;
  const auto colon = ref.find(':');
  if (colon == std::string_view::npos) return std::nullopt;
  uint32_t revision = 0, step = 0;
  const char* rb = ref.data() + 1;
  const char* re = ref.data() + colon;
  const char* sb = ref.data() + colon + 1;
  const char* se = ref.data() + ref.size();
  auto [rp, rerr] = std::from_chars(rb, re, revision);
  auto [sp, serr] = std::from_chars(sb, se, step);
  if (rerr != std::errc{} || rp != re || rb == re || serr != std::errc{} || sp != se || sb == se) {
    return std::nullopt;
  }
  return std::pair{revision, step};
}

namespace {

json time_to_json(const msg::Time& t) { return {{"sec", t.sec}, {"nanosec", t.nanosec}}; }

json outcome_to_json(const msg::Outcome& o) {
  json j{{"kind", msg::to_string(o.kind)}};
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

json execution_to_json(const msg::ExecutionStatus& s) {
  json active = json::array();
  for (auto id : s.active_steps) active.push_back(step_ref(s.revision, id));
  json nodes = json::array();
  for (const auto& n : s.nodes) {
    nodes.push_back({{"ref", step_ref(s.revision, n.step_id)}, {"state", msg::to_string(n.state)}});
  }
  json branches = json::array();
  for (const auto& b : s.branches) {
    branches.push_back({{"ref", step_ref(b.revision != 0 ? b.revision : s.revision, b.step_id)},
                        {"outcome", outcome_to_json(b.outcome)}});
  }
  json executed = json::array();
  for (const auto& e : s.executed) {
    json j{{"ref", step_ref(e.revision, e.step_id)},
           {"revision", e.revision},
           {"step_id", e.step_id},
           {"action", e.action},
           {"arguments", e.arguments},
           {"robot_id", e.robot_id},
           {"role", msg::to_string(e.role)},
           {"start", time_to_json(e.start)},
           {"state", msg::to_string(e.state)}};
    if (e.end != msg::Time{}) j["end"] = time_to_json(e.end);
    if (e.outcome.kind != msg::OutcomeKind::kNone) j["outcome"] = outcome_to_json(e.outcome);
    executed.push_back(std::move(j));
  }
  return {{"state", msg::to_string(s.state)},
          {"revision", s.revision},
          {"progress", s.progress},
          {"reason", s.reason},
          {"active_steps", active},
          {"node_states", nodes},
          {"branches", branches},
          {"executed", executed},
          {"stamp", time_to_json(s.stamp)}};
}

// Reading: every accessor names its field in the error it throws; from_json catches once.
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

// Names of enumerations names.h has no inverse for.
template <class E, size_t N>
E get_named(const json& j, const char* name, const std::string& where) {
  const auto s = get<std::string>(j, name, where);
  for (size_t i = 0; i < N; ++i) {
    if (msg::to_string(static_cast<E>(i)) == s) return static_cast<E>(i);
  }
  throw Bad{fmt::format("{}.{}: unknown value \"{}\"", where, name, s)};
}

msg::Time time_from_json(const json& j, const std::string& where) {
  return {get<int32_t>(j, "sec", where), get<uint32_t>(j, "nanosec", where)};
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

std::pair<uint32_t, uint32_t> ref_from_json(const json& j, const std::string& where) {
  const auto s = get<std::string>(j, "ref", where);
  auto ref = parse_step_ref(s);
  if (!ref) throw Bad{fmt::format("{}.ref: \"{}\" is not r<revision>:<step>", where, s)};
  return *ref;
}

// A ref of the status's own revision (active steps, node states): its step id.
uint32_t own_step(const std::string& ref_text, uint32_t revision, const std::string& where) {
  auto ref = parse_step_ref(ref_text);
  if (!ref) throw Bad{fmt::format("{}: \"{}\" is not r<revision>:<step>", where, ref_text)};
  if (ref->first != revision) {
    throw Bad{fmt::format("{}: \"{}\" is not of revision {}", where, ref_text, revision)};
  }
  return ref->second;
}

msg::ExecutionStatus execution_from_json(const json& j, const msg::Plan& plan) {
  const std::string where = "execution";
  msg::ExecutionStatus s;
  s.request_id = plan.request_id;
  s.client_id = plan.client_id;
  s.revision = get<uint32_t>(j, "revision", where);
  s.state = get_named<msg::RequestState, msg::kRequestStateMax + 1>(j, "state", where);
  s.progress = get<float>(j, "progress", where);
  s.reason = get<std::string>(j, "reason", where);
  if (j.contains("stamp")) s.stamp = time_from_json(j.at("stamp"), where + ".stamp");
  const auto active = get<std::vector<std::string>>(j, "active_steps", where);
  for (size_t i = 0; i < active.size(); ++i) {
    s.active_steps.push_back(
        own_step(active[i], s.revision, fmt::format("{}.active_steps[{}]", where, i)));
  }
  const json& nodes = field(j, "node_states", where);
  for (size_t i = 0; i < nodes.size(); ++i) {
    const auto w = fmt::format("{}.node_states[{}]", where, i);
    s.nodes.push_back({own_step(get<std::string>(nodes[i], "ref", w), s.revision, w + ".ref"),
                       get_named<msg::NodeState, msg::kNodeStateMax + 1>(nodes[i], "state", w)});
  }
  const json& branches = field(j, "branches", where);
  for (size_t i = 0; i < branches.size(); ++i) {
    const auto w = fmt::format("{}.branches[{}]", where, i);
    const auto [revision, step] = ref_from_json(branches[i], w);
    s.branches.push_back(
        {step, outcome_from_json(field(branches[i], "outcome", w), w + ".outcome"), revision});
  }
  const json& executed = field(j, "executed", where);
  for (size_t i = 0; i < executed.size(); ++i) {
    const json& e = executed[i];
    const auto w = fmt::format("{}.executed[{}]", where, i);
    msg::ExecutedStep step;
    step.revision = get<uint32_t>(e, "revision", w);
    step.step_id = get<uint32_t>(e, "step_id", w);
    if (ref_from_json(e, w) != std::pair{step.revision, step.step_id}) {
      throw Bad{fmt::format("{}.ref does not match revision and step_id", w)};
    }
    step.action = get<std::string>(e, "action", w);
    step.arguments = get<std::vector<std::string>>(e, "arguments", w);
    step.robot_id = get<std::string>(e, "robot_id", w);
    step.role = get_enum<msg::Role>(e, "role", w, msg::role_from_string);
    step.start = time_from_json(field(e, "start", w), w + ".start");
    if (e.contains("end")) step.end = time_from_json(e.at("end"), w + ".end");
    step.state = get_named<msg::NodeState, msg::kNodeStateMax + 1>(e, "state", w);
    if (e.contains("outcome")) step.outcome = outcome_from_json(e.at("outcome"), w + ".outcome");
    s.executed.push_back(std::move(step));
  }
  return s;
}

}  // namespace

json to_json(const PlanDocument& doc) {
  const msg::Plan& plan = doc.plan;
  json nodes = json::array();
  for (size_t i = 0; i < plan.nodes.size(); ++i) {
    const auto& n = plan.nodes[i];
    json edges = json::array();
    for (const auto& e : n.edges) {
      edges.push_back({{"outcome", outcome_to_json(e.outcome)}, {"child", e.child}});
    }
    json node{{"index", i},
              {"step_id", n.step_id},
              {"ref", step_ref(plan.revision, n.step_id)},
              {"kind", msg::to_string(n.kind)},
              {"action", n.action},
              {"arguments", n.arguments},
              {"robot_id", n.robot_id},
              {"role", msg::to_string(n.role)},
              {"sensed", n.sensed},
              {"edges", edges}};
    if (n.motion != msg::Motion{}) node["motion"] = motion_to_json(n.motion);
    nodes.push_back(std::move(node));
  }
  json j{{"schema", kPlanSchemaId},
         {"producer", doc.producer},
         {"request_id", plan.request_id},
         {"revision", plan.revision},
         {"status", msg::to_string(plan.status)},
         {"reason", plan.reason},
         {"planning_time", plan.planning_time},
         {"nodes", nodes}};
  if (!plan.client_id.empty()) j["client_id"] = plan.client_id;
  if (plan.stamp != msg::Time{}) j["stamp"] = time_to_json(plan.stamp);
  json overrides = json::array();
  for (const auto& o : plan.world_overrides) {
    overrides.push_back(
        {{"fact", o.fact}, {"problem_value", o.problem_value}, {"world_value", o.world_value}});
  }
  j["world_overrides"] = overrides;
  if (doc.error) {
    j["error"] = {{"file", doc.error->file},
                  {"line", doc.error->line},
                  {"column", doc.error->column},
                  {"message", doc.error->message}};
  }
  if (doc.execution) j["execution"] = execution_to_json(*doc.execution);
  if (!doc.details.empty()) j["details"] = doc.details;
  return j;
}

std::expected<PlanDocument, std::string> from_json(const json& j) {
  try {
    PlanDocument doc;
    if (get<std::string>(j, "schema", "plan") != kPlanSchemaId) {
      throw Bad{fmt::format("plan.schema is not \"{}\"", kPlanSchemaId)};
    }
    doc.producer = get<std::string>(j, "producer", "plan");
    msg::Plan& plan = doc.plan;
    plan.request_id = get<std::string>(j, "request_id", "plan");
    plan.client_id = get_or<std::string>(j, "client_id", "plan", "");
    plan.revision = get<uint32_t>(j, "revision", "plan");
    plan.status = get_enum<msg::PlanStatus>(j, "status", "plan", msg::plan_status_from_string);
    plan.reason = get<std::string>(j, "reason", "plan");
    plan.planning_time = get_or<double>(j, "planning_time", "plan", 0.0);
    if (j.contains("stamp")) plan.stamp = time_from_json(j.at("stamp"), "plan.stamp");
    const json& nodes = field(j, "nodes", "plan");
    if (!nodes.is_array()) throw Bad{"plan.nodes is not an array"};
    for (size_t i = 0; i < nodes.size(); ++i) {
      const json& n = nodes[i];
      const std::string where = fmt::format("plan.nodes[{}]", i);
      msg::PlanNode node;
      node.step_id = get<uint32_t>(n, "step_id", where);
      if (ref_from_json(n, where) != std::pair{plan.revision, node.step_id}) {
        throw Bad{fmt::format("{}.ref is not r{}:{}", where, plan.revision, node.step_id)};
      }
      node.kind = get_enum<msg::NodeKind>(n, "kind", where, msg::node_kind_from_string);
      node.action = get_or<std::string>(n, "action", where, "");
      node.arguments = get_or<std::vector<std::string>>(n, "arguments", where, {});
      node.robot_id = get_or<std::string>(n, "robot_id", where, "");
      node.sensed = get_or<std::string>(n, "sensed", where, "");
      node.role = n.contains("role") ? get_enum<msg::Role>(n, "role", where, msg::role_from_string)
                                     : msg::Role::kNone;
      if (n.contains("motion")) node.motion = motion_from_json(n.at("motion"), where + ".motion");
      const json& edges = field(n, "edges", where);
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
      plan.nodes.push_back(std::move(node));
    }
    if (j.contains("world_overrides")) {
      const json& overrides = j.at("world_overrides");
      for (size_t i = 0; i < overrides.size(); ++i) {
        const auto w = fmt::format("plan.world_overrides[{}]", i);
        plan.world_overrides.push_back({get<std::string>(overrides[i], "fact", w),
                                        get<std::string>(overrides[i], "problem_value", w),
                                        get<std::string>(overrides[i], "world_value", w)});
      }
    }
    if (j.contains("error")) {
      const json& e = j.at("error");
      doc.error = InputError{get<std::string>(e, "file", "plan.error"),
                             get<int>(e, "line", "plan.error"), get<int>(e, "column", "plan.error"),
                             get<std::string>(e, "message", "plan.error")};
    }
    if (j.contains("execution")) doc.execution = execution_from_json(j.at("execution"), plan);
    if (j.contains("details")) {
      if (!j.at("details").is_object()) throw Bad{"plan.details is not an object"};
      doc.details = j.at("details");
    }
    return doc;
  } catch (const Bad& bad) {
    return std::unexpected(bad.what);
  }
}

}  // namespace kvp::schema
