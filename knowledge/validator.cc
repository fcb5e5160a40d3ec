#include "knowledge/validator.h"

#include <fmt/format.h>

#include <unordered_map>
#include <unordered_set>

#include "knowledge/semantics.h"

namespace kvp::knowledge {
namespace {

// The verdict of a sub-plan (and its number of goal leaves) depends only on the state's values
// of the atoms and terms the sub-plan reads: preconditions, forallK instances, effect
// conditions, branch atoms, the goal, the footprints of the externs it queries, and, when the
// task has Kx sets, every Kx atom and activity bit (inference reads and writes them). A Kf/Kw/Kv
// write to a variable outside that set never influences a read, and a write into the set
// depends only on the old value of the variable and on conditions inside the set. So a shared
// node is validated once per distinct *projection* of the state onto its read set: FORCE
// SENSING's putDown after the branch on isSpillable(c1) reads nothing of isSpillable(c1), and
// both outcomes meet there in one visit (2^n leaves, O(n) visits).
class ReadSet {
 public:
  ReadSet() = default;
  ReadSet(int atoms, int terms)
      : atoms_(atoms), words_((static_cast<size_t>(atoms) + terms + 63) / 64, 0) {}
  void add_atom(AtomId a) { set(static_cast<size_t>(a)); }
  void add_term(TermId t) { set(static_cast<size_t>(atoms_) + t); }
  void add_all() { all_ = true; }
  void merge(const ReadSet& o) {
    all_ = all_ || o.all_;
    if (all_) return;
    for (size_t i = 0; i < words_.size(); ++i) words_[i] |= o.words_[i];
  }
  bool all() const { return all_; }
  /// Calls f(is_atom, id) for every member.
  template <class F>
  void for_each(F&& f) const {
    for (size_t w = 0; w < words_.size(); ++w)
      for (uint64_t bits = words_[w]; bits != 0; bits &= bits - 1) {
        size_t i = w * 64 + static_cast<size_t>(__builtin_ctzll(bits));
        if (i < static_cast<size_t>(atoms_))
          f(true, static_cast<int>(i));
        else
          f(false, static_cast<int>(i - atoms_));
      }
  }

 private:
  void set(size_t i) { words_[i >> 6] |= uint64_t{1} << (i & 63); }
  int atoms_ = 0;
  std::vector<uint64_t> words_;
  bool all_ = false;
};

class DagValidator {
 public:
  DagValidator(const Task& task, const PlanTree& plan, ExternOracle& oracle,
               const ValidatorOptions& options)
      : task_(task), nodes_(plan.nodes()), cache_(task, oracle), options_(options) {
    parents_.assign(nodes_.size(), 0);
    for (const PlanNode& n : nodes_)
      for (int c : {n.kind == PlanNode::Kind::kStep ? n.next : -1,
                    n.kind == PlanNode::Kind::kBranch ? n.if_true : -1,
                    n.kind == PlanNode::Kind::kBranch ? n.if_false : -1})
        if (c >= 0 && c < static_cast<int>(nodes_.size())) ++parents_[c];
    parents_[plan.root()] += 1;  // a shared root is memoized like any shared node
  }

  ValidationResult run(int root, KnowledgeState start) {
    std::vector<std::string> way;
    auto leaves = visit(root, std::move(start), 0, way);
    if (leaves) {
      r_.ok = true;
      r_.paths = *leaves;
    }
    return r_;
  }

 private:
  struct Key {
    int node;
    std::vector<int32_t> values;
    friend bool operator==(const Key&, const Key&) = default;
  };
  struct KeyHash {
    size_t operator()(const Key& k) const {
      size_t h = static_cast<size_t>(k.node) * 0x9e3779b97f4a7c15ull;
      for (int32_t v : k.values) h = (h ^ static_cast<uint32_t>(v)) * 0x100000001b3ull;
      return h;
    }
  };

  static std::string where(const std::vector<std::string>& way) {
    if (way.empty()) return "";
    std::string s = " [";
    for (size_t i = 0; i < way.size(); ++i) s += (i ? ", " : "") + way[i];
    return s + "]";
  }
  bool valid_node(int n) const { return n >= 0 && n < static_cast<int>(nodes_.size()); }

