#include "server/engine/engine.h"

#include <algorithm>
#include <atomic>
#include <random>
#include <set>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "idl/msg/incarnation.h"
#include "idl/msg/names.h"
#include "idl/msg/plan_depth.h"
#include "idl/msg/time.h"
#include "idl/msg/validate.h"

namespace kvp::server {
namespace {

// The names a plan's steps act on (their arguments, each once): the task's objects among them
// are what dispatch measures a robot's distance to.
std::vector<std::string> task_names(const msg::Plan& plan) {
  std::set<std::string> names;
  for (const auto& n : plan.nodes) names.insert(n.arguments.begin(), n.arguments.end());
  return {names.begin(), names.end()};
}

std::string describe(const msg::PlanNode& n) {
  std::string s = n.action + "(";
  for (size_t i = 0; i < n.arguments.size(); ++i) s += (i ? ", " : "") + n.arguments[i];
  return s + ")";
}

std::string agent_name(const std::string& robot, msg::Role role) {
  return fmt::format("{}/{}", robot, msg::to_string(role));
}

// FNV-1a over what makes a request what it is (not its stamp or slot): a re-delivery has the
// same fingerprint, a different request under the same name almost surely not.
uint64_t content_fingerprint(const msg::PlanRequest& r) {
  uint64_t h = 1469598103934665603ull;
  const auto mix = [&](std::string_view s) {
    for (unsigned char c : s) h = (h ^ c) * 1099511628211ull;
    h = (h ^ 0xff) * 1099511628211ull;  // field separator
  };
  mix(r.domain);
  mix(r.problem);
  mix(r.goal);
  for (const auto& robot : r.robot_ids) mix(robot);
  mix(fmt::format("{}|{}|{}|{}", r.options.time_limit, static_cast<int>(r.options.mode),
                  r.options.max_replans, r.options.ignore_world));
  return h == 0 ? 1 : h;
}

bool outcome_matches(const msg::Outcome& edge, const msg::Outcome& got) {
  if (edge.kind != got.kind) return false;
  if (edge.kind == msg::OutcomeKind::kBool) return edge.flag == got.flag;
  if (edge.kind == msg::OutcomeKind::kValue) return edge.value == got.value;
  return true;
}

std::string outcome_text(const msg::Outcome& o) {
  switch (o.kind) {
    case msg::OutcomeKind::kNone:
      return "no outcome";
    case msg::OutcomeKind::kBool:
      return o.flag ? "true" : "false";
    case msg::OutcomeKind::kValue:
      return "'" + o.value + "'";
  }
  return "?";
}

}  // namespace

struct Engine::Record {
  msg::PlanRequest request;
  RequestKey key;
  uint64_t fingerprint = 0;
  msg::ExecutionStatus status;
  std::optional<msg::Plan> plan;
  uint32_t revision = 0;
  uint32_t replans_left = 0;
  std::string robot;
  std::vector<ExecutedStep> history;
  // Every step sent, in start order across revisions (ExecutionStatus.executed); the entry of
  // the step being executed. The kDone ones are `history`.
  std::vector<msg::ExecutedStep> executed;
  std::optional<size_t> executed_current;
  // Resumed from an earlier server run: the step in flight was that run's; the answer to the
  // query about it decides (never re-sent under the old id). Without the plan it belonged to
  // (a restart from the journal) the request is replanned once that step is settled.
  bool adopted_step = false;
  bool replan_after_step = false;
  // Resumed by this run and still on the plan it resumed with: before a step is sent, a command
  // of an earlier run that the agent's heartbeat names and no status did is asked about
  // (probe_unknown_command); those asked.
  bool resumed = false;
  bool probing = false;
  std::set<std::pair<uint64_t, uint64_t>> probed;
  std::shared_ptr<std::atomic<bool>> cancel = std::make_shared<std::atomic<bool>>(false);
  bool planning = false;
  bool canceling = false;
  TimePoint cancel_started{};
  TimePoint accepted_at{};
  bool waiting_for_robot = false;
  std::set<msg::Role> roles;
  // The step being executed.
  std::optional<uint32_t> node;
  uint64_t command_incarnation = 0;  // the server run that sent it: ours, or an earlier one's
  uint64_t command_id = 0;
  msg::Time step_started{};
  uint64_t agent_incarnation = 0;  // the agent run the step was sent to
  TimePoint sent_at{};
  int resends = 0;
  bool acked = false;
  std::optional<TimePoint> idle_since;  // the agent reports not running our acked step
  bool querying = false;                // asking the agent for the step's result
  // The step's agent was lost (liveliness, heartbeats): it may only be unreachable (a stalled
  // server or network) and still run the step, so the step waits for it (lost_agent_wait).
  std::optional<TimePoint> agent_lost_at;
  TimePoint queried_at{};
  // Replanning waits until then (back-off), then starts; the failure that caused it.
  std::optional<TimePoint> replan_at;
  std::string last_failure;  // "step action(args): reason" of the last failed step
  // World effects of the executed steps, latest per source: what later commands depend on.
  std::map<std::string, uint64_t> effects;
  std::vector<msg::NodeState> node_states;
  // The plan's action nodes that named no robot (left to dispatch): they are given the robot
  // that executes them, and the plan is published again with it (name_dispatched_robot).
  std::vector<size_t> robot_left_open;
  int done_steps = 0;
  std::vector<std::string> sent_arguments;     // of the current step, run-time values filled
  std::map<std::string, msg::Outcome> sensed;  // sensed formula -> outcome, on this path
  // The world contradiction the current plan revision was made for (its plan assumes the world
  // as seen, while the history alone still disagrees): not a reason to replan again.
  std::string world_accepted;

