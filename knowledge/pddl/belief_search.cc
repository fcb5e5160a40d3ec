// Explicit belief-state AND-OR search (belief_search.h): worlds interned as ids, beliefs as
// sorted id vectors, successor worlds cached per (world, action).
#include "knowledge/pddl/belief_search.h"

#include <fmt/format.h>

#include <algorithm>
#include <cstdint>
#include <optional>
#include <queue>
#include <tuple>
#include <unordered_map>
#include <unordered_set>
#include <utility>
#include <vector>

#include "knowledge/pddl/initial_states.h"

namespace kvp::pddl {
namespace {

using Belief = std::vector<int>;  // sorted, unique world ids

struct BeliefHash {
  std::size_t operator()(const Belief& b) const {
    uint64_t h = 1469598103934665603ull;
    for (int w : b) {
      h ^= static_cast<uint64_t>(w) + 0x9e3779b97f4a7c15ull;
      h *= 1099511628211ull;
    }
    return static_cast<std::size_t>(h);
  }
};

// One edge of the determinized search: an action and, for a splitting sensing action, the
// outcome followed (-1: the action does not split this belief).
struct Move {
  int action = -1;
  int outcome = -1;
};

class Search {
 public:
  Search(const GroundTask& task, const BeliefSearchOptions& opt) : task_(task), opt_(opt) {}

  BeliefSearchResult run() {
    BeliefSearchResult r;
    InitialStates init(task_);
    Belief b0;
    r.initial_states = init.enumerate(opt_.max_initial_states + 1,
                                      [&](const State& s) {
                                        b0.push_back(intern(s));
                                        return true;
                                      })
                           .visited;
    if (r.initial_states > opt_.max_initial_states) {
      r.status = BeliefStatus::kTooLarge;
      r.summary = fmt::format("exact belief-state search not run: more than {} initial states",
                              opt_.max_initial_states);
      return r;
    }
    std::sort(b0.begin(), b0.end());
    b0.erase(std::unique(b0.begin(), b0.end()), b0.end());
    goal_node_ = plan_.add_goal();
    std::optional<int> root = b0.empty() ? std::optional<int>(goal_node_) : solve(b0, 0);
    r.expanded = expanded_;
    r.generated = generated_;
    r.worlds = worlds_.size();
    if (root) {
      plan_.root = *root;
      r.plan = std::move(plan_);
      r.status = BeliefStatus::kSolved;
    } else if (limit_) {
      r.status = BeliefStatus::kLimit;
    } else if (incomplete_) {
      r.status = BeliefStatus::kIncomplete;
    } else {
      r.status = BeliefStatus::kUnsolvable;
    }
    static constexpr const char* kWhat[] = {"plan found",
                                            "no plan exists (every search exhaustive)",
                                            "no plan found (a cycle or the nesting bound "
                                            "cut the search)",
                                            "stopped", "not run"};
    r.summary = fmt::format(
        "exact belief-state search over {} initial states: {}{} ({} expanded, {} worlds)",
        r.initial_states, kWhat[static_cast<int>(r.status)], limit_ ? ": " + limit_reason_ : "",
        expanded_, worlds_.size());
    return r;
  }

 private:
  int intern(const State& s) {
    auto [it, fresh] = world_id_.try_emplace(s, static_cast<int>(worlds_.size()));
    if (fresh) {
      worlds_.push_back(s);
      succ_.emplace_back(task_.actions.size(), kUnset);
      bytes_ += s.size() / 8 + task_.actions.size() * sizeof(int) + 96;
    }
    return it->second;
  }

  static constexpr int kUnset = -2, kInapplicable = -1;

  // The world after `a` in world `w`, or kInapplicable. Conditions see the world before the
  // action; deletes, then adds (the validator's order).
  int successor(int w, int a) {
    int& c = succ_[static_cast<std::size_t>(w)][static_cast<std::size_t>(a)];
    if (c != kUnset) return c;
    const GroundAction& act = task_.actions[static_cast<std::size_t>(a)];
    const State& s = worlds_[static_cast<std::size_t>(w)];
    if (!act.precondition.holds(s)) return c = kInapplicable;
    State n = s;
    for (const GroundEffect& e : act.effects)
      if (e.condition.holds(s))
        for (int d : e.del) n[static_cast<std::size_t>(d)] = false;
    for (const GroundEffect& e : act.effects)
      if (e.condition.holds(s))
        for (int d : e.add) n[static_cast<std::size_t>(d)] = true;
    const int id = intern(n);  // may reallocate succ_: look the slot up again
    succ_[static_cast<std::size_t>(w)][static_cast<std::size_t>(a)] = id;
    return id;
  }

