#pragma once
/// @file
/// Internal to plan(): the Planner class and its search types, shared by the planner*.cc files
/// (planner.cc: entry point, setup and limits; planner_reuse.cc: plan nodes and their reuse
/// conditions; planner_search.cc: successors and the linear searches; planner_and_or.cc: the
/// AND-OR solve over branches, action elimination and tree compaction). Not a public header.

#include <array>
#include <chrono>
#include <cstdint>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "knowledge/planner.h"
#include "knowledge/relaxation.h"
#include "knowledge/semantics.h"
#include "knowledge/tie_ranks.h"

namespace kvp::knowledge::planner_internal {

using Clock = std::chrono::steady_clock;

// One edge of a determinized search: an action, or one outcome of a branch.
struct Move {
  ActionId action = -1;
  AtomId atom = -1;
  bool outcome = false;
  int tier = 0;
};

struct Path {
  std::vector<Move> moves;
  KnowledgeState end;
  int reuse = -1;  // plan node the path continues into, -1: it reaches its goal
};

using Conds = std::vector<Condition>;

// A plateau-escaping macro: action schemas whose arguments are variables (distinct variables
// stand for distinct objects), learnt from a hill-climbing segment (planner_macros.cc).
struct Macro {
  struct Step {
    int schema = -1;
    std::vector<int> vars;  // per argument
  };
  std::vector<Step> steps;
  int num_vars = 0;
  long uses = 0;
  friend bool operator==(const Macro& a, const Macro& b) {
    if (a.steps.size() != b.steps.size()) return false;
    for (size_t i = 0; i < a.steps.size(); ++i)
      if (a.steps[i].schema != b.steps[i].schema || a.steps[i].vars != b.steps[i].vars)
        return false;
    return true;
  }
};

// When a solved sub-plan may be reused from another state: `w` holds there, and the state
// agrees with the one the node was built in on every Kx component in `comps` (the active bit
// of each set, the Kf of each atom; `sig` holds those bytes, `hash` one hash per component).
// A Kx component is a maximal group of Kx sets linked by shared atoms: Kx inference reads and
// writes nothing outside one component, so a sub-plan whose conditions, regressed, mention no
// atom of a component does not depend on it.
struct ReuseCond {
  Conds w;
  std::vector<int> comps;  // sorted
  std::vector<uint64_t> hash;
  std::vector<uint8_t> sig;
  // Bit (atom mod 64 * kBloomWords) of every atom w requires known true: a state that knows
  // none of the atoms of a bit true cannot satisfy w (find_reuse's first filter).
  static constexpr int kBloomWords = 4;
  std::array<uint64_t, kBloomWords> known_true{};
};

class Planner {
 public:
  // `start`: when plan() was called, so times and the time limit include building the
  // relaxation.
  Planner(const Task& task, ExternOracle& oracle, const PlannerOptions& opt,
          Clock::time_point start)
      : task_(task),
        opt_(opt),
        cache_(task, oracle),
        relaxed_(task),
        ff_(relaxed_),
        start_time_(start) {}

  // planner.cc
  PlanResult run();

 private:
  // planner.cc
  std::optional<KnowledgeState> consistent_initial_state();
  void setup(const KnowledgeState& init);
  void kx_components();
  void comp_sig(const KnowledgeState& s, int c, std::vector<uint8_t>& out) const;
  uint64_t comp_hash(const KnowledgeState& s, int c) const;

  int last_tier() const { return static_cast<int>(tiers_.size()) - 1; }

  bool tier_goal(const KnowledgeState& s, int tier);
  bool out_of_limits();

  // ---- goal tiers: lasting goals one by one, relevance per tier (planner_stages.cc) ----
  bool lasting_goals() const;
  bool tier_relevance_sound() const;
  void goal_relevance(const Conds& goal, std::vector<char>& atoms,
                      std::vector<char>& actions) const;
  // Splits every tier into one tier per goal when the goals are lasting (before the tiers'
  // conditions are built).
  void lasting_goals_one_by_one();
  // The branch atoms and actions each tier but the last may use (after relevant_ is set).
  void narrow_tiers();
  // Points branch_atoms_ and moves_ at `tier`'s sets (-1 or the last tier: every move).
  void use_tier(int tier);