  bool executes() const { return request.options.mode == msg::Mode::kPlanAndExecute; }
};

Engine::Engine(Outbox& outbox, EngineConfig config, std::vector<std::string> known_robots)
    : out_(outbox),
      config_(config),
      known_robots_(std::move(known_robots)),
      agents_(std::chrono::duration<double>(config.agent_stale_after)),
      incarnation_(config.incarnation != 0 ? config.incarnation : msg::random_incarnation()) {}

Engine::~Engine() = default;

Engine::Record* Engine::find_active(const RequestKey& key) {
  auto it = active_.find(key);
  return it == active_.end() ? nullptr : it->second.get();
}

std::optional<msg::ExecutionStatus> Engine::status(const RequestKey& key) const {
  if (auto it = active_.find(key); it != active_.end()) return it->second->status;
  if (auto it = finished_.find(key); it != finished_.end()) return it->second.status;
  return std::nullopt;
}

void Engine::remember_finished(const msg::ExecutionStatus& status, uint64_t fp) {
  if (!active_.contains({status.client_id, status.request_id})) keep_finished(status, fp);
}

const msg::PlanRequest* Engine::request(const RequestKey& key) const {
  auto it = active_.find(key);
  return it == active_.end() ? nullptr : &it->second->request;
}

uint64_t Engine::fingerprint(const RequestKey& key) const {
  if (auto it = active_.find(key); it != active_.end()) return it->second->fingerprint;
  if (auto it = finished_.find(key); it != finished_.end()) return it->second.fingerprint;
  return 0;
}

void Engine::keep_finished(const msg::ExecutionStatus& status, uint64_t fp) {
  const RequestKey key{status.client_id, status.request_id};
  if (!finished_.contains(key)) finished_order_.push_back(key);
  finished_[key] = {status, fp};
  while (finished_order_.size() > config_.finished_kept) {
    finished_.erase(finished_order_.front());
    finished_order_.pop_front();
  }
}

void Engine::open_executed(Record& r) {
  const auto& n = r.plan->nodes[*r.node];
  msg::ExecutedStep e;
  e.revision = r.revision;
  e.step_id = n.step_id;
  e.action = n.action;
  e.arguments = r.sent_arguments;
  e.robot_id = r.robot;
  e.role = n.role;
  e.start = r.step_started;
  e.state = msg::NodeState::kActive;
  e.sensed = n.sensed;
  r.executed_current = r.executed.size();
  r.executed.push_back(std::move(e));
}

void Engine::close_executed(Record& r, msg::NodeState state, const msg::Outcome& outcome) {
  if (!r.executed_current || *r.executed_current >= r.executed.size()) return;
  auto& e = r.executed[*r.executed_current];
  e.state = state;
  e.end = msg::now();
  e.outcome = outcome;
  r.executed_current.reset();
}

void Engine::publish(Record& r) {
  auto& s = r.status;
  s.reason = msg::bounded(std::move(s.reason));
  s.revision = r.revision;
  s.active_steps.clear();
  s.nodes.clear();
  const msg::Time now = msg::now();
  if (r.plan) {
    // Step ids are per revision: every branch and executed step names the revision of the plan
    // it was taken on (r.plan's, which r.revision passes while a replanning is under way).
    const uint32_t rev = r.plan->revision;
    for (auto& b : s.branches) {
      if (b.revision == 0) b.revision = rev;
    }
    for (size_t i = 0; i < r.plan->nodes.size(); ++i) {
      s.nodes.push_back({r.plan->nodes[i].step_id, r.node_states[i]});
    }
    if (r.node) s.active_steps.push_back(r.plan->nodes[*r.node].step_id);
    // A command being asked about (probing) may be another request's: it is named only once
    // the agent's answer says it is this step's.
    if (r.node && r.command_id != 0 && !r.probing) {
      const auto& n = r.plan->nodes[*r.node];
      s.in_flight = {
          r.command_incarnation, r.command_id, r.agent_incarnation, n.step_id, n.role, n.action,
          r.sent_arguments,      n.sensed,     r.step_started};
    } else {
      s.in_flight = {};
    }
    const int left = r.node ? msg::remaining_depth(*r.plan, *r.node) : 0;
    const int total = r.done_steps + left;
    s.progress = msg::is_terminal(s.state) && s.state == msg::RequestState::kSucceeded
                     ? 1.0f
                     : (total > 0 ? static_cast<float>(r.done_steps) / total : 0.0f);
  }
  if (!r.plan || !r.node) s.in_flight = {};
  s.server_incarnation = incarnation_;
  s.executed = r.executed;
  s.effects.clear();
  for (const auto& [source, sequence] : r.effects) s.effects.push_back({source, sequence});
  s.replans_left = r.replans_left;
  s.stamp = now;
  out_.publish_status(s);
}

void Engine::refuse_reused_id(const msg::PlanRequest& request,
                              const msg::ExecutionStatus& earlier) {
  // The name now stands for the refused request: its status says why, never the earlier
  // request's outcome.
  refuse(request, fmt::format("request id {} of client {} was already used for a different request "
                              "(which ended {}); a new request needs a new id",
                              msg::excerpt(request.request_id), msg::excerpt(request.client_id),
                              msg::to_string(earlier.state)));
}

void Engine::refuse(const msg::PlanRequest& request, const std::string& reason) {
  msg::Plan plan;
  plan.request_id = request.request_id;
  plan.client_id = request.client_id;
  plan.revision = 1;
  plan.status = msg::PlanStatus::kInvalid;
  plan.reason = msg::bounded(reason);
  plan.stamp = msg::now();
  out_.publish_plan(plan);
  msg::ExecutionStatus s;
  s.request_id = request.request_id;
  s.client_id = request.client_id;
  s.revision = 1;
  s.state = msg::RequestState::kFailed;
  s.reason = plan.reason;
  s.stamp = msg::now();
  out_.publish_status(s);
  keep_finished(s, content_fingerprint(request));
  spdlog::warn("request {} of {}: {}", msg::excerpt(request.request_id),
               msg::excerpt(request.client_id), plan.reason);
}

void Engine::on_request(const msg::PlanRequest& request, TimePoint now) {
  const RequestKey key{request.client_id, request.request_id};
  const uint64_t fp = content_fingerprint(request);
  if (auto it = active_.find(key); it != active_.end()) {
    if (it->second->fingerprint != fp) {
      // Not answered: the status under this name belongs to the running request. The client
      // library never does this (it refuses an id in use); a raw writer is told in the log.
      spdlog::warn(
          "request {} of {}: a different request under the name of a running one, "
          "ignored",
          msg::excerpt(request.request_id), msg::excerpt(request.client_id));
    }
    return;
  }
  if (auto it = finished_.find(key); it != finished_.end()) {
    if (it->second.fingerprint == fp || it->second.fingerprint == 0) {
      // The same request again (re-delivered, or re-sent): idempotent. Its outcome is offered
      // again, so a client that re-sends it learns it, and it is not run a second time.
      spdlog::debug("request {}: already finished, its status offered again", request.request_id);
      auto again = it->second.status;
      again.stamp = msg::now();
      out_.publish_status(again);
    } else {
      refuse_reused_id(request, it->second.status);
    }
    return;
  }
  auto record = std::make_unique<Record>();
  Record& r = *record;
  r.request = request;
  r.key = key;
  r.fingerprint = fp;
  r.accepted_at = now;
  r.replans_left =
      request.options.max_replans > 0 ? request.options.max_replans : config_.default_max_replans;
  r.status.request_id = request.request_id;
  r.status.client_id = request.client_id;
  r.status.state = msg::RequestState::kAccepted;
  active_.emplace(key, std::move(record));
  publish(r);

  if (r.executes() && !request.robot_ids.empty()) {
    const auto& robot = request.robot_ids.front();
    const auto seen = agents_.robots();
    if (!seen.contains(robot) &&
        std::find(known_robots_.begin(), known_robots_.end(), robot) == known_robots_.end()) {
      r.revision = 1;
      msg::Plan plan;
      plan.request_id = request.request_id;
      plan.client_id = request.client_id;
      plan.revision = 1;
      plan.status = msg::PlanStatus::kInvalid;
      plan.reason = fmt::format("unknown robot '{}'", msg::excerpt(robot));
      plan.stamp = msg::now();
      out_.publish_plan(plan);
      finish(r, msg::RequestState::kFailed, plan.reason);
      return;
    }
  }
  start_planning(r, now);
}

void Engine::start_planning(Record& r, TimePoint) {
  r.replan_at.reset();
  r.revision += 1;
  r.planning = true;
  r.node.reset();
  r.status.state = msg::RequestState::kPlanning;
  publish(r);
  PlanJob job;
  job.request_id = r.request.request_id;
  job.client_id = r.request.client_id;
  job.revision = r.revision;
  job.request = r.request;
  job.robot_id = r.robot;
  job.history = r.history;
  job.cancel = r.cancel;
  out_.start_planning(std::move(job));
}

void Engine::on_plan(PlanJobResult result, TimePoint now) {
  Record* rp = find_active({result.client_id, result.request_id});
  if (rp == nullptr || result.revision != rp->revision || !rp->planning) return;  // stale
  Record& r = *rp;
  r.planning = false;
  msg::Plan& plan = result.plan;
  plan.request_id = r.request.request_id;
  plan.client_id = r.request.client_id;
  plan.reason = msg::bounded(std::move(plan.reason));
  plan.revision = r.revision;
  plan.stamp = msg::now();
  if (r.canceling) {
    if (plan.status == msg::PlanStatus::kSolved || plan.status == msg::PlanStatus::kLimit) {
      plan.status = msg::PlanStatus::kCanceled;
      plan.reason = "canceled while planning";
      plan.nodes.clear();
    }
    out_.publish_plan(plan);
    finish(r, msg::RequestState::kCanceled, "canceled while planning");
    return;
  }
  out_.publish_plan(plan);
  if (plan.status != msg::PlanStatus::kSolved) {
    const std::string why = plan.reason.empty() ? "no plan" : plan.reason;
    finish(r, msg::RequestState::kFailed,
           r.revision > 1 ? fmt::format("replanning failed: {}", why) : why);
    return;
  }
  r.plan = std::move(plan);
  // No earlier run sent a step of a plan this run made: nothing of theirs to ask about. Step ids
  // restart at 1 in every revision, so an earlier revision's command answering "step 2" would
  // pass for this revision's step 2, which then never ran (probe_unknown_command).
  r.resumed = false;
  r.robot_left_open.clear();
  for (size_t i = 0; i < r.plan->nodes.size(); ++i) {
    const auto& n = r.plan->nodes[i];
    if (n.kind == msg::NodeKind::kAction && n.robot_id.empty()) r.robot_left_open.push_back(i);
  }
  r.node_states.assign(r.plan->nodes.size(), msg::NodeState::kPending);
  r.roles.clear();
  for (const auto& n : r.plan->nodes) {
    if (n.kind == msg::NodeKind::kAction) r.roles.insert(n.role);
  }
  if (!r.executes()) {
    finish(r, msg::RequestState::kSucceeded, "");
    return;
  }
  start_execution(r, now);
}

std::optional<dispatch::Candidate> Engine::choose_robot(const Record& r, TimePoint now,
                                                        bool* wait) const {
  *wait = false;
  std::vector<std::string> names;
  if (!r.request.robot_ids.empty()) {
    names = r.request.robot_ids;
  } else {
    for (const auto& robot : agents_.robots()) names.push_back(robot);
  }
  std::vector<dispatch::Candidate> candidates;
  std::optional<size_t> current;
  const auto waiting_for = robot_queues_.robot_of(r.key);
  // Distances only matter between robots that tie on idle/queue: asked for when two or more
  // robots are named (the world lookup is the shell's).
  std::map<std::string, double> distances;
  if (names.size() > 1 && r.plan) distances = out_.robot_distances(names, task_names(*r.plan));
  for (const auto& robot : names) {
    if (std::any_of(candidates.begin(), candidates.end(),
                    [&](const dispatch::Candidate& c) { return c.robot_id == robot; })) {
      continue;  // named twice
    }
    auto holder = robot_holder_.find(robot);
    dispatch::Candidate c;
    c.robot_id = robot;
    c.able = agents_.able(robot, r.roles);
    c.busy = holder != robot_holder_.end() && holder->second != r.key;
    c.ahead = robot_queues_.ahead_of(robot, r.key);
    if (auto d = distances.find(robot); d != distances.end()) c.distance = d->second;
    if (waiting_for == robot) current = candidates.size();
    candidates.push_back(std::move(c));
  }
  if (auto best = dispatch::choose(candidates, current)) return candidates[*best];
  // None able: wait a little for agents to appear.
  *wait = now - r.accepted_at < std::chrono::duration<double>(config_.robot_wait);
  return std::nullopt;
}

void Engine::start_execution(Record& r, TimePoint now) {
  // Requests that ended, are being canceled or hold a robot no longer wait: once per tick (all
  // calls of one on_tick share `now`), so that a queue never waits behind a request gone.
  if (now != queues_pruned_at_) {
    queues_pruned_at_ = now;
    robot_queues_.retain([&](const RequestKey& key) {
      auto it = active_.find(key);
      return it != active_.end() && it->second->waiting_for_robot && !it->second->canceling;
    });
  }
  auto held = r.robot.empty() ? robot_holder_.end() : robot_holder_.find(r.robot);
  const bool holding = held != robot_holder_.end() && held->second == r.key;
  if (!holding || !agents_.able(r.robot, r.roles)) {
    if (holding) robot_holder_.erase(held);
    r.robot.clear();
    bool wait = false;
    auto robot = choose_robot(r, now, &wait);
    if (!robot) {
      robot_queues_.remove(r.key);
      if (wait) {
        const bool changed = !r.waiting_for_robot || !r.status.robot_id.empty();
        r.waiting_for_robot = true;
        r.status.state = msg::RequestState::kExecuting;
        r.status.reason = "waiting for a robot able to execute the plan";
        r.status.robot_id.clear();
        r.status.queue_position = 0;
        if (changed) publish(r);
        return;
      }
      std::string missing;
      for (auto role : r.roles) {
        const std::string robot =
            r.request.robot_ids.empty() ? std::string() : r.request.robot_ids.front();
        if (robot.empty() || !agents_.alive(robot, role)) {
          missing += fmt::format("{}{}", missing.empty() ? "" : ", ", msg::to_string(role));
        }
      }
      finish(
          r, msg::RequestState::kFailed,
          r.request.robot_ids.empty()
              ? fmt::format("no robot has alive agents for every role the plan needs ({})", missing)
              : fmt::format("robot '{}' has no alive agent for the role(s) the plan needs: "
                            "{} (waited {:.1f} s; server.yaml supervision.robot_wait)",
                            r.request.robot_ids.front(), missing, config_.robot_wait));
      return;
    }
    if (!dispatch::free_now(*robot)) {
      // Queue on the cheapest robot: the status names it and how many are served before us.
      robot_queues_.enqueue(robot->robot_id, r.key);
      const uint32_t position = static_cast<uint32_t>((robot->busy ? 1 : 0) + robot->ahead);
      const bool changed = !r.waiting_for_robot || r.status.robot_id != robot->robot_id ||
                           r.status.queue_position != position;
      r.waiting_for_robot = true;
      r.status.state = msg::RequestState::kExecuting;
      r.status.reason = fmt::format("waiting for robot {} ({} ahead)", robot->robot_id, position);
      r.status.robot_id = robot->robot_id;
      r.status.queue_position = position;
      if (changed) publish(r);
      return;
    }
    r.robot = robot->robot_id;
  }
  robot_queues_.remove(r.key);
  r.waiting_for_robot = false;
  robot_holder_[r.robot] = r.key;
  r.status.robot_id = r.robot;
  r.status.queue_position = 0;
  r.status.state = msg::RequestState::kExecuting;
  // A replan's reason stays (why it replanned); the wait is over.
  if (r.revision <= 1 || r.status.reason.starts_with("waiting for ")) r.status.reason.clear();
  name_dispatched_robot(r);
  dispatch(r, 0, now);
}

void Engine::name_dispatched_robot(Record& r) {
  bool changed = false;
  for (size_t i : r.robot_left_open) {
    auto& n = r.plan->nodes[i];
    if (n.robot_id != r.robot) {
      n.robot_id = r.robot;
      changed = true;
    }
  }
  if (changed) out_.publish_plan(*r.plan);
}

void Engine::dispatch(Record& r, uint32_t node, TimePoint now) {
  // Branch nodes decide on a value sensed earlier on this path; they are not sent anywhere.
  while (r.plan->nodes[node].kind == msg::NodeKind::kBranch) {
    const auto& b = r.plan->nodes[node];
    r.node_states[node] = msg::NodeState::kDone;
    auto sensed = r.sensed.find(b.sensed);
    std::optional<uint32_t> next;
    if (sensed != r.sensed.end()) {
      for (const auto& e : b.edges) {
        if (!next && outcome_matches(e.outcome, sensed->second)) next = e.child;
      }
    }
    if (!next) {
      r.node = node;
      step_failed(r,
                  sensed == r.sensed.end()
                      ? fmt::format("branch on {}: its value was never sensed", b.sensed)
                      : fmt::format("branch on {}: outcome {} has no branch in the plan", b.sensed,
                                    outcome_text(sensed->second)),
                  true, now);
      return;
    }
    r.status.branches.push_back({b.step_id, sensed->second});
    for (const auto& e : b.edges) {
      if (e.child != *next && r.node_states[e.child] == msg::NodeState::kPending) {
        r.node_states[e.child] = msg::NodeState::kSkipped;
      }
    }
    node = *next;
  }
  const auto& n = r.plan->nodes[node];
  if (n.kind == msg::NodeKind::kGoal) {
    r.node_states[node] = msg::NodeState::kDone;
    r.node.reset();
    finish(r, msg::RequestState::kSucceeded, "");
    return;
  }
  // Before each step after the first: has the world moved away from what the plan assumes?
  if (!r.history.empty()) {
    auto why = out_.world_contradiction(r.request, r.history, r.history.back().arguments);
    if (why && *why != r.world_accepted) {
      r.world_accepted = *why;
      r.node.reset();  // still the step that just succeeded: not to be marked failed
      step_failed(r, "the world changed: " + *why, true, now);
      return;
    }
  }
  r.node = node;
  r.command_incarnation = incarnation_;
  r.command_id = next_command_id_++;
  r.adopted_step = false;
  r.step_started = msg::now();
  command_owner_[{r.command_incarnation, r.command_id}] = r.key;
  r.resends = 0;
  r.acked = false;
  r.querying = false;
  r.agent_lost_at.reset();
  r.idle_since.reset();
  const auto* agent = agents_.find(r.robot, n.role);
  r.agent_incarnation = agent ? agent->last.agent_incarnation : 0;
  r.node_states[node] = msg::NodeState::kActive;
  // Run-time arguments "[f(a)]" take the value sensed for f(a).
  r.sent_arguments = n.arguments;
  for (auto& arg : r.sent_arguments) {
    if (arg.size() > 2 && arg.front() == '[' && arg.back() == ']') {
      auto v = r.sensed.find(arg.substr(1, arg.size() - 2));
      if (v != r.sensed.end() && v->second.kind == msg::OutcomeKind::kValue) arg = v->second.value;
    }
  }
  if (r.resumed && agent && probe_unknown_command(r, *agent, now)) return;
  open_executed(r);  // with the arguments as sent
  if (!agents_.alive(r.robot, n.role)) {
    step_failed(r, fmt::format("agent {} is not alive", agent_name(r.robot, n.role)), true, now);
    return;
  }
  // The status first: a standby that takes over between the two knows what to ask about.
  publish(r);
  send_current(r, now);
}

// The command for the current step of `r`: EXECUTE carries the action, STOP only the ids.
msg::StepCommand Engine::command_for(const Record& r, msg::CommandKind kind) const {
  const auto& n = r.plan->nodes[*r.node];
  msg::StepCommand c;
  c.robot_id = r.robot;
  c.role = n.role;
  c.incarnation = r.command_incarnation;
  c.command_id = r.command_id;
  c.agent_incarnation = r.agent_incarnation;
  c.kind = kind;
  c.request_id = r.request.request_id;
  c.revision = r.revision;
  c.step_id = n.step_id;
  if (kind == msg::CommandKind::kExecute) {
    c.action = n.action;
    c.arguments = r.sent_arguments;
    c.motion = n.motion;
    for (const auto& [source, sequence] : r.effects) {
      if (c.depends_on.size() < msg::kMaxDependencies) c.depends_on.push_back({source, sequence});
    }
  }
  c.stamp = msg::now();
  return c;
}

void Engine::send_current(Record& r, TimePoint now) {
  r.sent_at = now;
  out_.send_command(command_for(r, msg::CommandKind::kExecute));
}

void Engine::query_result(Record& r, TimePoint now) {
  if (!r.querying) {
    spdlog::info("request {}: asking agent {} for the result of step {} (command {})",
                 r.request.request_id, agent_name(r.robot, r.plan->nodes[*r.node].role),
                 r.plan->nodes[*r.node].step_id, r.command_id);
  }
  r.querying = true;
  r.queried_at = now;
  out_.send_command(command_for(r, msg::CommandKind::kQuery));
}

void Engine::on_step_result(const msg::StepResult& result, TimePoint now) {
  // Answers a command of this run, or of an earlier run whose step a resumed request waits for.
  auto owner = command_owner_.find({result.incarnation, result.command_id});
  if (owner == command_owner_.end()) return;
  Record* rp = find_active(owner->second);
  if (rp == nullptr || !rp->node || rp->command_id != result.command_id ||
      rp->command_incarnation != result.incarnation) {
    return;  // stale
  }
  Record& r = *rp;
  if (result.robot_id != r.robot || result.role != r.plan->nodes[*r.node].role) return;
  if (r.agent_lost_at) {  // it answers: reachable after all
    r.agent_lost_at.reset();
    spdlog::info("request {}: agent {} is back (it answered)", r.request.request_id,
                 agent_name(result.robot_id, result.role));
  }
  if (r.probing) {
    r.probing = false;
    const bool this_step = result.request_id == r.request.request_id &&
                           result.step_id == r.plan->nodes[*r.node].step_id;
    if (!this_step) {
      // Another step's command (e.g. the one before): nothing of this step ran yet.
      resume_unrun_step(r, "the agent's last command was another step's", now);
      return;
    }
    // It is this step's: its entry opens and the status names it, so that a server taking
    // over from here asks about it as the step in flight.
    open_executed(r);
    publish(r);
  }
  switch (result.state) {
    case msg::StepState::kAccepted:
      r.acked = true;
      break;
    case msg::StepState::kRunning:
      r.acked = true;
      r.querying = false;
      r.idle_since.reset();
      break;
    case msg::StepState::kSucceeded:
      step_succeeded(r, result, now);
      break;
    case msg::StepState::kFailed:
    case msg::StepState::kRejected:
      if (r.adopted_step && result.state == msg::StepState::kRejected && !r.canceling) {
        // The agent never ran the earlier run's command (or refused it): the step did not
        // run, so it is sent again under this run's own id.
        resume_unrun_step(r, result.reason, now);
        break;
      }
      if (r.canceling) {
        finish(r, msg::RequestState::kCanceled, r.status.reason);
      } else {
        step_failed(r,
                    fmt::format("step {} {} {}: {}", r.plan->nodes[*r.node].step_id,
                                describe(r.plan->nodes[*r.node]),
                                result.state == msg::StepState::kFailed ? "failed" : "rejected",
                                result.reason.empty() ? "no reason given" : result.reason),
                    true, now,
                    // The same action failing for the same reason in the next revision (whose
                    // step ids differ) is the same failure.
                    fmt::format("{} {}: {}", describe(r.plan->nodes[*r.node]),
                                static_cast<int>(result.state), result.reason));
      }
      break;
    case msg::StepState::kCanceled:
      if (r.canceling) {
        finish(r, msg::RequestState::kCanceled, r.status.reason);
      } else {
        step_failed(r, "step canceled by the agent: " + result.reason, true, now);
      }
      break;
  }
}

void Engine::step_succeeded(Record& r, const msg::StepResult& result, TimePoint now) {
  const uint32_t node = *r.node;
  const auto& n = r.plan->nodes[node];
  r.node_states[node] = msg::NodeState::kDone;
  r.done_steps += 1;
  r.history.push_back({n.action, r.sent_arguments, result.outcome});
  close_executed(r, msg::NodeState::kDone, result.outcome);
  if (!result.effect.source_id.empty()) {
    auto& seq = r.effects[result.effect.source_id];
    seq = std::max(seq, result.effect.sequence_number);
  }
  if (!n.sensed.empty() && result.outcome.kind != msg::OutcomeKind::kNone) {
    r.sensed[n.sensed] = result.outcome;
  }
  command_owner_.erase({r.command_incarnation, r.command_id});
  r.adopted_step = false;
  if (r.canceling) {
    r.node.reset();
    finish(r, msg::RequestState::kCanceled, r.status.reason);
    return;
  }
  if (r.replan_after_step) {  // resumed without its plan: plan the rest from the history
    r.replan_after_step = false;
    r.node.reset();
    start_planning(r, now);
    return;
  }
  dispatch(r, n.edges.front().child, now);
}

void Engine::step_failed(Record& r, const std::string& why, bool can_replan, TimePoint now,
                         const std::string& signature) {
  const std::string reason = msg::bounded(why, msg::kMaxReasonBytes / 2);
  const std::string failure = signature.empty() ? reason : signature;
  if (r.node) {
    r.node_states[*r.node] = msg::NodeState::kFailed;
    command_owner_.erase({r.command_incarnation, r.command_id});
    close_executed(r, msg::NodeState::kFailed, {});
  }
  r.node.reset();
  r.querying = false;
  r.agent_lost_at.reset();
  r.adopted_step = false;
  r.replan_after_step = false;
  spdlog::info("request {}: {}", r.request.request_id, reason);
  if (can_replan && !r.canceling && !r.last_failure.empty() && failure == r.last_failure) {
    finish(r, msg::RequestState::kFailed,
           reason + " (the same step failed the same way twice: not replanning again)");
    return;
  }
  r.last_failure = failure;
  if (can_replan && r.replans_left > 0 && !r.canceling) {
    replan_or_fail(r, reason, now);
    return;
  }
  finish(r, msg::RequestState::kFailed,
         r.replans_left == 0 && can_replan ? reason + " (no replanning attempt left)" : reason);
}

void Engine::replan_or_fail(Record& r, const std::string& reason, TimePoint now) {
  const uint32_t max = r.request.options.max_replans > 0 ? r.request.options.max_replans
                                                         : config_.default_max_replans;
  const uint32_t attempt = max - r.replans_left;  // 0 for the first replanning
  r.replans_left -= 1;
  r.status.reason = fmt::format("replanning (revision {}): {}", r.revision + 1, reason);
  // Back off: the world (or an agent) may need a moment; each later attempt waits longer.
  const double wait = config_.replan_backoff * static_cast<double>(1u << std::min(attempt, 6u));
  if (wait <= 0) {
    start_planning(r, now);
    return;
  }
  r.replan_at =
      now + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(wait));
  r.status.state = msg::RequestState::kExecuting;
  publish(r);
}

