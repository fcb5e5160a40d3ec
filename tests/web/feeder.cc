// kvp_web_feeder: a load generator for kvp-web's benchmarks (tests/bench/README.md, "web"),
// standing in for a server's plan and status writers; no part of the product. It writes
// seeded random plans (plan_gen.h) and statuses that walk through them, as the active server
// would (exclusive ownership, transient-local).
//
//   kvp_web_feeder --domain 46 --big 2000 [--long 1]   one request "bench-2000": a 2000-step
//                                                      plan (--long: a chain with a branch every
//                                                      10 steps, plan_gen.h long_plan), half its
//                                                      path executed, then holds it
//   kvp_web_feeder --domain 46 --churn 600 --rate 4     600 s of requests: 4 started per second,
//                                                      8 at once at most, 20..400 steps each,
//                                                      a status per executed step
// Prints "feeder: ready" once its writers match a reader, "feeder: done N requests" at the end.
#include <signal.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <random>
#include <string>
#include <thread>

#include "idl/dds/typed.h"
#include "idl/msg/time.h"
#include "plan_gen.h"

using namespace kvp;
using namespace std::chrono_literals;

namespace {

std::atomic<bool> stop{false};

struct Live {
  msg::Plan plan;
  msg::ExecutionStatus status;
  size_t next = 0;  // index into plan.nodes along the first edges
};

msg::ExecutedStep executed(const msg::PlanNode& n, uint32_t rev, msg::NodeState st) {
  msg::ExecutedStep e;
  e.revision = rev;
  e.step_id = n.step_id;
  e.action = n.action;
  e.arguments = n.arguments;
  e.robot_id = n.robot_id;
  e.role = n.role;
  e.start = msg::now();
  if (st == msg::NodeState::kDone) e.end = msg::now();
  e.state = st;
  if (!n.sensed.empty()) {
    e.sensed = n.sensed;
    e.outcome = {.kind = msg::OutcomeKind::kBool, .flag = true};
  }
  return e;
}

// Advances `l` by one node along the first edges; false at the goal.
bool advance(Live& l) {
  auto& nodes = l.plan.nodes;
  const auto& n = nodes[l.next];
  auto& s = l.status;
  if (!s.executed.empty()) {
    s.executed.back().state = msg::NodeState::kDone;
    s.executed.back().end = msg::now();
  }
  s.nodes.push_back({n.step_id, msg::NodeState::kDone});
  if (n.kind == msg::NodeKind::kBranch) {
    s.branches.push_back(
        {.step_id = n.step_id, .outcome = n.edges[0].outcome, .revision = l.plan.revision});
  } else if (n.kind == msg::NodeKind::kAction) {
    s.executed.push_back(executed(n, l.plan.revision, msg::NodeState::kActive));
  }
  s.active_steps = {n.step_id};
  if (n.edges.empty()) return false;
  l.next = n.edges[0].child;
  s.progress = static_cast<float>(s.nodes.size()) / static_cast<float>(nodes.size());
  s.stamp = msg::now();
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  uint32_t domain = 46;
  size_t big = 0;
  double churn = 0, rate = 4;
  bool long_shape = false;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--domain") domain = static_cast<uint32_t>(std::atoi(argv[i + 1]));
    if (a == "--big") big = static_cast<size_t>(std::atol(argv[i + 1]));
    if (a == "--churn") churn = std::atof(argv[i + 1]);
    if (a == "--rate") rate = std::atof(argv[i + 1]);
    if (a == "--long") long_shape = std::atoi(argv[i + 1]) != 0;
  }
  signal(SIGTERM, [](int) { stop = true; });
  signal(SIGINT, [](int) { stop = true; });
  auto p = dds::Participant::create({.domain_id = domain});
  if (!p) return std::fprintf(stderr, "feeder: %s\n", p.error().message.c_str()), 1;
  auto strong = [](auto q) {
    q.ownership_strength = 1;
    return q;
  };
  auto plans = dds::Writer<msg::Plan>::create(*p, strong(msg::Topic<msg::Plan>::qos())).value();
  auto statuses =
      dds::Writer<msg::ExecutionStatus>::create(*p, strong(msg::Topic<msg::ExecutionStatus>::qos()))
          .value();
  if (!statuses.wait_for_readers(1, 60s)) return std::fprintf(stderr, "feeder: no reader\n"), 1;
  std::printf("feeder: ready\n");
  std::fflush(stdout);
  std::mt19937 rng(46);
  if (big > 0) {
    Live l{long_shape ? test::web::long_plan(rng, "bench-2000", 1, big)
                      : test::web::random_plan(rng, "bench-2000", 1, big),
           {},
           0};
    l.plan.slot = 0;
    l.status = test::web::status_of("bench-2000", 0, msg::RequestState::kExecuting, 0);
    l.status.robot_id = "r1";
    (void)plans.write(l.plan);
    // Half the plan's path executed: a long step log and many highlights.
    for (size_t i = 0; i < big / 2 && advance(l);) i = l.status.nodes.size();
    (void)statuses.write(l.status);
    std::printf("feeder: big plan of %zu nodes, %zu steps executed\n", l.plan.nodes.size(),
                l.status.executed.size());
    std::fflush(stdout);
    while (!stop) std::this_thread::sleep_for(100ms);
    return 0;
  }
  // Churn: slots 1..8, a new request every 1/rate s while a slot is free; each live request
  // advances one node per 50 ms tick.
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(churn);
  std::deque<Live> live;
  size_t started = 0;
  double credit = 0;
  std::uniform_int_distribution<size_t> size(20, 400);
  while (!stop && std::chrono::steady_clock::now() < end) {
    credit += rate * 0.05;
    while (credit >= 1 && live.size() < 8) {
      credit -= 1;
      const std::string id = "churn/" + std::to_string(started++);
      Live l{test::web::random_plan(rng, id, 1, size(rng)), {}, 0};
      // Slots reused as a server reuses them (its slot ring): Cyclone keeps memory per key
      // a writer ever wrote (idl/README.md, "Keys"), which is not kvp-web's to measure.
      l.plan.slot = static_cast<uint32_t>(1 + started % 128);
      l.status = test::web::status_of(id, l.plan.slot, msg::RequestState::kExecuting, 0);
      l.status.stamp = msg::now();
      (void)plans.write(l.plan);
      live.push_back(std::move(l));
    }
    credit = std::min(credit, 1.0);
    for (auto it = live.begin(); it != live.end();) {
      if (!advance(*it)) {
        it->status.state = msg::RequestState::kSucceeded;
        it->status.active_steps.clear();
        it->status.stamp = msg::now();
        (void)statuses.write(it->status);
        it = live.erase(it);
      } else {
        (void)statuses.write(it->status);
        ++it;
      }
    }
    std::this_thread::sleep_for(50ms);
  }
  std::printf("feeder: done %zu requests\n", started);
  return 0;
}
