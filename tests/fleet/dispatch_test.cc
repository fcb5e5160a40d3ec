// Fleet dispatch policy (server/engine/dispatch.h): the cost order, and, over seeded random
// request streams against many robots, that no robot is ever held by two requests and that
// every choice is the cheapest able robot.

#include "server/engine/dispatch.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <random>
#include <set>
#include <string>
#include <tuple>
#include <vector>

namespace kvp::server::dispatch {
namespace {

TEST(DispatchCost, IdleBeforeBusyThenShorterQueueThenDistanceThenId) {
  const Candidate idle_far{.robot_id = "z", .busy = false, .ahead = 0, .distance = 9.0};
  const Candidate busy_near{.robot_id = "a", .busy = true, .ahead = 0, .distance = 0.1};
  const Candidate waiting_near{.robot_id = "a", .busy = false, .ahead = 1, .distance = 0.1};
  EXPECT_LT(cost_of(idle_far), cost_of(busy_near));
  EXPECT_LT(cost_of(idle_far), cost_of(waiting_near));  // free but someone waits: not idle
  const Candidate busy_short{.robot_id = "z", .busy = true, .ahead = 0};
  const Candidate busy_long{.robot_id = "a", .busy = true, .ahead = 3, .distance = 0.0};
  EXPECT_LT(cost_of(busy_short), cost_of(busy_long));
  const Candidate near{.robot_id = "z", .distance = 1.0};
  const Candidate far{.robot_id = "a", .distance = 2.0};
  const Candidate unknown{.robot_id = "a"};
  EXPECT_LT(cost_of(near), cost_of(far));
  EXPECT_LT(cost_of(far), cost_of(unknown));  // a known distance before an unknown one
  EXPECT_LT(cost_of(Candidate{.robot_id = "a"}), cost_of(Candidate{.robot_id = "b"}));
}

TEST(DispatchChoose, SkipsUnableRobotsAndReturnsNothingWithoutAny) {
  std::vector<Candidate> c = {{.robot_id = "a", .able = false}, {.robot_id = "b", .busy = true}};
  EXPECT_EQ(choose(c, std::nullopt), 1u);
  c[1].able = false;
  EXPECT_EQ(choose(c, std::nullopt), std::nullopt);
  EXPECT_EQ(choose({}, std::nullopt), std::nullopt);
}

TEST(DispatchChoose, StaysInItsQueueUnlessAnotherIsStrictlyCheaper) {
  // Waiting on "b" with one ahead; "a" has the same queue: stay (no moving between equals).
  std::vector<Candidate> c = {{.robot_id = "a", .busy = true, .ahead = 0},
                              {.robot_id = "b", .busy = true, .ahead = 0}};
  EXPECT_EQ(choose(c, 1u), 1u);
  EXPECT_EQ(choose(c, std::nullopt), 0u);  // a newcomer takes the lower id
  c[0].busy = false;                       // "a" became idle: move
  EXPECT_EQ(choose(c, 1u), 0u);
}

TEST(DispatchDistance, NearestObjectInThePlane) {
  const std::vector<std::pair<double, double>> objects = {{3, 4}, {1, 0}};
  EXPECT_DOUBLE_EQ(*nearest_distance(0, 0, objects), 1.0);
  EXPECT_EQ(nearest_distance(0, 0, {}), std::nullopt);
}

TEST(RobotQueues, FirstComeFirstServedAndMoving) {
  RobotQueues<std::string> q;
  EXPECT_EQ(q.enqueue("r1", "a"), 1u);
  EXPECT_EQ(q.enqueue("r1", "b"), 2u);
  EXPECT_EQ(q.enqueue("r1", "a"), 1u);  // again: keeps its place
  EXPECT_EQ(q.ahead_of("r1", "b"), 1u);
  EXPECT_EQ(q.ahead_of("r1", "c"), 2u);  // a newcomer would join behind both
  EXPECT_EQ(q.enqueue("r2", "a"), 1u);   // moves
  EXPECT_EQ(q.position("b"), 1u);
  EXPECT_EQ(q.robot_of("a"), "r2");
  q.retain([](const std::string& k) { return k != "b"; });
  EXPECT_EQ(q.waiting("r1"), 0u);
  EXPECT_EQ(q.total(), 1u);
  q.remove("a");
  q.remove("a");
  EXPECT_EQ(q.total(), 0u);
}

// A model of the engine's use (start_execution): requests arrive, each tick every waiting
// request re-chooses by cost and takes its robot when it is free and first in line; running
// requests end at random; robots lose and regain their agents at random.
struct Simulation {
  explicit Simulation(uint32_t seed, int robots) : rng(seed) {
    for (int i = 0; i < robots; ++i) names.push_back("robot" + std::to_string(i));
    for (const auto& n : names) able[n] = true;
  }

  std::vector<Candidate> candidates_for(int request) const {
    std::vector<Candidate> out;
    for (const auto& n : names) {
      auto h = holder.find(n);
      out.push_back({.robot_id = n,
                     .able = able.at(n),
                     .busy = h != holder.end() && h->second != request,
                     .ahead = queues.ahead_of(n, request)});
    }
    return out;
  }