void Engine::on_cancel(const msg::Cancel& cancel, TimePoint now) {
  Record* rp = find_active({cancel.client_id, cancel.request_id});
  if (rp == nullptr || rp->canceling) return;
  Record& r = *rp;
  r.canceling = true;
  r.cancel->store(true);
  r.cancel_started = now;
  const std::string reason =
      cancel.reason.empty() ? "canceled" : "canceled: " + msg::excerpt(cancel.reason, 512);
  r.replan_at.reset();
  if (r.planning) {  // on_plan() finishes it when the planner returns (it polls the flag)
    r.status.state = msg::RequestState::kCanceling;
    r.status.reason = reason;
    publish(r);
    return;
  }
  if (!r.node) {
    finish(r, msg::RequestState::kCanceled, reason);
    return;
  }
  r.querying = false;
  r.status.state = msg::RequestState::kCanceling;
  r.status.reason = reason;
  out_.send_command(command_for(r, msg::CommandKind::kStop));
  publish(r);
}

void Engine::on_agent_status(const msg::AgentStatus& status, TimePoint now) {
  agents_.heartbeat(status, now);
  if (status.state == msg::AgentState::kShutdown) {
    on_agent_lost(status.robot_id, status.role, now);
    return;
  }
  // What the heartbeat says of the step we believe this agent runs.
  std::vector<Record*> restarted;
  for (auto& [id, rec] : active_) {
    Record& r = *rec;
    if (!r.node || r.robot != status.robot_id) continue;
    if (r.plan->nodes[*r.node].role != status.role) continue;
    if (r.agent_incarnation != 0 && status.agent_incarnation != r.agent_incarnation) {
      restarted.push_back(&r);
      continue;
    }
    if (r.agent_lost_at) {
      // The same agent run is back: ask what became of the step (it answers from its ledger;
      // a command it never received is then sent again under the same id, never a new one).
      r.agent_lost_at.reset();
      spdlog::info("request {}: agent {} is back", r.request.request_id,
                   agent_name(status.robot_id, status.role));
      query_result(r, now);
    }
    const bool ours = status.current_incarnation == r.command_incarnation &&
                      status.current_command_id == r.command_id;
    const bool ended_ours =
        status.last_incarnation == r.command_incarnation && status.last_command_id == r.command_id;
    if (ours) {
      r.acked = true;
      r.idle_since.reset();
    } else if (ended_ours && !r.canceling) {
      // It ended our step: its result is on its way (results and heartbeats travel on two
      // topics) or was lost; after idle_grace on_tick asks for it.
      r.acked = true;
      if (!r.idle_since) r.idle_since = now;
    } else if (r.acked && !r.idle_since) {
      r.idle_since = now;
    }
  }
  for (Record* r : restarted) {
    if (r->canceling) {
      finish(*r, msg::RequestState::kCanceled, r->status.reason + " (the agent restarted)");
      continue;
    }
    step_failed(
        *r,
        fmt::format("agent {} restarted during step {}; whether the step ran is unknown",
                    agent_name(status.robot_id, status.role), r->plan->nodes[*r->node].step_id),
        true, now);
  }
}