  void add_condition(ReadSet& rs, const Condition& c) {
    if (c.is_atom_query())
      rs.add_atom(c.id);
    else if (c.is_term_query())
      rs.add_term(c.id);
    else if (c.is_extern()) {
      const auto& fp = cache_.footprint(c.id);
      if (!fp) {
        rs.add_all();
        return;
      }
      for (AtomId a : fp->atoms) rs.add_atom(a);
      for (TermId t : fp->terms) rs.add_term(t);
    }
  }
  void add_local(ReadSet& rs, int node) {
    const PlanNode& n = nodes_[node];
    if (n.kind == PlanNode::Kind::kGoal) {
      for (const Condition& c : task_.goal()) add_condition(rs, c);
      for (const Implication& i : task_.goal_foralls()) {
        for (const Condition& c : i.antecedent) add_condition(rs, c);
        for (const Condition& c : i.consequent) add_condition(rs, c);
      }
    } else if (n.kind == PlanNode::Kind::kBranch) {
      if (n.atom >= 0 && n.atom < task_.num_atoms()) rs.add_atom(n.atom);
    } else if (n.action >= 0 && n.action < static_cast<ActionId>(task_.actions().size())) {
      const GroundAction& g = task_.actions()[n.action];
      for (const Condition& c : g.pre) add_condition(rs, c);
      for (const Implication& i : g.foralls) {
        for (const Condition& c : i.antecedent) add_condition(rs, c);
        for (const Condition& c : i.consequent) add_condition(rs, c);
      }
      for (const ConditionalEffect& ce : g.conditional)
        for (const Condition& c : ce.condition) add_condition(rs, c);
    }
  }

  /// Read set of the sub-plan at `node`, computed once per shared node (others are walked
  /// through until the next shared node); a cycle or a dangling reference reads everything.
  const ReadSet& read_set(int node) {
    auto it = read_sets_.find(node);
    if (it != read_sets_.end()) return it->second;
    ReadSet rs(task_.num_atoms(), task_.num_terms());
    if (!in_progress_.insert(node).second) {
      rs.add_all();
      return read_sets_.emplace(node, std::move(rs)).first->second;
    }
    if (!task_.kx_sets().empty())
      for (const KxSet& k : task_.kx_sets())
        for (const auto& lit : k.literals) rs.add_atom(lit.first);
    std::vector<int> todo{node};
    std::unordered_set<int> seen{node};
    while (!todo.empty() && !rs.all()) {
      int n = todo.back();
      todo.pop_back();
      if (!valid_node(n)) {
        rs.add_all();
        break;
      }
      add_local(rs, n);
      const PlanNode& p = nodes_[n];
      std::vector<int> children;
      if (p.kind == PlanNode::Kind::kStep) children = {p.next};
      if (p.kind == PlanNode::Kind::kBranch) children = {p.if_true, p.if_false};
      for (int c : children) {
        if (c < 0 && p.kind == PlanNode::Kind::kBranch) continue;
        if (valid_node(c) && parents_[c] > 1) {
          rs.merge(read_set(c));
        } else if (seen.insert(c).second) {
          todo.push_back(c);
        } else {
          rs.add_all();  // a cycle through unshared nodes
        }
      }
    }
    in_progress_.erase(node);
    return read_sets_.insert_or_assign(node, std::move(rs)).first->second;
  }

  Key key(int node, const KnowledgeState& s) {
    Key k{node, {}};
    const ReadSet& rs = read_set(node);
    if (rs.all()) {
      k.values.reserve(static_cast<size_t>(s.num_atoms()) + s.num_terms());
      for (AtomId a = 0; a < s.num_atoms(); ++a)
        k.values.push_back(static_cast<int32_t>(s.kf(a)) | (s.kw(a) ? 4 : 0));
      for (TermId t = 0; t < s.num_terms(); ++t) {
        k.values.push_back(s.value(t));
        k.values.push_back(s.kv(t));
      }
    } else {
      rs.for_each([&](bool atom, int id) {
        if (atom) {
          k.values.push_back(static_cast<int32_t>(s.kf(id)) | (s.kw(id) ? 4 : 0));
        } else {
          k.values.push_back(s.value(id));
          k.values.push_back(s.kv(id));
        }
      });
    }
    for (int i = 0; i < static_cast<int>(task_.kx_sets().size()); ++i)
      k.values.push_back(s.kx_active(i));
    return k;
  }

  std::nullopt_t fail(int node, std::string msg) {
    r_.ok = false;
    r_.failing_node = node;
    r_.message = std::move(msg);
    return std::nullopt;
  }