  // One request's turn: the same steps as Engine::start_execution.
  void step(int request) {
    auto c = candidates_for(request);
    std::optional<size_t> current;
    if (auto r = queues.robot_of(request)) {
      current = static_cast<size_t>(std::find(names.begin(), names.end(), *r) - names.begin());
    }
    auto best = choose(c, current);
    if (!best) {
      queues.remove(request);
      return;
    }
    // The cost order holds: no able candidate is strictly cheaper than the choice (by the
    // robot id too for a newcomer; a waiting request keeps its robot between equals).
    const auto rank = [](const Cost& k) {
      return std::tuple(k.not_idle, k.queue, k.no_distance, k.distance);
    };
    for (const auto& other : c) {
      if (!other.able) continue;
      if (current) {
        ASSERT_FALSE(rank(cost_of(other)) < rank(cost_of(c[*best])))
            << other.robot_id << " is cheaper than " << c[*best].robot_id;
      } else {
        ASSERT_FALSE(cost_of(other) < cost_of(c[*best]))
            << other.robot_id << " is cheaper than " << c[*best].robot_id;
      }
    }
    ASSERT_TRUE(c[*best].able);
    if (free_now(c[*best])) {
      ASSERT_FALSE(holder.contains(c[*best].robot_id)) << "robot held twice";
      queues.remove(request);
      holder[c[*best].robot_id] = request;
      running[request] = c[*best].robot_id;
      waiting.erase(request);
    } else {
      queues.enqueue(c[*best].robot_id, request);
    }
  }

  void check_invariants() const {
    std::set<int> holders;
    for (const auto& [robot, request] : holder) {
      EXPECT_TRUE(holders.insert(request).second) << "request " << request << " holds two";
      EXPECT_EQ(running.at(request), robot);
      EXPECT_FALSE(queues.robot_of(request)) << "a running request still queued";
    }
    EXPECT_EQ(holder.size(), running.size());
    // Every queued request waits for a robot that is held or has someone waiting ahead.
    for (int w : waiting) {
      if (auto r = queues.robot_of(w)) {
        const bool held = holder.contains(*r);
        EXPECT_TRUE(held || *queues.position(w) > 1) << "request " << w << " waits for free " << *r;
      }
    }
  }

  std::mt19937 rng;
  std::vector<std::string> names;
  std::map<std::string, bool> able;
  std::map<std::string, int> holder;  // robot -> request
  std::map<int, std::string> running;
  std::set<int> waiting;
  RobotQueues<int> queues;
  int next_request = 0;
  int finished = 0;
};

TEST(DispatchRandom, ManyRequestsOverManyRobotsNeverDoubleBookAndKeepTheCostOrder) {
  for (uint32_t seed = 1; seed <= 12; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    std::mt19937 pick(seed * 7919);
    const int robots = std::uniform_int_distribution<int>(1, 60)(pick);
    Simulation sim(seed, robots);
    for (int tick = 0; tick < 250; ++tick) {
      const int arrivals = std::uniform_int_distribution<int>(0, 4)(sim.rng);
      for (int i = 0; i < arrivals; ++i) sim.waiting.insert(sim.next_request++);
      // Running requests end; robots come and go.
      std::vector<int> done;
      for (const auto& [request, robot] : sim.running) {
        if (std::bernoulli_distribution(0.2)(sim.rng)) done.push_back(request);
      }
      for (int request : done) {
        sim.holder.erase(sim.running[request]);
        sim.running.erase(request);
        sim.finished += 1;
      }
      for (const auto& n : sim.names) {
        if (std::bernoulli_distribution(0.02)(sim.rng)) sim.able[n] = !sim.able[n];
      }
      // A held robot whose agents went away frees (the engine replans elsewhere).
      for (auto it = sim.holder.begin(); it != sim.holder.end();) {
        if (!sim.able[it->first]) {
          sim.waiting.insert(it->second);
          sim.running.erase(it->second);
          it = sim.holder.erase(it);
        } else {
          ++it;
        }
      }
      std::vector<int> turn(sim.waiting.begin(), sim.waiting.end());
      std::shuffle(turn.begin(), turn.end(), sim.rng);
      for (int request : turn) {
        sim.step(request);
        if (::testing::Test::HasFatalFailure()) return;
      }
      sim.check_invariants();
    }
    EXPECT_GT(sim.finished, 20) << "the stream must actually be served";
  }
}

TEST(DispatchRandom, IdleRobotsAreUsedBeforeAnyQueueForms) {
  // N requests arriving at once over N able idle robots: each gets its own robot.
  for (uint32_t seed = 1; seed <= 10; ++seed) {
    std::mt19937 rng(seed);
    const int n = std::uniform_int_distribution<int>(1, 80)(rng);
    Simulation sim(seed, n);
    std::vector<int> order(n);
    for (int i = 0; i < n; ++i) order[i] = i;
    std::shuffle(order.begin(), order.end(), rng);
    for (int r : order) {
      sim.waiting.insert(r);
      sim.step(r);
    }
    EXPECT_EQ(sim.running.size(), static_cast<size_t>(n)) << "seed " << seed;
    EXPECT_EQ(sim.queues.total(), 0u);
  }
}

TEST(DispatchRandom, QueuesStayBalanced) {
  // More requests than robots, nothing ends: queue lengths differ by at most one.
  for (uint32_t seed = 1; seed <= 10; ++seed) {
    std::mt19937 rng(seed);
    const int robots = std::uniform_int_distribution<int>(1, 50)(rng);
    const int requests = robots * std::uniform_int_distribution<int>(2, 10)(rng);
    Simulation sim(seed, robots);
    for (int r = 0; r < requests; ++r) {
      sim.waiting.insert(r);
      sim.step(r);
    }
    size_t lo = SIZE_MAX, hi = 0;
    for (const auto& n : sim.names) {
      lo = std::min(lo, sim.queues.waiting(n));
      hi = std::max(hi, sim.queues.waiting(n));
    }
    EXPECT_LE(hi - lo, 1u) << "seed " << seed;
    EXPECT_EQ(sim.running.size(), static_cast<size_t>(robots));
  }
}

}  // namespace
}  // namespace kvp::server::dispatch