void Engine::on_agent_lost(const std::string& robot, msg::Role role, TimePoint now) {
  agents_.lost(robot, role);
  std::vector<Record*> affected;
  for (auto& [id, rec] : active_) {
    if (rec->node && rec->robot == robot && rec->plan->nodes[*rec->node].role == role) {
      affected.push_back(rec.get());
    }
  }
  for (Record* r : affected) {
    if (r->canceling) {
      finish(*r, msg::RequestState::kCanceled, r->status.reason + " (agent lost while stopping)");
    } else if (!r->agent_lost_at) {
      r->agent_lost_at = now;
      spdlog::info("request {}: agent {} lost during step {}; waiting {:.1f} s for it to return",
                   r->request.request_id, agent_name(robot, role), r->plan->nodes[*r->node].step_id,
                   config_.lost_agent_wait);
    }
  }
}

void Engine::give_up_lost_step(Record& r, TimePoint now) {
  const std::string robot = r.robot;
  const std::string why =
      fmt::format("agent {} lost during step {}", agent_name(robot, r.plan->nodes[*r.node].role),
                  r.plan->nodes[*r.node].step_id);
  // Another robot may take the request over only when nothing of it can have happened on this
  // one: the executed history is replayed onto the new robot's plan, and what this robot did
  // (an object lifted into its hand) is not the new robot's. A step the agent acknowledged
  // may be running still, with nobody to stop it.
  const bool ran_here =
      r.acked || std::any_of(r.executed.begin(), r.executed.end(), [&](const auto& e) {
        return e.robot_id == robot && e.state == msg::NodeState::kDone;
      });
  if (!r.request.robot_ids.empty() || ran_here) {
    step_failed(
        r,
        r.request.robot_ids.empty()
            ? why + fmt::format("; not moved to another robot: steps of it ran on {}", robot)
            : why,
        false, now);
    return;
  }
  // Replanning for the same robot cannot help while its agent is gone; another robot may.
  robot_holder_.erase(robot);
  r.robot.clear();
  step_failed(r, why, true, now);
}

