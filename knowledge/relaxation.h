#pragma once
/// @file
/// The knowledge-level delete relaxation of a Task, and the FF heuristic over it.
///
/// Relaxed facts are knowledge facts: "p known true" KT(p), "p known false" KF(p), "p in Kw"
/// KW(p), "t known to be v" VAL(t, v), "t in Kv" KV(t), plus derived facts for the queries
/// Kw(p) (KT or KF or KW) and Kv(t) (some VAL or KV), and one fact per forallK instance (true in
/// a state where its antecedent does not hold, else derived from its consequent). Each ground
/// action is a relaxed operator (conditional effects are operators of their own); a branch on
/// p is an operator KW(p) → KT(p), KF(p) of cost 1. Negative queries (!K, !Kw, !Kv) and externs
/// are treated as satisfiable, deletions are ignored.

#include <cstdint>
#include <limits>
#include <vector>

#include "knowledge/state.h"
#include "knowledge/task.h"

namespace kvp::knowledge {

struct TieRanks;

class RelaxedTask {
 public:
  static constexpr int kIgnored = -1;     ///< query not represented (always satisfiable)
  static constexpr int kImpossible = -2;  ///< query never satisfiable

  explicit RelaxedTask(const Task& task);

  struct Op {
    std::vector<int> pre;
    std::vector<int> add;
    int cost = 1;
    ActionId action = -1;  ///< -1 for axioms and branches
    AtomId branch = -1;    ///< the branch atom for branch operators
  };

  int num_facts() const { return num_facts_; }
  const std::vector<Op>& ops() const { return ops_; }
  const std::vector<std::vector<int>>& pre_of() const { return pre_of_; }
  const std::vector<std::vector<int>>& achievers() const { return achievers_; }
  /// Fact of a query, kIgnored or kImpossible.
  int fact(const Condition& c) const;
  /// Facts of the task's goal (goal foralls included), one per goal condition (kIgnored
  /// entries kept so indices match Task::goal()).
  const std::vector<int>& goal_facts() const { return goal_facts_; }
  const std::vector<int>& goal_forall_facts() const { return goal_forall_facts_; }
  /// Marks the facts true in `s` (before axioms).
  void initial_facts(const KnowledgeState& s, std::vector<int>& out) const;
  const Task& task() const { return task_; }
  /// The VAL(t, v) facts of term t: (value, fact).
  const std::vector<std::pair<ObjectId, int>>& values_of(TermId t) const { return val_[t]; }

 private:
  int val_fact(TermId t, ObjectId v, bool create);
  int new_fact() { return num_facts_++; }
  int add_implication(const Implication& imp);

  const Task& task_;
  int num_facts_ = 0;
  std::vector<std::vector<std::pair<ObjectId, int>>> val_;  // per term
  std::vector<int> kv_;                                     // per term
  std::vector<int> dw_;                                     // per atom, -1 none
  std::vector<int> dv_;                                     // per term, -1 none
  struct Imp {
    const Implication* imp;
    int fact;
  };
  std::vector<Imp> imps_;
  std::vector<Op> ops_;
  std::vector<std::vector<int>> pre_of_;
  std::vector<std::vector<int>> achievers_;
  std::vector<int> goal_facts_;
  std::vector<int> goal_forall_facts_;
};

/// FF heuristic (relaxed plan from h_add best supporters). Not thread safe (scratch buffers).
class FFHeuristic {
 public:
  static constexpr int kInfinity = std::numeric_limits<int>::max();
  explicit FFHeuristic(const RelaxedTask& relaxed);

  struct Helpful {
    std::vector<ActionId> actions;
    std::vector<AtomId> branches;
  };
  /// Relaxed plan length to reach all `goal` facts from `s` (kInfinity if unreachable in the
  /// relaxation); fills `helpful` (relaxed-plan operators applicable in s) if not null.
  int evaluate(const KnowledgeState& s, const std::vector<int>& goal, Helpful* helpful);
  long evaluations() const { return evaluations_; }
  /// Break h_add ties by these fact and operator ranks, and order helpful actions by action
  /// rank, instead of by id (knowledge/tie_ranks.h). Without it: ids.
  void use_ranks(const TieRanks& ranks);
  /// Atoms (per atom, 1: marked) whose knowledge, once a state has it, is never lost nor
  /// reversed. From a state that knows a marked atom, the fact of its other value is then
  /// unreachable, where the relaxation alone would reach it (observing the atom again, then a
  /// branch to the other outcome). Default: none marked (the plain relaxation).
  void set_monotone_atoms(std::vector<char> atoms);
  /// Atoms (per atom, 1: marked) whose knowledge no step loses (no effect deletes their Kf):
  /// once a state knows one it stays known, so a branch on it is never needed, and from a
  /// state that knows a marked atom its branch operator is left out. Without it the relaxation
  /// observes a known atom again and reaches its other value for one branch (cloghuge: "sense
  /// package p1 at l12", its goal place in another city, as the cheapest way to the goal).
  /// Default: none marked.
  void set_unforgotten_atoms(std::vector<char> atoms);

 private:
  const RelaxedTask& r_;
  // The operators in flat arrays (CSR), so one evaluation walks contiguous memory: at 200
  // objects (3200 actions) an evaluation touches every reachable operator, and pointer chasing
  // through RelaxedTask::Op vectors was most of its time.
  std::vector<int> pre_count_, op_base_cost_;
  std::vector<int> add_begin_, add_flat_;        // op o adds add_flat_[add_begin_[o] ..]
  std::vector<int> pre_of_begin_, pre_of_flat_;  // fact f is a precondition of ..
  std::vector<int> no_pre_ops_;                  // operators without preconditions
  std::vector<int> cost_, supporter_, unsat_, op_cost_, init_;
  std::vector<int> action_mark_, op_mark_, fact_mark_, goal_mark_;
  // The open facts, popped by (cost, key). Costs never fall below the one being popped (an
  // operator's cost includes its preconditions'), so costs below kBuckets go to one bucket of
  // keys per cost (Dial's queue), each sorted once when its turn comes; keys pushed into the
  // bucket being popped (by cost-0 axioms) go to the heap same_. Larger costs, rare with unit
  // costs, go to heap_. The pop order is exactly that of the one pair heap this replaces (perf
  // on wumpus15: its sift-down was over a third of evaluate()).
  static constexpr int kBuckets = 1024;
  std::vector<std::vector<int>> bucket_;   // per cost < kBuckets: keys
  std::vector<int> same_;                  // keys pushed into the bucket being popped, a heap
  std::vector<std::pair<int, int>> heap_;  // (cost, key) for costs >= kBuckets, a min-heap
  bool buckets_ok_ = true;  // false with a negative action cost: then heap_ alone, as before
  std::vector<int> key_, fact_of_key_;  // tie-break key per fact (identity or rank)
  std::vector<int> action_rank_;        // empty: helpful actions in id order
  std::vector<char> monotone_;          // set_monotone_atoms; empty: none
  std::vector<char> unforgotten_;       // set_unforgotten_atoms; empty: none
  std::vector<AtomId> op_branch_;       // per operator: its branch atom, -1 for the others
  std::vector<int> blocked_;            // == block_stamp_: unreachable in this evaluation
  int block_stamp_ = 0;
  int stamp_ = 0;
  long evaluations_ = 0;
};

}  // namespace kvp::knowledge