  /// Goal leaves of the sub-plan at `node` from `s`, or nullopt after recording a failure.
  /// Steps are followed iteratively; only branches recurse.
  std::optional<long> visit(int node, KnowledgeState s, int depth, std::vector<std::string>& way) {
    if (!valid_node(node) || parents_[node] <= 1)
      return visit_unshared(node, std::move(s), depth, way);
    Key k = key(node, s);
    auto it = memo_.find(k);
    if (it != memo_.end()) {
      if (it->second < 0) return fail(node, fmt::format("the plan loops{}", where(way)));
      return it->second;  // validated from an equal projection before
    }
    memo_.emplace(k, -1);  // in progress: reaching it again means a cycle
    auto leaves = visit_unshared(node, std::move(s), depth, way);
    if (leaves) memo_[k] = *leaves;
    return leaves;
  }

  std::optional<long> visit_unshared(int node, KnowledgeState s, int depth,
                                     std::vector<std::string>& way) {
    while (true) {
      if (!valid_node(node))
        return fail(node, fmt::format("dangling node reference{}", where(way)));
      if (++r_.steps > options_.max_steps) return fail(node, "validation step limit reached");
      const PlanNode& n = nodes_[node];
      if (n.kind == PlanNode::Kind::kGoal) {
        if (!goal_holds(task_, s, &cache_)) {
          for (const auto& c : task_.goal())
            if (!holds(task_, c, s, &cache_))
              return fail(node, fmt::format("goal leaf after {} steps{}: {} does not hold", depth,
                                            where(way), task_.condition_name(c)));
          return fail(node, fmt::format("goal leaf after {} steps{}: a forallK goal does not hold",
                                        depth, where(way)));
        }
        return 1;
      }
      if (n.kind == PlanNode::Kind::kStep) {
        if (n.action < 0 || n.action >= static_cast<ActionId>(task_.actions().size()))
          return fail(node, "step with an unknown action");
        if (auto why = why_not_applicable(task_, n.action, s, &cache_))
          return fail(node, fmt::format("step {} {}{}: {}", depth + 1, task_.action_name(n.action),
                                        where(way), *why));
        s = apply(task_, n.action, s, &cache_);
        ++depth;
        if (valid_node(n.next) && parents_[n.next] > 1)
          return visit(n.next, std::move(s), depth, way);
        node = n.next;
        continue;
      }
      // Branch: the atom's value must be known at run time (Kw); every possible outcome
      // needs a child.
      if (n.atom < 0 || n.atom >= task_.num_atoms()) return fail(node, "branch on an unknown atom");
      Truth t = s.kf(n.atom);
      if (t == Truth::kUnknown && !s.kw(n.atom))
        return fail(
            node, fmt::format("branch on {} after {} steps{}: Kw({}) does not hold",
                              task_.atom_name(n.atom), depth, where(way), task_.atom_name(n.atom)));
      long leaves = 0;
      bool any = false;
      for (bool value : {true, false}) {
        if (t != Truth::kUnknown && (t == Truth::kTrue) != value) continue;
        std::optional<KnowledgeState> child =
            t == Truth::kUnknown ? branch(task_, s, n.atom, value) : s;
        if (!child) continue;  // outcome impossible (Kx)
        int c = value ? n.if_true : n.if_false;
        if (c < 0)
          return fail(node,
                      fmt::format("branch on {}{}: no plan for outcome {}", task_.atom_name(n.atom),
                                  where(way), value ? "true" : "false"));
        way.push_back(fmt::format("{}={}", task_.atom_name(n.atom), value ? "true" : "false"));
        auto sub = visit(c, std::move(*child), depth, way);
        way.pop_back();
        if (!sub) return std::nullopt;
        leaves = leaves > (1L << 60) ? leaves : leaves + *sub;  // saturates
        any = true;
      }
      if (!any) return fail(node, "branch with no possible outcome");
      return leaves;
    }
  }

  const Task& task_;
  const std::vector<PlanNode>& nodes_;
  ExternCache cache_;
  const ValidatorOptions& options_;
  std::vector<int> parents_;
  std::unordered_map<int, ReadSet> read_sets_;
  std::unordered_set<int> in_progress_;
  std::unordered_map<Key, long, KeyHash> memo_;
  ValidationResult r_;
};

}  // namespace

ValidationResult validate(const Task& task, const PlanTree& plan, ExternOracle& oracle,
                          const ValidatorOptions& options) {
  if (plan.empty()) {
    ValidationResult r;
    r.message = "empty plan";
    return r;
  }
  if (plan.root() >= static_cast<int>(plan.nodes().size())) {
    ValidationResult r;
    r.failing_node = plan.root();
    r.message = "dangling node reference";
    return r;
  }
  DagValidator v(task, plan, oracle, options);
  return v.run(plan.root(), options.start != nullptr ? *options.start : task.initial_state());
}

}  // namespace kvp::knowledge