void Engine::on_tick(TimePoint now) {
  for (const auto& [robot, role] : agents_.expire(now)) on_agent_lost(robot, role, now);
  std::vector<Record*> records;
  for (auto& [id, rec] : active_) records.push_back(rec.get());
  for (Record* rp : records) {
    Record& r = *rp;
    if (r.waiting_for_robot && !r.canceling) {
      start_execution(r, now);
      continue;
    }
    if (r.replan_at && now >= *r.replan_at && !r.canceling) {
      start_planning(r, now);
      continue;
    }
    if (!r.node) continue;
    if (r.canceling) {
      if (now - r.cancel_started > std::chrono::duration<double>(config_.stop_timeout)) {
        finish(r, msg::RequestState::kCanceled,
               r.status.reason + " (the agent did not confirm the stop in time)");
      }
      continue;
    }
    if (r.agent_lost_at) {
      if (now - *r.agent_lost_at > std::chrono::duration<double>(config_.lost_agent_wait)) {
        give_up_lost_step(r, now);
      }
      continue;
    }
    if (r.querying) {
      // Waiting for the agent's answer; the answer, its liveliness or a restart decides.
      if (now - r.queried_at > std::chrono::duration<double>(config_.query_period)) {
        query_result(r, now);
      }
      continue;
    }
    if (!r.acked && now - r.sent_at > std::chrono::duration<double>(config_.ack_timeout)) {
      if (r.resends >= config_.max_resends) {
        // It may have arrived and run with every answer lost: ask, never assume.
        query_result(r, now);
        continue;
      }
      r.resends += 1;
      send_current(r, now);  // same command id: the agent runs it at most once
      continue;
    }
    if (r.idle_since && now - *r.idle_since > std::chrono::duration<double>(config_.idle_grace)) {
      query_result(r, now);  // its result may be late or lost: retrieve it, never re-run
    }
  }
}