  bool goal(const Belief& b) const {
    for (int w : b)
      if (!task_.goal.holds(worlds_[static_cast<std::size_t>(w)])) return false;
    return true;
  }

  // Unsatisfied goal literals summed over the worlds (0 exactly at the goal for conjunctive
  // goals; other goals count 1 per world that misses them).
  int heuristic(const Belief& b) const {
    int h = 0;
    for (int w : b) {
      const State& s = worlds_[static_cast<std::size_t>(w)];
      if (task_.goal.holds(s)) continue;
      if (task_.goal.kind == GroundFormula::Kind::kAnd) {
        for (const GroundFormula& c : task_.goal.children) h += c.holds(s) ? 0 : 1;
      } else {
        h += 1;
      }
    }
    return h;
  }

  bool stop() {
    if (limit_) return true;
    if (opt_.cancel && opt_.cancel->load(std::memory_order_relaxed)) {
      limit_ = true;
      limit_reason_ = "cancelled";
    } else if (bytes_ > opt_.max_bytes) {
      limit_ = true;
      limit_reason_ = fmt::format("memory bound of {} MB reached", opt_.max_bytes >> 20);
    }
    return limit_;
  }

  // The successors of `b`: f(move, belief after it, the other outcome's belief or null).
  template <typename F>
  void successors(const Belief& b, F&& f) {
    for (int a = 0; a < static_cast<int>(task_.actions.size()); ++a) {
      // One expansion of a large belief can take long: the caller's stop() sees the flag.
      if (opt_.cancel && opt_.cancel->load(std::memory_order_relaxed)) return;
      Belief n;
      n.reserve(b.size());
      bool ok = true;
      for (int w : b) {
        const int s = successor(w, a);
        if (s < 0) {
          ok = false;
          break;
        }
        n.push_back(s);
      }
      if (!ok) continue;
      std::sort(n.begin(), n.end());
      n.erase(std::unique(n.begin(), n.end()), n.end());
      const auto& observe = task_.actions[static_cast<std::size_t>(a)].observe;
      if (observe) {
        Belief t, fl;
        for (int w : n) (worlds_[static_cast<std::size_t>(w)][*observe] ? t : fl).push_back(w);
        if (!t.empty() && !fl.empty()) {
          f(Move{a, 1}, t, &fl);
          f(Move{a, 0}, fl, &t);
          continue;
        }
      }
      if (n != b) f(Move{a, -1}, n, nullptr);
    }
  }

  struct Node {
    Belief belief;
    int parent;
    Move move;
  };

  // Best-first search from `start` to a goal belief or a solved one, avoiding dead and banned
  // beliefs and splits whose other outcome is dead or banned. Empty with `exhausted` when
  // the reachable space was searched.
  std::optional<std::vector<Node>> path(const Belief& start,
                                        const std::unordered_set<Belief, BeliefHash>& banned,
                                        bool& exhausted, int& end_node) {
    exhausted = false;
    auto blocked = [&](const Belief& x) { return dead_.count(x) || banned.count(x); };
    std::vector<Node> nodes{{start, -1, {}}};
    std::unordered_set<Belief, BeliefHash> closed{start};
    // The beliefs held by this search count towards max_bytes until it returns.
    std::size_t held = 0, counted = 0;
    struct Release {
      std::size_t& total;
      std::size_t& counted;
      ~Release() { total -= counted; }
    } release{bytes_, counted};
    using Key = std::tuple<int, int>;  // (h, id): FIFO among equal h
    std::priority_queue<Key, std::vector<Key>, std::greater<>> open;
    open.push({heuristic(start), 0});
    while (!open.empty()) {
      bytes_ += held - counted;
      counted = held;
      if (stop()) return std::nullopt;
      const int id = std::get<1>(open.top());
      open.pop();
      ++expanded_;
      const Belief cur = nodes[static_cast<std::size_t>(id)].belief;
      std::optional<int> found;
      successors(cur, [&](const Move& m, const Belief& n, const Belief* other) {
        if (found || closed.count(n) || blocked(n) || (other && blocked(*other))) return;
        ++generated_;
        closed.insert(n);
        nodes.push_back({n, id, m});
        held += 2 * (n.size() * sizeof(int) + 64);  // in `nodes` and in `closed`
        const int idx = static_cast<int>(nodes.size()) - 1;
        if (goal(n) || solved_.count(n)) {
          found = idx;
          return;
        }
        open.push({heuristic(n), idx});
      });
      if (found) {
        end_node = *found;
        return nodes;
      }
    }
    // An expansion cut short by the cancel flag is not an exhausted search.
    if (stop()) return std::nullopt;
    exhausted = true;
    return std::nullopt;
  }