  // ---- plan nodes and their weakest conditions, for reuse (planner_reuse.cc) ----------
  int add_node(PlanNode n, std::optional<ReuseCond> w);
  std::optional<ReuseCond> goal_w();
  ReuseCond make_cond(Conds w, std::vector<int> comps, const KnowledgeState& s);
  bool comps_match(const ReuseCond& r, const KnowledgeState& s,
                   const std::vector<uint64_t>* hashes) const;
  bool reusable(int node, const KnowledgeState& s);
  void settle_atoms(const KnowledgeState& init);
  bool always_holds(const Condition& c) const;
  bool closure_keeps_reuse_sound() const;
  bool survives_closure(const Condition& c) const;
  bool absorb(int next, const KnowledgeState& post, Conds& rest, std::vector<int>& comps);
  bool regress_closure(const KnowledgeState& before, const KnowledgeState& pre,
                       std::span<const AtomId> touched, Conds& rest, std::vector<int>& comps);
  void exact_atom(AtomId a, const KnowledgeState& s, bool with_kw, Conds& out);
  std::optional<ReuseCond> step_w(ActionId id, const KnowledgeState& s, const KnowledgeState& post,
                                  int next);
  std::optional<ReuseCond> branch_w(AtomId p, int t, int f, const KnowledgeState& s,
                                    const KnowledgeState* st_t, const KnowledgeState* st_f);
  int find_reuse(const KnowledgeState& s);
  bool holds_first_failing_first(Conds& w, const KnowledgeState& s);

  // ---- automatic actions (GroundAction::automatic), planner_search.cc ----------------
  // Applies the applicable automatic actions to a fixpoint; false when one of them was a
  // contradiction (automatic and out of the relaxation: an ex-falso declaration).
  bool close(KnowledgeState& s);
  // The same fixpoint for `s` one step or branch after the closed state `before`: only the
  // rules that read an atom whose knowledge changed are tried, then those that read what they
  // conclude (a worklist). A pass over every rule after every step was 45 % of wumpus15's time.
  // `touched`: the atoms the step's effects or the branch name (Kx inference may change the
  // rest of their components too).
  // `fired` (if not null) receives the index in automatic_ of every rule that fired, in order.
  bool close_after(const KnowledgeState& before, KnowledgeState& s, std::span<const AtomId> touched,
                   std::vector<int>* fired = nullptr);
  bool try_rule(int r, KnowledgeState& s, bool& fired, KnowledgeState* prev);
  // apply() and branch() followed by close(); an outcome whose knowledge is contradictory
  // cannot happen (nullopt, as branch() says of an outcome that contradicts a Kx set).
  KnowledgeState step(ActionId a, const KnowledgeState& s);
  std::optional<KnowledgeState> outcome(const KnowledgeState& s, AtomId p, bool v);

  // ---- successors and linear search (planner_search.cc) ------------------------------
  bool branch_allowed(const KnowledgeState& s, AtomId p, bool v);
  template <typename F>
  void successors(const KnowledgeState& s, const FFHeuristic::Helpful* only, F&& f);

  struct Node {
    KnowledgeState state;
    int parent;
    Move move;
  };

  Path reconstruct(const std::vector<Node>& nodes, int i, int reuse);
  void note_memory(size_t states, size_t bytes_each);
  std::optional<Path> hill_climb(const KnowledgeState& start, int tier, bool reuse);
  std::optional<Path> best_first(const KnowledgeState& start, int tier, bool reuse,
                                 bool& exhausted);
  std::optional<Path> find_path(const KnowledgeState& start, int tier, bool reuse, bool& exhausted);

  // ---- plateau-escaping macros (planner_macros.cc) ------------------------------------
  void index_schemas();
  void learn_macro(const KnowledgeState& from, const std::vector<Move>& moves, int h, int tier);
  // Tries the macros from `s` (value h, helpful actions `help`); on an improvement returns the
  // moves and sets `end`, `end_h`, `end_help` (end_h 0 and an empty help at a tier goal).
  std::optional<std::vector<Move>> try_macros(const KnowledgeState& s, int h,
                                              const FFHeuristic::Helpful& help, int tier,
                                              KnowledgeState& end, int& end_h,
                                              FFHeuristic::Helpful& end_help);
  void instantiate(const Macro& m, std::vector<ObjectId>& binding, std::vector<ActionId>& work,
                   size_t assigned, std::vector<std::vector<ActionId>>& out, long& budget);