void Engine::finish(Record& r, msg::RequestState state, const std::string& reason) {
  if (r.node) {
    command_owner_.erase({r.command_incarnation, r.command_id});
    close_executed(r, msg::NodeState::kFailed, {});  // stopped (canceled) or given up
  }
  r.node.reset();
  r.cancel->store(true);  // a planning job still running may stop
  r.status.state = state;
  r.status.reason = reason;
  publish(r);
  if (!r.robot.empty()) {
    auto holder = robot_holder_.find(r.robot);
    if (holder != robot_holder_.end() && holder->second == r.key) robot_holder_.erase(holder);
  }
  const RequestKey key = r.key;
  spdlog::info("request {}: {} {}", key.request_id, msg::to_string(state), reason);
  keep_finished(r.status, r.fingerprint);
  active_.erase(key);  // r is gone after this line
}

bool has_step_in_flight(const msg::ExecutionStatus& st) {
  const auto& f = st.in_flight;
  if (f.command_id == 0 || f.incarnation == 0) return false;
  return std::any_of(st.executed.begin(), st.executed.end(), [&](const msg::ExecutedStep& e) {
    return e.state == msg::NodeState::kActive && e.step_id == f.step_id && e.action == f.action;
  });
}

void Engine::adopt(const msg::PlanRequest& request, const msg::ExecutionStatus& st,
                   std::optional<msg::Plan> plan, TimePoint now) {
  const RequestKey key{request.client_id, request.request_id};
  if (active_.contains(key) || finished_.contains(key)) return;
  auto record = std::make_unique<Record>();
  Record& r = *record;
  r.request = request;
  r.key = key;
  r.fingerprint = content_fingerprint(request);
  r.accepted_at = now;
  r.replans_left = st.replans_left;
  r.status = st;
  r.status.in_flight = {};
  r.revision = st.revision;
  // The robot it holds (queue position 0); a request still queued for one is chosen again.
  r.robot = st.queue_position == 0 ? st.robot_id : std::string();
  r.executed = st.executed;
  for (const auto& e : st.executed) {
    if (e.state != msg::NodeState::kDone) continue;
    r.history.push_back({e.action, e.arguments, e.outcome});
    if (!e.sensed.empty() && e.outcome.kind != msg::OutcomeKind::kNone)
      r.sensed[e.sensed] = e.outcome;
  }
  for (const auto& d : st.effects) r.effects[d.source_id] = d.sequence_number;
  r.resumed = true;
  r.status.reason = fmt::format("resumed by server run {:016x} from run {:016x}", incarnation_,
                                st.server_incarnation);
  active_.emplace(key, std::move(record));
  if (!r.robot.empty() && r.executes()) {
    // A robot another resumed request already holds (its status is the later word on it) is
    // not taken: this one queues for a robot again.
    auto [holder, free] = robot_holder_.try_emplace(r.robot, key);
    if (!free && holder->second != key) r.robot.clear();
  }
  spdlog::info(
      "request {}: resumed from server run {:016x} at revision {} ({}, {} steps executed{})",
      msg::excerpt(request.request_id), st.server_incarnation, st.revision,
      msg::to_string(st.state), st.executed.size(),
      st.in_flight.command_id ? fmt::format(", step {} in flight", st.in_flight.step_id) : "");
  const auto replan = [&] {
    // start_planning() makes the next revision: re-plan the one that was being planned.
    if ((st.state == msg::RequestState::kAccepted || st.state == msg::RequestState::kPlanning) &&
        r.revision > 0) {
      r.revision -= 1;
    }
    r.plan.reset();
    start_planning(r, now);
  };
  if (!r.executes()) {
    replan();
    return;
  }
  if (plan && plan->revision == st.revision && plan->status == msg::PlanStatus::kSolved &&
      !plan->nodes.empty()) {
    r.plan = std::move(*plan);
    r.node_states.assign(r.plan->nodes.size(), msg::NodeState::kPending);
    for (const auto& ns : st.nodes) {
      for (size_t i = 0; i < r.plan->nodes.size(); ++i) {
        if (r.plan->nodes[i].step_id == ns.step_id) r.node_states[i] = ns.state;
      }
    }
    for (const auto& n : r.plan->nodes) {
      if (n.kind == msg::NodeKind::kAction) r.roles.insert(n.role);
    }
    r.done_steps = static_cast<int>(
        std::count(r.node_states.begin(), r.node_states.end(), msg::NodeState::kDone));
  }
  const auto& f = st.in_flight;
  // A step in flight has its entry open in the executed list (dispatch opens it before the
  // status naming the command is published), and its command is no other resumed request's.
  // A status that names a command without either is not trusted with it: that request goes on
  // from its executed history, and before its next step is sent the agent is asked about
  // whatever it ran last (probe_unknown_command). Two requests waiting on one command's answer
  // would leave one of them waiting for ever.
  const bool entry_open = has_step_in_flight(st);
  const bool claimed = command_owner_.contains({f.incarnation, f.command_id});
  if (f.command_id != 0 && f.incarnation != 0 && (!entry_open || claimed)) {
    spdlog::warn(
        "request {}: its status names command {} of server run {:016x} (step {}) {}; "
        "going on from its executed history instead",
        msg::excerpt(request.request_id), f.command_id, f.incarnation, f.step_id,
        claimed ? "that another resumed request holds" : "without an executed entry");
  } else if (f.command_id != 0 && f.incarnation != 0) {
    std::optional<uint32_t> node;
    if (r.plan) {
      for (uint32_t i = 0; i < r.plan->nodes.size(); ++i) {
        const auto& n = r.plan->nodes[i];
        if (n.kind == msg::NodeKind::kAction && n.step_id == f.step_id && n.action == f.action) {
          node = i;
        }
      }
    }
    if (!node) {
      // The plan of the step is not at hand: a one-step stand-in carries the step until its
      // answer arrives; then the rest is replanned from the history.
      msg::Plan stand_in;
      stand_in.request_id = request.request_id;
      stand_in.client_id = request.client_id;
      stand_in.revision = r.revision;
      stand_in.status = msg::PlanStatus::kSolved;
      msg::PlanNode step;
      step.step_id = f.step_id;
      step.kind = msg::NodeKind::kAction;
      step.action = f.action;
      step.arguments = f.arguments;
      step.role = f.role;
      step.sensed = f.sensed;
      step.edges.push_back({{}, 1});
      msg::PlanNode goal;
      goal.step_id = f.step_id + 1;
      goal.kind = msg::NodeKind::kGoal;
      stand_in.nodes = {step, goal};
      r.plan = std::move(stand_in);
      r.node_states = {msg::NodeState::kActive, msg::NodeState::kPending};
      r.roles = {f.role};
      r.replan_after_step = true;
      node = 0;
    }
    r.node = node;
    r.node_states[*node] = msg::NodeState::kActive;
    r.command_incarnation = f.incarnation;
    r.command_id = f.command_id;
    r.agent_incarnation = f.agent_incarnation;
    r.sent_arguments = f.arguments;
    r.step_started = f.started;
    r.adopted_step = true;
    r.sent_at = now;
    command_owner_[{f.incarnation, f.command_id}] = key;
    r.probed.insert({f.incarnation, f.command_id});  // known: never asked about as unknown
    for (size_t i = r.executed.size(); i-- > 0;) {
      const auto& e = r.executed[i];
      if (e.state == msg::NodeState::kActive && e.step_id == f.step_id && e.action == f.action) {
        r.executed_current = i;
        break;
      }
    }
    if (!r.executed_current) open_executed(r);
    if (st.state == msg::RequestState::kCanceling) {
      r.canceling = true;
      r.cancel->store(true);
      r.cancel_started = now;
      out_.send_command(command_for(r, msg::CommandKind::kStop));
      publish(r);
      return;
    }
    r.status.state = msg::RequestState::kExecuting;
    query_result(r, now);  // what did the step do?
    publish(r);
    return;
  }
  if (st.state == msg::RequestState::kCanceling) {
    finish(r, msg::RequestState::kCanceled, st.reason);
    return;
  }
  const bool failed_node = std::find(r.node_states.begin(), r.node_states.end(),
                                     msg::NodeState::kFailed) != r.node_states.end();
  if (!r.plan || failed_node || st.state == msg::RequestState::kAccepted ||
      st.state == msg::RequestState::kPlanning) {
    replan();
    return;
  }
  // Between two steps of the plan: continue after the last step of this revision that ran.
  uint32_t next = 0;
  for (auto e = r.executed.rbegin(); e != r.executed.rend() && next == 0; ++e) {
    if (e->revision != r.revision || e->state != msg::NodeState::kDone) continue;
    for (const auto& n : r.plan->nodes) {
      if (n.kind == msg::NodeKind::kAction && n.step_id == e->step_id && !n.edges.empty()) {
        next = n.edges.front().child;
      }
    }
    break;
  }
  if (r.robot.empty() || next == 0) {
    start_execution(r, now);
    return;
  }
  r.status.state = msg::RequestState::kExecuting;
  dispatch(r, next, now);
}