  // A plan node solving `b`, or nullopt (then `b` is dead, or incomplete_/limit_ is set).
  std::optional<int> solve(const Belief& b, int depth) {
    if (goal(b)) return goal_node_;
    if (auto it = solved_.find(b); it != solved_.end()) return it->second;
    if (dead_.count(b)) return std::nullopt;
    if (depth > opt_.max_nesting || on_stack_.count(b)) {
      incomplete_ = true;
      return std::nullopt;
    }
    on_stack_.insert(b);
    std::unordered_set<Belief, BeliefHash> banned;  // outcomes that failed without a proof
    bool proven = true;
    std::optional<int> result;
    while (true) {
      bool exhausted = false;
      int end = -1;
      auto nodes = path(b, banned, exhausted, end);
      if (!nodes) {
        if (!limit_ && exhausted) {
          if (proven) {
            dead_.insert(b);
          } else {
            incomplete_ = true;
          }
        }
        break;
      }
      // Back to front: the end is the goal or a solved belief.
      const Node& last = (*nodes)[static_cast<std::size_t>(end)];
      int node = goal(last.belief) ? goal_node_ : solved_.at(last.belief);
      bool failed = false;
      for (int i = end; (*nodes)[static_cast<std::size_t>(i)].parent >= 0;) {
        const Node& n = (*nodes)[static_cast<std::size_t>(i)];
        const int parent = n.parent;
        const Belief& before = (*nodes)[static_cast<std::size_t>(parent)].belief;
        const GroundAction& act = task_.actions[static_cast<std::size_t>(n.move.action)];
        if (n.move.outcome < 0) {
          node = plan_.add_action(act.name, act.args, node);
        } else {
          Belief other;
          for (int w : before) {
            const int s = successor(w, n.move.action);
            if (worlds_[static_cast<std::size_t>(s)][*act.observe] != (n.move.outcome == 1))
              other.push_back(s);
          }
          std::sort(other.begin(), other.end());
          other.erase(std::unique(other.begin(), other.end()), other.end());
          auto o = solve(other, depth + 1);
          if (!o) {
            if (limit_) {
              on_stack_.erase(b);
              return std::nullopt;
            }
            if (!dead_.count(other)) {
              proven = false;
              banned.insert(other);
            }
            failed = true;
            break;
          }
          const auto& parts = task_.atoms[static_cast<std::size_t>(*act.observe)];
          const int obs = n.move.outcome == 1
                              ? plan_.add_observe(parts.predicate, parts.args, node, *o)
                              : plan_.add_observe(parts.predicate, parts.args, *o, node);
          node = plan_.add_action(act.name, act.args, obs);
        }
        solved_.emplace(before, node);
        i = parent;
      }
      if (!failed) {
        result = node;
        break;
      }
    }
    on_stack_.erase(b);
    return result;
  }

  const GroundTask& task_;
  const BeliefSearchOptions& opt_;
  std::vector<State> worlds_;
  std::unordered_map<State, int> world_id_;
  std::vector<std::vector<int>> succ_;
  std::unordered_map<Belief, int, BeliefHash> solved_;
  std::unordered_set<Belief, BeliefHash> dead_, on_stack_;
  PlanTree plan_;
  int goal_node_ = -1;
  bool limit_ = false, incomplete_ = false;
  std::string limit_reason_;
  long expanded_ = 0, generated_ = 0;
  std::size_t bytes_ = 0;  // estimate, see BeliefSearchOptions::max_bytes
};

}  // namespace

BeliefSearchResult belief_search(const GroundTask& task, const BeliefSearchOptions& options) {
  return Search(task, options).run();
}

}  // namespace kvp::pddl
