// A FAKE KVP server for the client's tests only: it stands in for server/ (written separately)
// and speaks the protocol of idl/README.md over real DDS, with a scripted plan and execution
// instead of planning. Nothing outside tests/client uses it.
//
//   kvp_client_fake_server DOMAIN_ID [--step-ms N] [--lifetime-s N] [--dds-config XML]
//
// Per PlanRequest_ (by its domain field):
//   "bad"        ACCEPTED, a Plan_ with PLAN_INVALID and a reason, FAILED with that reason
//   "bad-problem" the same, the reason naming a position in the sent problem as kvp-server
//                does: "request:ID:11:12: error: unknown object 'c9'"
//   "world"      as below, the plan listing a fact the world replaced (on(c2, ?): source ->
//                target), none when the request says ignore_world
//   "silent"     never answered (a server that ignores the request)
//   "fail-step"  as below, but the step after the branch fails: FAILED with the step's reason
//   "replan"     as below, but the step after the branch fails once: Plan_ revision 2, the
//                status names revision 2 and why, the step runs again and succeeds
//   anything     ACCEPTED, PLANNING, Plan_ revision 1 (move, sense, branch, two ends);
//                plan only: SUCCEEDED; plan and execute: EXECUTING one step per --step-ms with
//                node states, active step, branch taken (with its revision), the steps
//                executed (robot, role, times, outcome) and progress, then SUCCEEDED.
// The sensing step's outcome is false when the goal or problem contains "spill=false", else
// true. A Cancel_ of a running request: CANCELING, then CANCELED one step later. Prints
// "fake-server ready" on stdout once its readers and writers exist. Exits after --lifetime-s
// (default 120) so that a lost test never leaves it running.

#include <chrono>
#include <cstdio>
#include <map>
#include <set>
#include <string>
#include <thread>

#include <fmt/format.h>

#include "idl/dds/typed.h"
#include "idl/dds/waitset.h"
#include "idl/msg/time.h"

using namespace kvp;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

namespace {

msg::PlanNode action(uint32_t step, std::string name, std::vector<std::string> args, msg::Role role,
                     std::vector<msg::PlanEdge> edges) {
  msg::PlanNode n;
  n.step_id = step;
  n.kind = msg::NodeKind::kAction;
  n.action = std::move(name);
  n.arguments = std::move(args);
  n.robot_id = "robot1";
  n.role = role;
  n.edges = std::move(edges);
  return n;
}

msg::PlanNode goal(uint32_t step) {
  msg::PlanNode n;
  n.step_id = step;
  n.kind = msg::NodeKind::kGoal;
  return n;
}

msg::Outcome flag(bool f) { return {msg::OutcomeKind::kBool, f, ""}; }

msg::PlanNode branch(uint32_t step, std::string sensed, std::vector<msg::PlanEdge> edges) {
  msg::PlanNode n;
  n.step_id = step;
  n.kind = msg::NodeKind::kBranch;
  n.sensed = std::move(sensed);
  n.edges = std::move(edges);
  return n;
}

// The scripted plan: 0 move -> 1 sense-spillable -> 2 branch spillable(cup1)
//   {true: 3 pour-carefully -> 4 goal, false: 5 pour -> 6 goal}; step ids 100 + index.
msg::Plan scripted_plan(const std::string& request_id) {
  msg::Plan p;
  p.request_id = request_id;
  p.revision = 1;
  p.status = msg::PlanStatus::kSolved;
  p.planning_time = 0.01;
  p.nodes.push_back(
      action(100, "move", {"robot1", "hall", "kitchen"}, msg::Role::kBase, {{{}, 1}}));
  p.nodes[0].motion.base = {{0.0, {0, 0, 0}}, {1.5, {2.0, 1.0, 0.5}}};
  p.nodes.push_back(
      action(101, "sense-spillable", {"robot1", "cup1"}, msg::Role::kForceSensor, {{{}, 2}}));
  p.nodes[1].sensed = "spillable(cup1)";
  p.nodes.push_back(branch(102, "spillable(cup1)", {{flag(true), 3}, {flag(false), 5}}));
  p.nodes.push_back(
      action(103, "pour-carefully", {"robot1", "cup1", "bowl"}, msg::Role::kArm, {{{}, 4}}));
  p.nodes.push_back(goal(104));
  p.nodes.push_back(action(105, "pour", {"robot1", "cup1", "bowl"}, msg::Role::kArm, {{{}, 6}}));
  p.nodes.push_back(goal(106));
  p.stamp = msg::now();
  return p;
}

struct Run {
  msg::PlanRequest request;
  msg::Plan plan;
  msg::ExecutionStatus status;
  int tick = 0;  // script position
  Clock::time_point next;
  bool branch_true = true;
  bool canceling = false;
  std::string cancel_reason;
  bool done = false;
};

// A step that ran, as kvp-server reports it: started a second ago, just ended.
msg::ExecutedStep executed(const Run& run, uint32_t step, std::string action, msg::Role role,
                           msg::Outcome outcome) {
  msg::ExecutedStep e;
  e.revision = run.status.revision;
  e.step_id = step;
  e.action = std::move(action);
  for (const auto& n : run.plan.nodes) {
    if (n.step_id == step) e.arguments = n.arguments;
  }
  e.robot_id = "robot1";
  e.role = role;
  e.end = msg::now();
  e.start = e.end;
  e.start.sec -= 1;
  e.state = msg::NodeState::kDone;
  e.outcome = outcome;
  return e;
}

void set_node(msg::ExecutionStatus& s, uint32_t step, msg::NodeState state) {
  for (auto& n : s.nodes) {
    if (n.step_id == step) n.state = state;
  }
}

class FakeServer {
 public:
  FakeServer(dds::Participant& p, std::chrono::milliseconds step)
      : requests_(dds::Reader<msg::PlanRequest>::create(p).value()),
        cancels_(dds::Reader<msg::Cancel>::create(p).value()),
        plans_(dds::Writer<msg::Plan>::create(p).value()),
        statuses_(dds::Writer<msg::ExecutionStatus>::create(p).value()),
        waitset_(dds::WaitSet::create(p).value()),
        step_(step) {
    (void)waitset_.attach_reader(requests_.handle(), 1);
    (void)waitset_.attach_reader(cancels_.handle(), 2);
  }