bool Engine::probe_unknown_command(Record& r, const AgentInfo& agent, TimePoint now) {
  // After a takeover the agent may run, or have just run, a command of an earlier server run
  // that no status told this one of (lost with that run). Its heartbeat names it: ask about it
  // before sending anything. If it is this very step, its answer settles the step, which is
  // then never sent again.
  const auto& hb = agent.last;
  std::pair<uint64_t, uint64_t> cmd{0, 0};
  if (hb.current_command_id != 0 && hb.current_incarnation != incarnation_) {
    cmd = {hb.current_incarnation, hb.current_command_id};
  } else if (hb.last_command_id != 0 && hb.last_incarnation != incarnation_) {
    cmd = {hb.last_incarnation, hb.last_command_id};
  }
  if (cmd.second == 0 || command_owner_.contains(cmd) || r.probed.contains(cmd)) return false;
  r.probed.insert(cmd);
  command_owner_.erase({r.command_incarnation, r.command_id});  // the id dispatch just took
  r.command_incarnation = cmd.first;
  r.command_id = cmd.second;
  r.agent_incarnation = hb.agent_incarnation;
  r.adopted_step = true;
  r.probing = true;
  r.sent_at = now;
  command_owner_[cmd] = r.key;
  // No entry and no in-flight command in the status yet (publish): the answer says whose
  // command it is (on_step_result).
  query_result(r, now);
  publish(r);
  return true;
}

void Engine::resume_unrun_step(Record& r, const std::string& why, TimePoint now) {
  spdlog::info("request {}: step {} of the earlier server run did not run ({}); sending it again",
               r.request.request_id, r.plan->nodes[*r.node].step_id, why);
  command_owner_.erase({r.command_incarnation, r.command_id});
  const uint32_t node = *r.node;
  r.adopted_step = false;
  // Its entry goes: the step did not run (dispatch opens a new one).
  if (r.executed_current && *r.executed_current + 1 == r.executed.size()) r.executed.pop_back();
  r.executed_current.reset();
  r.node.reset();
  if (r.replan_after_step) {
    r.replan_after_step = false;
    start_planning(r, now);
    return;
  }
  r.node_states[node] = msg::NodeState::kPending;
  dispatch(r, node, now);
}

void Engine::abort_all(const std::string& reason, TimePoint) {
  std::vector<Record*> records;
  for (auto& [id, rec] : active_) records.push_back(rec.get());
  for (Record* r : records) finish(*r, msg::RequestState::kAborted, reason);
}

}  // namespace kvp::server
