#include "server/shell/resume_json.h"

namespace kvp::server {
namespace {

using nlohmann::json;

json time_json(const msg::Time& t) { return json::array({t.sec, t.nanosec}); }
msg::Time time_of(const json& j) { return {j.at(0).get<int32_t>(), j.at(1).get<uint32_t>()}; }

json outcome_json(const msg::Outcome& o) {
  return {{"kind", static_cast<int>(o.kind)}, {"flag", o.flag}, {"value", o.value}};
}
msg::Outcome outcome_of(const json& j) {
  const int kind = j.at("kind").get<int>();
  if (kind < 0 || kind > msg::kOutcomeKindMax) throw std::out_of_range("outcome kind");
  return {static_cast<msg::OutcomeKind>(kind), j.at("flag").get<bool>(),
          j.at("value").get<std::string>()};
}

msg::Role role_of(const json& j) {
  const int role = j.get<int>();
  if (role < 0 || role > msg::kRoleMax) throw std::out_of_range("role");
  return static_cast<msg::Role>(role);
}

}  // namespace

json request_to_json(const msg::PlanRequest& r) {
  return {{"request_id", r.request_id},
          {"client_id", r.client_id},
          {"slot", r.slot},
          {"robot_ids", r.robot_ids},
          {"domain", r.domain},
          {"problem", r.problem},
          {"goal", r.goal},
          {"time_limit", r.options.time_limit},
          {"mode", static_cast<int>(r.options.mode)},
          {"max_replans", r.options.max_replans},
          {"ignore_world", r.options.ignore_world},
          {"stamp", time_json(r.stamp)}};
}

msg::PlanRequest request_from_json(const json& j) {
  msg::PlanRequest r;
  r.request_id = j.at("request_id").get<std::string>();
  r.client_id = j.at("client_id").get<std::string>();
  r.slot = j.at("slot").get<uint32_t>();
  r.robot_ids = j.at("robot_ids").get<std::vector<std::string>>();
  r.domain = j.at("domain").get<std::string>();
  r.problem = j.at("problem").get<std::string>();
  r.goal = j.at("goal").get<std::string>();
  r.options.time_limit = j.at("time_limit").get<double>();
  const int mode = j.at("mode").get<int>();
  if (mode < 0 || mode > msg::kModeMax) throw std::out_of_range("mode");
  r.options.mode = static_cast<msg::Mode>(mode);
  r.options.max_replans = j.at("max_replans").get<uint32_t>();
  r.options.ignore_world = j.value("ignore_world", false);
  r.stamp = time_of(j.at("stamp"));
  return r;
}

json resumable_to_json(const msg::ExecutionStatus& s) {
  json executed = json::array();
  for (const auto& e : s.executed) {
    executed.push_back({{"revision", e.revision},
                        {"step_id", e.step_id},
                        {"action", e.action},
                        {"arguments", e.arguments},
                        {"sensed", e.sensed},
                        {"outcome", outcome_json(e.outcome)},
                        {"robot_id", e.robot_id},
                        {"role", static_cast<int>(e.role)},
                        {"start", time_json(e.start)},
                        {"end", time_json(e.end)},
                        {"state", static_cast<int>(e.state)}});
  }
  json effects = json::array();
  for (const auto& d : s.effects) effects.push_back({d.source_id, d.sequence_number});
  json branches = json::array();
  for (const auto& b : s.branches) {
    branches.push_back({b.step_id, outcome_json(b.outcome), b.revision});
  }
  const auto& f = s.in_flight;
  return {{"request_id", s.request_id},
          {"client_id", s.client_id},
          {"slot", s.slot},
          {"revision", s.revision},
          {"state", static_cast<int>(s.state)},
          {"reason", s.reason},
          {"server_incarnation", s.server_incarnation},
          {"robot_id", s.robot_id},
          {"queue_position", s.queue_position},
          {"executed", executed},
          {"in_flight",
           {{"incarnation", f.incarnation},
            {"command_id", f.command_id},
            {"agent_incarnation", f.agent_incarnation},
            {"step_id", f.step_id},
            {"role", static_cast<int>(f.role)},
            {"action", f.action},
            {"arguments", f.arguments},
            {"sensed", f.sensed},
            {"started", time_json(f.started)}}},
          {"effects", effects},
          {"branches", branches},
          {"replans_left", s.replans_left}};
}

msg::ExecutionStatus resumable_from_json(const json& j) {
  msg::ExecutionStatus s;
  s.request_id = j.at("request_id").get<std::string>();
  s.client_id = j.at("client_id").get<std::string>();
  s.slot = j.at("slot").get<uint32_t>();
  s.revision = j.at("revision").get<uint32_t>();
  const int state = j.at("state").get<int>();
  if (state < 0 || state > msg::kRequestStateMax) throw std::out_of_range("state");
  s.state = static_cast<msg::RequestState>(state);
  s.reason = j.at("reason").get<std::string>();
  s.server_incarnation = j.at("server_incarnation").get<uint64_t>();
  s.robot_id = j.at("robot_id").get<std::string>();
  s.queue_position = j.at("queue_position").get<uint32_t>();
  for (const auto& e : j.at("executed")) {
    msg::ExecutedStep x;
    x.revision = e.at("revision").get<uint32_t>();
    x.step_id = e.at("step_id").get<uint32_t>();
    x.action = e.at("action").get<std::string>();
    x.arguments = e.at("arguments").get<std::vector<std::string>>();
    x.sensed = e.at("sensed").get<std::string>();
    x.outcome = outcome_of(e.at("outcome"));
    x.robot_id = e.at("robot_id").get<std::string>();
    x.role = role_of(e.at("role"));
    x.start = time_of(e.at("start"));
    x.end = time_of(e.at("end"));
    const int state = e.at("state").get<int>();
    if (state < 0 || state > msg::kNodeStateMax) throw std::out_of_range("node state");
    x.state = static_cast<msg::NodeState>(state);
    s.executed.push_back(std::move(x));
  }
  const auto& f = j.at("in_flight");
  s.in_flight = {f.at("incarnation").get<uint64_t>(),
                 f.at("command_id").get<uint64_t>(),
                 f.at("agent_incarnation").get<uint64_t>(),
                 f.at("step_id").get<uint32_t>(),
                 role_of(f.at("role")),
                 f.at("action").get<std::string>(),
                 f.at("arguments").get<std::vector<std::string>>(),
                 f.at("sensed").get<std::string>(),
                 time_of(f.at("started"))};
  for (const auto& d : j.at("effects")) {
    s.effects.push_back({d.at(0).get<std::string>(), d.at(1).get<uint64_t>()});
  }
  for (const auto& b : j.at("branches")) {
    s.branches.push_back({b.at(0).get<uint32_t>(), outcome_of(b.at(1)), b.at(2).get<uint32_t>()});
  }
  s.replans_left = j.at("replans_left").get<uint32_t>();
  return s;
}

}  // namespace kvp::server