  void loop(Clock::time_point until) {
    while (Clock::now() < until) {
      (void)waitset_.wait(std::chrono::milliseconds(5));
      if (auto samples = requests_.take()) {
        for (auto& s : *samples) {
          if (s.info.valid_data) on_request(s.data);
        }
      }
      if (auto samples = cancels_.take()) {
        for (auto& s : *samples) {
          if (s.info.valid_data) on_cancel(s.data);
        }
      }
      const auto now = Clock::now();
      for (auto& [id, run] : runs_) {
        if (!run.done && now >= run.next) advance(run);
      }
    }
  }

 private:
  // Every request gets its own slot (the instance key), as kvp-server's slot ring would.
  void write_plan(const Run& run) {
    msg::Plan plan = run.plan;
    plan.slot = run.status.slot;
    if (auto ok = plans_.write(plan); !ok) {
      fmt::print(stderr, "fake-server: {}\n", ok.error().message);
    }
  }

  void publish(Run& run, msg::RequestState state, std::string reason = "") {
    run.status.state = state;
    run.status.reason = std::move(reason);
    run.status.stamp = msg::now();
    if (auto ok = statuses_.write(run.status); !ok) {
      fmt::print(stderr, "fake-server: {}\n", ok.error().message);
    }
    if (msg::is_terminal(state)) run.done = true;
  }

  void on_request(const msg::PlanRequest& req) {
    if (runs_.contains(req.request_id) || req.domain == "silent") return;
    Run run;
    run.request = req;
    run.status.slot = next_slot_++;
    run.status.request_id = req.request_id;
    run.status.client_id = req.client_id;
    run.branch_true = req.goal.find("spill=false") == std::string::npos &&
                      req.problem.find("spill=false") == std::string::npos;
    run.next = Clock::now();
    fmt::print(stderr, "fake-server: request {} ({})\n", req.request_id, req.domain);
    runs_.emplace(req.request_id, std::move(run));
  }

  void on_cancel(const msg::Cancel& c) {
    auto it = runs_.find(c.request_id);
    if (it == runs_.end() || it->second.done || it->second.canceling) return;
    Run& run = it->second;
    run.canceling = true;
    run.cancel_reason = c.reason.empty() ? "canceled by " + c.client_id : c.reason;
    publish(run, msg::RequestState::kCanceling, run.cancel_reason);
    run.next = Clock::now() + step_;
  }