  // ---- AND-OR over branch outcomes (planner_and_or.cc) ------------------------------
  std::optional<int> solve(const KnowledgeState& s, int tier, int depth);
  bool path_end_ok(const KnowledgeState& e, int reuse);
  bool move_ok(const KnowledgeState& s, const Move& m);
  KnowledgeState do_move(const KnowledgeState& s, const Move& m);
  void eliminate(const KnowledgeState& s, Path& path);
  void shortcut(const KnowledgeState& s, Path& path);
  std::optional<int> build(const KnowledgeState& s, const Path& path, int depth);
  void compact();

  static constexpr int kMaxBranchNesting = 1000;

  const Task& task_;
  const PlannerOptions& opt_;
  ExternCache cache_;
  RelaxedTask relaxed_;
  FFHeuristic ff_;
  Clock::time_point start_time_;
  std::vector<std::vector<int>> tiers_;
  std::vector<Conds> tier_conds_;
  std::vector<std::vector<int>> tier_facts_;
  std::vector<char> relevant_;
  // Per tier but the last (narrow_tiers): the atoms its searches may branch on and the
  // actions they may take; empty when not narrowed.
  std::vector<std::vector<char>> tier_branch_atoms_;
  std::vector<std::vector<char>> tier_actions_;
  const std::vector<char>* branch_atoms_ = &relevant_;  // the current search's (use_tier)
  const std::vector<char>* moves_ = nullptr;            // null: every action
  bool reuse_ok_ = false;
  PlanTree tree_;
  std::vector<std::optional<ReuseCond>> w_;
  std::vector<int> comp_of_atom_;                // Kx component of each atom, -1: none
  std::vector<std::vector<AtomId>> comp_atoms_;  // per component
  std::vector<std::vector<int>> comp_sets_;      // per component
  // Plan nodes with a reuse condition, by the components it pins, then by their hashes
  // (components_key); ids ascending.
  // Within a bucket, nodes by their anchor: an atom their condition requires known true (one
  // a step can make unknown or false where there is one), -1 for none. A state is compared only
  // with the nodes whose anchor it knows true: in wumpus the robot's cell, so a lookup no
  // longer walks every node of the plan (find_reuse was a quarter of wumpus15's instructions).
  std::map<std::vector<int>,
           std::unordered_map<uint64_t, std::unordered_map<AtomId, std::vector<int>>>>
      reuse_index_;
  std::vector<char> step_unsets_;  // per atom: a step's effect can make it not known true
  int goal_node_ = -1;
  std::vector<Macro> macros_;
  TieRanks ranks_;  // empty unless PlannerOptions::structural_ties or goal_role_ties
  std::vector<ActionId> action_order_;  // actions by rank (or id)
  std::vector<ActionId> automatic_;     // GroundAction::automatic, by id
  std::vector<char> closure_writes_;    // per atom: some automatic action's effect sets its Kf
  // Per atom: 0, or 1 / 2 when it is known true / false at the start and no step's effect
  // names its Kf (settle_atoms): every state of the plan knows it so. Empty: none.
  std::vector<uint8_t> settled_;
  std::vector<std::vector<int>> rules_of_atom_;  // per atom: indices in automatic_ reading it
  std::vector<int> unindexed_rules_;  // indices in automatic_ reading more than atom queries
  std::vector<char> rule_queued_;     // close_after's scratch, per index in automatic_
  std::vector<int> rule_work_;        // close_after's scratch
  std::vector<std::vector<AtomId>> effect_atoms_;  // per action, with automatic actions
  std::vector<AtomId> atom_order_;                 // atoms by rank (or id)
  std::vector<int> schema_of_;                     // per action
  std::vector<std::vector<std::vector<std::vector<ActionId>>>> by_arg_;  // [schema][pos][object]
  std::vector<std::vector<ActionId>> of_schema_;                         // per schema
  std::unordered_set<KnowledgeState, StateHash> dead_;
  bool limit_hit_ = false;
  std::string limit_reason_;
  long limit_checks_ = 0;
  PlannerStats stats_;
};

}  // namespace kvp::knowledge::planner_internal
