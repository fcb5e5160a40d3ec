#include "client/web/fleet_model.h"

#include <algorithm>

#include <fmt/format.h>

#include "client/render.h"
#include "client/web/progress.h"
#include "idl/msg/names.h"

namespace kvp::client::web {

namespace {

using Json = nlohmann::json;
using SysClock = std::chrono::system_clock;

const char* agent_state_name(msg::AgentState s) {
  switch (s) {
    case msg::AgentState::kIdle:
      return "idle";
    case msg::AgentState::kBusy:
      return "busy";
    case msg::AgentState::kError:
      return "error";
    case msg::AgentState::kShutdown:
      return "shutdown";
  }
  return "unknown";
}

const char* server_state_name(msg::ServerState s) {
  switch (s) {
    case msg::ServerState::kStarting:
      return "starting";
    case msg::ServerState::kStandby:
      return "standby";
    case msg::ServerState::kActive:
      return "active";
  }
  return "unknown";
}

// 64-bit ids as hex text: JavaScript numbers hold 53 bits.
std::string hex(uint64_t v) { return fmt::format("{:016x}", v); }

double since_epoch(SysClock::time_point t) {
  return std::chrono::duration<double>(t.time_since_epoch()).count();
}

bool older(const msg::Time& a, const msg::Time& b) {
  return a.sec != b.sec ? a.sec < b.sec : a.nanosec < b.nanosec;
}

Json outcome_json(const msg::Outcome& o) {
  if (o.kind == msg::OutcomeKind::kNone) return nullptr;
  return msg::outcome_label(o);
}

}  // namespace

double seconds(const msg::Time& t) { return t.sec + t.nanosec * 1e-9; }

FleetModel::FleetModel(ModelLimits limits) : limits_(limits) {}

void FleetModel::note_locked(std::string kind, std::string id, uint32_t revision, uint64_t hash) {
  log_.push_back({++version_, std::move(kind), std::move(id), revision, hash});
  while (log_.size() > limits_.max_changes) log_.pop_front();
  changed_.notify_all();
}

FleetModel::Request& FleetModel::request_locked(const std::string& id) {
  auto [it, fresh] = requests_.try_emplace(id);
  if (fresh) it->second.first_seen = SysClock::now();
  return it->second;
}

void FleetModel::on_agent(const msg::AgentStatus& status, bool alive) {
  std::lock_guard lock(mutex_);
  const auto key = std::make_pair(status.robot_id, static_cast<uint8_t>(status.role));
  auto it = agents_.find(key);
  if (!alive) {
    if (it == agents_.end() || !it->second.alive) return;
    it->second.alive = false;
  } else {
    if (it == agents_.end()) it = agents_.emplace(key, Agent{}).first;
    // A heartbeat comes every 0.2 s per agent: only what it says, not its stamp, is news.
    auto before = it->second.status;
    before.stamp = status.stamp;
    const bool same = it->second.alive && before == status;
    it->second.status = status;
    it->second.alive = status.state != msg::AgentState::kShutdown;
    it->second.last_heartbeat = SysClock::now();
    if (same) return;
  }
  while (agents_.size() > limits_.max_agents) {
    auto victim = std::min_element(agents_.begin(), agents_.end(), [](auto& a, auto& b) {
      return std::pair(a.second.alive, a.second.last_heartbeat) <
             std::pair(b.second.alive, b.second.last_heartbeat);
    });
    agents_.erase(victim);
  }
  note_locked("fleet");
}

void FleetModel::on_server(const msg::ServerPresence& presence, bool alive) {
  std::lock_guard lock(mutex_);
  auto it = servers_.find(presence.incarnation);
  if (!alive) {
    if (it == servers_.end() || !it->second.alive) return;
    it->second.alive = false;
  } else {
    if (it == servers_.end()) it = servers_.emplace(presence.incarnation, Server{}).first;
    const bool news = !it->second.alive || it->second.presence.state != presence.state ||
                      it->second.presence.epoch != presence.epoch;
    it->second.presence = presence;
    it->second.alive = true;
    it->second.last_seen = SysClock::now();
    if (!news) return;
  }
  while (servers_.size() > limits_.max_servers) {
    auto victim = std::min_element(servers_.begin(), servers_.end(), [](auto& a, auto& b) {
      return std::pair(a.second.alive, a.second.last_seen) <
             std::pair(b.second.alive, b.second.last_seen);
    });
    servers_.erase(victim);
  }
  note_locked("fleet");
}

void FleetModel::on_status(const msg::ExecutionStatus& status) {
  std::lock_guard lock(mutex_);
  slots_[status.slot] = status.request_id;
  auto& r = request_locked(status.request_id);
  if (r.status && r.status->revision != status.revision && !status.reason.empty()) {
    r.replan_reasons[status.revision] = status.reason;
  }
  // Everything but the world effects (the page does not show them; they are the bulk of a
  // long execution's status).
  r.status = status;
  r.status->effects.clear();
  r.client_id = status.client_id;
  r.writer_lost = false;
  if (older(r.stamp, status.stamp)) r.stamp = status.stamp;
  note_locked("request", status.request_id);
  trim_requests_locked();
  if (slots_.size() > 4 * limits_.max_requests) slots_.clear();  // rebuilt by the next samples
}

void FleetModel::on_status_lost(uint32_t slot) {
  std::lock_guard lock(mutex_);
  auto s = slots_.find(slot);
  if (s == slots_.end()) return;
  auto it = requests_.find(s->second);
  if (it == requests_.end() || it->second.writer_lost) return;
  it->second.writer_lost = true;
  note_locked("request", s->second);
}

void FleetModel::on_plan(const msg::Plan& plan) {
  std::lock_guard lock(mutex_);
  auto& r = request_locked(plan.request_id);
  if (r.client_id.empty()) r.client_id = plan.client_id;
  auto& rev = r.revisions[plan.revision];
  rev.revision = plan.revision;
  rev.status = plan.status;
  rev.reason = plan.reason;
  rev.planning_time = plan.planning_time;
  rev.node_count = plan.nodes.size();
  rev.stamp = plan.stamp;
  auto stored = std::make_shared<msg::Plan>(plan);
  for (auto& n : stored->nodes) n.motion = {};
  rev.hash = plan_hash(*stored);
  rev.plan = std::move(stored);
  const uint64_t hash = rev.hash;
  while (r.revisions.size() > limits_.max_revisions) r.revisions.erase(r.revisions.begin());
  if (older(r.stamp, plan.stamp)) r.stamp = plan.stamp;
  note_locked("plan", plan.request_id, plan.revision, hash);
  trim_requests_locked();
  trim_plans_locked();
}

void FleetModel::trim_requests_locked() {
  while (requests_.size() > limits_.max_requests) {
    // Finished ones first, then the oldest.
    auto victim = std::min_element(requests_.begin(), requests_.end(), [](auto& a, auto& b) {
      auto live = [](const Request& r) { return r.status && !msg::is_terminal(r.status->state); };
      const bool la = live(a.second), lb = live(b.second);
      if (la != lb) return !la;
      return older(a.second.stamp, b.second.stamp);
    });
    note_locked("request", victim->first);
    requests_.erase(victim);
  }
}

void FleetModel::trim_plans_locked() {
  std::vector<std::pair<msg::Time, Request*>> with;
  for (auto& [id, r] : requests_) {
    for (auto& [n, rev] : r.revisions) {
      if (rev.plan) {
        with.emplace_back(r.stamp, &r);
        break;
      }
    }
  }
  if (with.size() <= limits_.max_requests_with_plans) return;
  std::sort(with.begin(), with.end(),
            [](auto& a, auto& b) { return older(b.first, a.first); });  // newest first
  for (size_t i = limits_.max_requests_with_plans; i < with.size(); ++i) {
    for (auto& [n, rev] : with[i].second->revisions) rev.plan.reset();
  }
}

Json FleetModel::request_summary_locked(const std::string& id, const Request& r) const {
  Json j;
  j["id"] = id;
  j["client_id"] = r.client_id;
  j["first_seen"] = since_epoch(r.first_seen);
  j["stamp"] = seconds(r.stamp);
  j["writer_lost"] = r.writer_lost;
  if (r.status) {
    const auto& s = *r.status;
    j["state"] = msg::to_string(s.state);
    j["revision"] = s.revision;
    // A finished request known only from its final status (a journal replayed after a
    // restart, or kvp-web started after it ended) carries no progress: say what it implies.
    const auto rev = r.revisions.find(s.revision);
    const msg::Plan* plan = rev != r.revisions.end() ? rev->second.plan.get() : nullptr;
    j["progress"] = implied_progress(s, plan);
    j["reported_progress"] = s.progress;
    j["reason"] = s.reason;
    j["robot_id"] = s.robot_id;
    j["queue_position"] = s.queue_position;
    double start = 0, end = 0;
    for (const auto& e : s.executed) {
      if (start == 0) start = seconds(e.start);
      end = std::max({end, seconds(e.start), seconds(e.end)});
    }
    j["started"] = start;
    j["duration"] = start > 0 ? end - start : 0.0;
  } else {
    j["state"] = "unknown";
    j["revision"] = r.revisions.empty() ? 0 : r.revisions.rbegin()->first;
    j["progress"] = 0;
    j["reason"] = "";
    j["robot_id"] = "";
    j["queue_position"] = 0;
    j["started"] = 0;
    j["duration"] = 0;
  }
  return j;
}

Json FleetModel::requests_json() const {
  std::lock_guard lock(mutex_);
  std::vector<std::pair<msg::Time, const std::string*>> order;
  for (const auto& [id, r] : requests_) order.emplace_back(r.stamp, &id);
  std::sort(order.begin(), order.end(), [](auto& a, auto& b) {
    return older(b.first, a.first) || (a.first == b.first && *a.second < *b.second);
  });
  Json out = Json::array();
  for (const auto& [stamp, id] : order)
    out.push_back(request_summary_locked(*id, requests_.at(*id)));
  return out;
}

std::optional<Json> FleetModel::request_json(const std::string& id) const {
  std::lock_guard lock(mutex_);
  auto it = requests_.find(id);
  if (it == requests_.end()) return std::nullopt;
  const auto& r = it->second;
  Json j = request_summary_locked(id, r);
  Json revs = Json::array();
  for (const auto& [n, rev] : r.revisions) {
    auto reason = r.replan_reasons.find(n);
    revs.push_back({{"revision", n},
                    {"status", msg::to_string(rev.status)},
                    {"reason", rev.reason},
                    {"replan_reason", reason == r.replan_reasons.end() ? "" : reason->second},
                    {"planning_time", rev.planning_time},
                    {"nodes", rev.node_count},
                    {"stamp", seconds(rev.stamp)},
                    {"hash", hex(rev.hash)},
                    {"plan_held", rev.plan != nullptr}});
  }
  j["revisions"] = std::move(revs);
  Json nodes = Json::array(), active = Json::array(), branches = Json::array(),
       executed = Json::array();
  if (r.status) {
    const auto& s = *r.status;
    for (const auto& n : s.nodes) nodes.push_back({n.step_id, msg::to_string(n.state)});
    for (auto a : s.active_steps) active.push_back(a);
    for (const auto& b : s.branches) {
      branches.push_back({{"revision", b.revision ? b.revision : s.revision},
                          {"step_id", b.step_id},
                          {"outcome", outcome_json(b.outcome)}});
    }
    for (const auto& e : s.executed) {
      executed.push_back({{"revision", e.revision},
                          {"step_id", e.step_id},
                          {"action", e.action},
                          {"arguments", e.arguments},
                          {"robot_id", e.robot_id},
                          {"role", msg::to_string(e.role)},
                          {"start", seconds(e.start)},
                          {"end", seconds(e.end)},
                          {"state", msg::to_string(e.state)},
                          {"outcome", outcome_json(e.outcome)},
                          {"sensed", e.sensed}});
    }
    const auto& f = s.in_flight;
    if (f.command_id != 0) {
      j["in_flight"] = {{"command_id", hex(f.command_id)},
                        {"incarnation", hex(f.incarnation)},
                        {"step_id", f.step_id},
                        {"role", msg::to_string(f.role)},
                        {"action", f.action},
                        {"arguments", f.arguments},
                        {"started", seconds(f.started)}};
    } else {
      j["in_flight"] = nullptr;
    }
    j["server_incarnation"] = hex(s.server_incarnation);
    j["replans_left"] = s.replans_left;
  }
  j["nodes"] = std::move(nodes);
  j["active_steps"] = std::move(active);
  j["branches"] = std::move(branches);
  j["executed"] = std::move(executed);
  return j;
}

HeldPlan FleetModel::held_plan(const std::string& id, uint32_t revision) const {
  std::lock_guard lock(mutex_);
  auto it = requests_.find(id);
  if (it == requests_.end()) return {};
  auto rev = it->second.revisions.find(revision);
  if (rev == it->second.revisions.end() || !rev->second.plan) return {};
  return {rev->second.plan, rev->second.hash};
}

std::optional<msg::Plan> FleetModel::plan(const std::string& id, uint32_t revision) const {
  auto held = held_plan(id, revision);
  if (!held.plan) return std::nullopt;
  return *held.plan;
}

std::optional<Json> FleetModel::plan_json(const std::string& id, uint32_t revision) const {
  const auto held = held_plan(id, revision);
  if (!held.plan) return std::nullopt;
  const msg::Plan* p = held.plan.get();
  Json nodes = Json::array();
  for (const auto& n : p->nodes) {
    Json edges = Json::array();
    for (const auto& e : n.edges) {
      if (e.child >= p->nodes.size()) continue;  // validated on receipt; defensive
      edges.push_back({{"to", p->nodes[e.child].step_id}, {"outcome", outcome_json(e.outcome)}});
    }
    nodes.push_back({{"step_id", n.step_id},
                     {"kind", node_kind_name(n)},
                     {"label", n.kind == msg::NodeKind::kGoal ? "Goal!" : node_label(n)},
                     {"robot_id", n.robot_id},
                     {"role", msg::to_string(n.role)},
                     {"sensed", n.sensed},
                     {"edges", std::move(edges)}});
  }
  return Json{
      {"request_id", id},    {"revision", revision},   {"status", msg::to_string(p->status)},
      {"reason", p->reason}, {"hash", hex(held.hash)}, {"nodes", std::move(nodes)}};
}

Json FleetModel::fleet_json() const {
  std::lock_guard lock(mutex_);
  const auto now = SysClock::now();
  // Which request and step each command belongs to: the in_flight of live requests.
  std::map<std::pair<uint64_t, uint64_t>, std::pair<std::string, const msg::ExecutionStatus*>>
      commands;
  for (const auto& [id, r] : requests_) {
    if (r.status && r.status->in_flight.command_id != 0) {
      commands[{r.status->in_flight.incarnation, r.status->in_flight.command_id}] = {id,
                                                                                     &*r.status};
    }
  }
  Json agents = Json::array();
  std::map<std::string, Json> robots;
  for (const auto& [key, a] : agents_) {
    const auto& s = a.status;
    Json j = {{"robot_id", key.first},
              {"role", msg::to_string(static_cast<msg::Role>(key.second))},
              {"alive", a.alive},
              {"state", agent_state_name(s.state)},
              {"progress", s.progress},
              {"last_heartbeat", since_epoch(a.last_heartbeat)},
              {"heartbeat_age", std::chrono::duration<double>(now - a.last_heartbeat).count()},
              {"actions", s.actions}};
    j["request_id"] = nullptr;
    j["step"] = nullptr;
    if (s.current_command_id != 0) {
      auto c = commands.find({s.current_incarnation, s.current_command_id});
      if (c != commands.end()) {
        const auto& f = c->second.second->in_flight;
        j["request_id"] = c->second.first;
        j["step"] = fmt::format("r{}:{}", c->second.second->revision, f.step_id);
        j["action"] = f.action;
        j["arguments"] = f.arguments;
      }
    }
    agents.push_back(j);
    robots[key.first]["agents"].push_back(std::move(j));
  }
  for (const auto& [id, r] : requests_) {
    if (!r.status || r.status->robot_id.empty() || msg::is_terminal(r.status->state)) continue;
    robots[r.status->robot_id]["queue"].push_back({{"request_id", id},
                                                   {"queue_position", r.status->queue_position},
                                                   {"state", msg::to_string(r.status->state)}});
  }
  Json robot_list = Json::array();
  for (auto& [name, j] : robots) {
    j["robot_id"] = name;
    if (!j.contains("agents")) j["agents"] = Json::array();
    if (!j.contains("queue")) j["queue"] = Json::array();
    auto& q = j["queue"];
    std::sort(q.begin(), q.end(), [](const Json& a, const Json& b) {
      return a["queue_position"].get<uint32_t>() < b["queue_position"].get<uint32_t>();
    });
    robot_list.push_back(std::move(j));
  }
  Json servers = Json::array();
  const Server* active = nullptr;
  for (const auto& [inc, s] : servers_) {
    servers.push_back({{"incarnation", hex(inc)},
                       {"state", server_state_name(s.presence.state)},
                       {"epoch", s.presence.epoch},
                       {"priority", s.presence.priority},
                       {"alive", s.alive},
                       {"started", seconds(s.presence.started)},
                       {"last_seen", since_epoch(s.last_seen)}});
    // The active one is the live ACTIVE server of the highest epoch: its writers are the
    // strongest, so the statuses this model holds come from it (exclusive ownership).
    if (s.alive && s.presence.state == msg::ServerState::kActive &&
        (!active || s.presence.epoch > active->presence.epoch)) {
      active = &s;
    }
  }
  return Json{{"agents", std::move(agents)},
              {"robots", std::move(robot_list)},
              {"servers", std::move(servers)},
              {"active_server", active ? Json(hex(active->presence.incarnation)) : Json(nullptr)},
              {"now", since_epoch(now)}};
}

uint64_t FleetModel::version() const {
  std::lock_guard lock(mutex_);
  return version_;
}

Changes FleetModel::wait_changes(uint64_t seen, std::chrono::milliseconds timeout) const {
  std::unique_lock lock(mutex_);
  const uint64_t wakes = wakes_;
  changed_.wait_for(lock, timeout, [&] { return version_ > seen || wakes_ != wakes; });
  Changes out;
  out.version = version_;
  if (version_ <= seen) return out;
  if (log_.empty() || log_.front().seq > seen + 1) {
    out.reset = true;
    return out;
  }
  for (const auto& c : log_) {
    if (c.seq > seen) out.changes.push_back(c);
  }
  return out;
}

void FleetModel::wake_all() {
  std::lock_guard lock(mutex_);
  ++wakes_;
  changed_.notify_all();
}

size_t FleetModel::request_count() const {
  std::lock_guard lock(mutex_);
  return requests_.size();
}

size_t FleetModel::plan_count() const {
  std::lock_guard lock(mutex_);
  size_t n = 0;
  for (const auto& [id, r] : requests_) {
    for (const auto& [k, rev] : r.revisions) n += rev.plan != nullptr;
  }
  return n;
}

}  // namespace kvp::client::web