  void advance(Run& run) {
    run.next = Clock::now() + step_;
    if (run.canceling) {
      run.status.active_steps.clear();
      publish(run, msg::RequestState::kCanceled, run.cancel_reason);
      return;
    }
    const bool execute = run.request.options.mode == msg::Mode::kPlanAndExecute;
    auto& s = run.status;
    switch (run.tick++) {
      case 0:
        publish(run, msg::RequestState::kAccepted);
        if (run.request.domain == "bad" || run.request.domain == "bad-problem") {
          run.plan.request_id = run.request.request_id;
          run.plan.revision = 1;
          run.plan.status = msg::PlanStatus::kInvalid;
          run.plan.reason = run.request.domain == "bad"
                                ? "unknown domain 'bad'"
                                : fmt::format("request:{}:11:12: error: unknown object 'c9'",
                                              run.request.request_id);
          run.plan.stamp = msg::now();
          write_plan(run);
          s.revision = 1;
          publish(run, msg::RequestState::kFailed, run.plan.reason);
          return;
        }
        publish(run, msg::RequestState::kPlanning);
        return;
      case 1:
        run.plan = scripted_plan(run.request.request_id);
        if (run.request.domain == "world" && !run.request.options.ignore_world) {
          run.plan.world_overrides = {{"on(c2, ?)", "source", "target"}};
        }
        write_plan(run);
        s.revision = 1;
        if (!execute) {
          publish(run, msg::RequestState::kSucceeded);
          return;
        }
        for (const auto& n : run.plan.nodes)
          s.nodes.push_back({n.step_id, msg::NodeState::kPending});
        s.active_steps = {100};
        set_node(s, 100, msg::NodeState::kActive);
        publish(run, msg::RequestState::kExecuting);
        return;
      case 2:
        s.executed.push_back(executed(run, 100, "move", msg::Role::kBase, {}));
        set_node(s, 100, msg::NodeState::kDone);
        set_node(s, 101, msg::NodeState::kActive);
        s.active_steps = {101};
        s.progress = 1.0f / 3.0f;
        publish(run, msg::RequestState::kExecuting);
        return;
      case 3: {
        set_node(s, 101, msg::NodeState::kDone);
        set_node(s, 102, msg::NodeState::kDone);
        s.executed.push_back(
            executed(run, 101, "sense-spillable", msg::Role::kForceSensor, flag(run.branch_true)));
        s.branches.push_back({102, flag(run.branch_true), s.revision});
        const uint32_t next = run.branch_true ? 103 : 105;
        for (uint32_t skipped :
             run.branch_true ? std::set<uint32_t>{105, 106} : std::set<uint32_t>{103, 104}) {
          set_node(s, skipped, msg::NodeState::kSkipped);
        }
        set_node(s, next, msg::NodeState::kActive);
        s.active_steps = {next};
        s.progress = 2.0f / 3.0f;
        publish(run, msg::RequestState::kExecuting);
        return;
      }
      default: {
        const uint32_t last = run.branch_true ? 103 : 105;
        s.active_steps.clear();
        if (run.request.domain == "replan" && run.plan.revision == 1) {
          // The step failed: a new revision continues from it, then succeeds.
          run.plan.revision = 2;
          run.plan.stamp = msg::now();
          write_plan(run);
          s.revision = 2;
          s.active_steps = {last};
          set_node(s, last, msg::NodeState::kActive);
          --run.tick;  // run this step again, under revision 2
          publish(run, msg::RequestState::kExecuting,
                  fmt::format("replanned after step [{}] failed", last));
          return;
        }
        if (run.request.domain == "fail-step") {
          set_node(s, last, msg::NodeState::kFailed);
          publish(run, msg::RequestState::kFailed,
                  fmt::format("step [{}] failed: the cup slipped", last));
          return;
        }
        set_node(s, last, msg::NodeState::kDone);
        set_node(s, last + 1, msg::NodeState::kDone);
        s.progress = 1.0f;
        publish(run, msg::RequestState::kSucceeded);
        return;
      }
    }
  }

  dds::Reader<msg::PlanRequest> requests_;
  dds::Reader<msg::Cancel> cancels_;
  dds::Writer<msg::Plan> plans_;
  dds::Writer<msg::ExecutionStatus> statuses_;
  dds::WaitSet waitset_;
  std::chrono::milliseconds step_;
  std::map<std::string, Run> runs_;
  uint32_t next_slot_ = 0;
};

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    fmt::print(stderr, "usage: {} DOMAIN_ID [--step-ms N] [--lifetime-s N]\n", argv[0]);
    return 2;
  }
  const auto domain = static_cast<uint32_t>(std::stoul(argv[1]));
  auto step = 50ms;
  auto lifetime = 120s;
  std::string config;
  for (int i = 2; i + 1 < argc; i += 2) {
    const std::string opt = argv[i];
    if (opt == "--step-ms") step = std::chrono::milliseconds(std::stol(argv[i + 1]));
    if (opt == "--lifetime-s") lifetime = std::chrono::seconds(std::stol(argv[i + 1]));
    if (opt == "--dds-config") config = argv[i + 1];
  }
  auto p = dds::Participant::create({.domain_id = domain, .config = config});
  if (!p) {
    fmt::print(stderr, "fake-server: {}\n", p.error().message);
    return 2;
  }
  FakeServer server(*p, step);
  fmt::print("fake-server ready\n");
  std::fflush(stdout);
  server.loop(Clock::now() + lifetime);
  return 0;
}
