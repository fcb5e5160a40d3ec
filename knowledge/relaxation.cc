#include "knowledge/relaxation.h"

#include <algorithm>
#include <functional>
#include <numeric>

#include "knowledge/semantics.h"
#include "knowledge/tie_ranks.h"

namespace kvp::knowledge {

RelaxedTask::RelaxedTask(const Task& task) : task_(task) {
  const int na = task.num_atoms(), nt = task.num_terms();
  num_facts_ = 3 * na;
  val_.assign(nt, {});
  kv_.assign(nt, -1);
  for (int t = 0; t < nt; ++t) kv_[t] = new_fact();
  dw_.assign(na, -1);
  dv_.assign(nt, -1);
  // Values that can occur: initial, set by effects, queried.
  for (auto [t, v] : task.initial().kf_values) val_fact(t, v, true);
  for (const auto& a : task.actions()) {
    for (const auto& e : a.effects)
      if (e.kind == EffectKind::kSetValue) val_fact(e.id, e.value, true);
    for (const auto& ce : a.conditional)
      for (const auto& e : ce.effects)
        if (e.kind == EffectKind::kSetValue) val_fact(e.id, e.value, true);
  }
  auto need_derived = [&](const Condition& c) {
    if (c.kind == CondKind::kKw && dw_[c.id] < 0) dw_[c.id] = new_fact();
    bool rt = c.kind == CondKind::kKEq && task.objects()[c.value].runtime_of &&
              *task.objects()[c.value].runtime_of == c.id;
    if ((c.kind == CondKind::kKv || rt) && dv_[c.id] < 0) dv_[c.id] = new_fact();
  };
  auto scan = [&](const std::vector<Condition>& cs) {
    for (const auto& c : cs) need_derived(c);
  };
  for (const auto& a : task.actions()) {
    scan(a.pre);
    for (const auto& i : a.foralls) scan(i.consequent);
    for (const auto& ce : a.conditional) scan(ce.condition);
  }
  scan(task.goal());
  for (const auto& i : task.goal_foralls()) scan(i.consequent);

  // Axioms for derived facts.
  for (int a = 0; a < na; ++a)
    if (dw_[a] >= 0)
      for (int f : {3 * a, 3 * a + 1, 3 * a + 2}) ops_.push_back(Op{{f}, {dw_[a]}, 0, -1, -1});
  for (int t = 0; t < nt; ++t) {
    if (dv_[t] < 0) continue;
    ops_.push_back(Op{{kv_[t]}, {dv_[t]}, 0, -1, -1});
    for (auto [v, f] : val_[t]) ops_.push_back(Op{{f}, {dv_[t]}, 0, -1, -1});
  }
  auto effect_facts = [&](const std::vector<Effect>& es, std::vector<int>& add) {
    for (const auto& e : es) {
      switch (e.kind) {
        case EffectKind::kAddKf:
          add.push_back(3 * e.id);
          break;
        case EffectKind::kAddKfNot:
          add.push_back(3 * e.id + 1);
          break;
        case EffectKind::kAddKw:
          add.push_back(3 * e.id + 2);
          break;
        case EffectKind::kSetValue:
          add.push_back(val_fact(e.id, e.value, true));
          break;
        case EffectKind::kAddKv:
          add.push_back(kv_[e.id]);
          break;
        default:
          break;
      }
    }
  };
  auto pre_facts = [&](const std::vector<Condition>& cs, std::vector<int>& pre) {
    for (const auto& c : cs) {
      int f = fact(c);
      if (f == kImpossible) return false;
      if (f >= 0) pre.push_back(f);
    }
    return true;
  };
  std::vector<char> branchable(na, 0);
  for (AtomId a : task.initial().kw) branchable[a] = 1;
  for (ActionId id = 0; id < static_cast<ActionId>(task.actions().size()); ++id) {
    const auto& a = task.actions()[id];
    if (!a.in_relaxation) continue;
    Op op;
    op.action = id;
    op.cost = a.cost;
    if (!pre_facts(a.pre, op.pre)) continue;
    for (const auto& i : a.foralls) op.pre.push_back(add_implication(i));
    for (const auto& e : a.effects)
      if (e.kind == EffectKind::kAddKw) branchable[e.id] = 1;
    for (const auto& ce : a.conditional) {
      Op cop = op;
      cop.add.clear();
      if (!pre_facts(ce.condition, cop.pre)) continue;
      effect_facts(ce.effects, cop.add);
      for (const auto& e : ce.effects)
        if (e.kind == EffectKind::kAddKw) branchable[e.id] = 1;
      ops_.push_back(std::move(cop));
    }
    effect_facts(a.effects, op.add);
    ops_.push_back(std::move(op));
  }
  for (int a = 0; a < na; ++a)
    if (branchable[a]) ops_.push_back(Op{{3 * a + 2}, {3 * a, 3 * a + 1}, 1, -1, a});
  for (const auto& c : task.goal()) goal_facts_.push_back(fact(c));
  for (const auto& i : task.goal_foralls()) goal_forall_facts_.push_back(add_implication(i));

  pre_of_.assign(num_facts_, {});
  achievers_.assign(num_facts_, {});
  for (int o = 0; o < static_cast<int>(ops_.size()); ++o) {
    auto& op = ops_[o];
    std::sort(op.pre.begin(), op.pre.end());
    op.pre.erase(std::unique(op.pre.begin(), op.pre.end()), op.pre.end());
    for (int f : op.pre) pre_of_[f].push_back(o);
    for (int f : op.add) achievers_[f].push_back(o);
  }
}

int RelaxedTask::val_fact(TermId t, ObjectId v, bool create) {
  for (auto [w, f] : val_[t])
    if (w == v) return f;
  if (!create) return kIgnored;
  int f = new_fact();
  val_[t].push_back({v, f});
  return f;
}

int RelaxedTask::add_implication(const Implication& imp) {
  int f = new_fact();
  imps_.push_back(Imp{&imp, f});
  Op ax;
  ax.cost = 0;
  ax.add = {f};
  bool possible = true;
  for (const auto& c : imp.consequent) {
    int g = fact(c);
    if (g == kImpossible) possible = false;
    if (g >= 0) ax.pre.push_back(g);
  }
  if (possible) ops_.push_back(std::move(ax));
  return f;
}

int RelaxedTask::fact(const Condition& c) const {
  switch (c.kind) {
    case CondKind::kK:
      return 3 * c.id;
    case CondKind::kKNot:
      return 3 * c.id + 1;
    case CondKind::kKw:
      return dw_[c.id] >= 0 ? dw_[c.id] : kIgnored;
    case CondKind::kKEq: {
      const auto& rt = task_.objects()[c.value].runtime_of;
      if (rt && *rt == c.id) return dv_[c.id] >= 0 ? dv_[c.id] : kIgnored;
      for (auto [w, f] : val_[c.id])
        if (w == c.value) return f;
      return kImpossible;  // no effect or initial value can give it
    }
    case CondKind::kKv:
      return dv_[c.id] >= 0 ? dv_[c.id] : kIgnored;
    case CondKind::kFalse:
      return kImpossible;
    default:
      return kIgnored;
  }
}

void RelaxedTask::initial_facts(const KnowledgeState& s, std::vector<int>& out) const {
  out.clear();
  for (AtomId a = 0; a < task_.num_atoms(); ++a) {
    Truth t = s.kf(a);
    if (t == Truth::kTrue) out.push_back(3 * a);
    if (t == Truth::kFalse) out.push_back(3 * a + 1);
    if (s.kw(a)) out.push_back(3 * a + 2);
  }
  for (TermId t = 0; t < task_.num_terms(); ++t) {
    if (s.kv(t)) out.push_back(kv_[t]);
    ObjectId v = s.value(t);
    if (v != kNoObject)
      for (auto [w, f] : val_[t])
        if (w == v) out.push_back(f);
  }
  for (const Imp& i : imps_)
    if (!holds_all(task_, i.imp->antecedent, s, nullptr)) out.push_back(i.fact);
}

FFHeuristic::FFHeuristic(const RelaxedTask& r)
    : r_(r),
      cost_(r.num_facts()),
      supporter_(r.num_facts()),
      unsat_(r.ops().size()),
      op_cost_(r.ops().size()),
      action_mark_(r.task().actions().size(), 0),
      op_mark_(r.ops().size(), 0),
      fact_mark_(r.num_facts(), 0),
      goal_mark_(r.num_facts(), 0),
      bucket_(kBuckets) {
  const auto& ops = r.ops();
  for (size_t o = 0; o < ops.size(); ++o) {
    pre_count_.push_back(static_cast<int>(ops[o].pre.size()));
    op_base_cost_.push_back(ops[o].cost);
    add_begin_.push_back(static_cast<int>(add_flat_.size()));
    add_flat_.insert(add_flat_.end(), ops[o].add.begin(), ops[o].add.end());
    if (ops[o].pre.empty()) no_pre_ops_.push_back(static_cast<int>(o));
    if (ops[o].cost < 0) buckets_ok_ = false;
    op_branch_.push_back(ops[o].branch);
  }
  add_begin_.push_back(static_cast<int>(add_flat_.size()));
  for (int f = 0; f < r.num_facts(); ++f) {
    pre_of_begin_.push_back(static_cast<int>(pre_of_flat_.size()));
    const auto& of = r.pre_of()[f];
    pre_of_flat_.insert(pre_of_flat_.end(), of.begin(), of.end());
  }
  pre_of_begin_.push_back(static_cast<int>(pre_of_flat_.size()));
  key_.resize(r.num_facts());
  std::iota(key_.begin(), key_.end(), 0);
  fact_of_key_ = key_;
}

void FFHeuristic::use_ranks(const TieRanks& ranks) {
  key_ = ranks.fact;
  for (int f = 0; f < r_.num_facts(); ++f) fact_of_key_[key_[f]] = f;
  auto by_op_rank = [&](int a, int b) { return ranks.op[a] < ranks.op[b]; };
  for (int f = 0; f < r_.num_facts(); ++f)
    std::sort(pre_of_flat_.begin() + pre_of_begin_[f], pre_of_flat_.begin() + pre_of_begin_[f + 1],
              by_op_rank);
  std::sort(no_pre_ops_.begin(), no_pre_ops_.end(), by_op_rank);
  action_rank_ = ranks.action;
}

void FFHeuristic::set_unforgotten_atoms(std::vector<char> atoms) {
  unforgotten_ = std::move(atoms);
}

void FFHeuristic::set_monotone_atoms(std::vector<char> atoms) {
  monotone_ = std::move(atoms);
  blocked_.assign(r_.num_facts(), 0);
  block_stamp_ = 0;
}

int FFHeuristic::evaluate(const KnowledgeState& s, const std::vector<int>& goal, Helpful* helpful) {
  ++evaluations_;
  const auto& ops = r_.ops();
  std::fill(cost_.begin(), cost_.end(), kInfinity);
  std::copy(pre_count_.begin(), pre_count_.end(), unsat_.begin());
  std::fill(op_cost_.begin(), op_cost_.end(), 0);
  // Dijkstra over facts (h_add costs); the queue's buffers are reused. Ties on equal cost are
  // broken by the fact's key: its id, as the std::priority_queue of pairs did before, or its
  // structural rank (use_ranks).
  heap_.clear();
  // The bucket being popped is sorted once (descending: its least key at the back); what
  // cost-0 operators push into it while it is popped goes to the small heap same_.
  int cur = 0;
  bool sorted = false;    // bucket_[cur] sorted (set on the first pop)
  size_t in_buckets = 0;  // keys in all buckets and same_
  same_.clear();
  auto push = [&](int c, int f) {
    if (c >= kBuckets || !buckets_ok_) {
      heap_.emplace_back(c, key_[f]);
      std::push_heap(heap_.begin(), heap_.end(), std::greater<>{});
      return;
    }
    if (c == cur && sorted) {
      same_.push_back(key_[f]);
      std::push_heap(same_.begin(), same_.end(), std::greater<>{});
    } else {
      bucket_[c].push_back(key_[f]);
    }
    ++in_buckets;
  };
  // Pops the least (cost, key); false when empty.
  auto pop = [&](int& c, int& k) {
    if (in_buckets > 0) {
      if (bucket_[cur].empty() && same_.empty()) sorted = false;
      while (bucket_[cur].empty() && same_.empty()) ++cur;
      auto& b = bucket_[cur];
      if (!sorted) {
        std::sort(b.begin(), b.end(), std::greater<>{});
        sorted = true;
      }
      if (!same_.empty() && (b.empty() || same_.front() < b.back())) {
        std::pop_heap(same_.begin(), same_.end(), std::greater<>{});
        k = same_.back();
        same_.pop_back();
      } else {
        k = b.back();
        b.pop_back();
      }
      c = cur;
      --in_buckets;
      return true;
    }
    if (heap_.empty()) return false;
    std::pop_heap(heap_.begin(), heap_.end(), std::greater<>{});
    c = heap_.back().first;
    k = heap_.back().second;
    heap_.pop_back();
    return true;
  };
  r_.initial_facts(s, init_);
  for (int f : init_) {
    if (cost_[f] == 0) continue;
    cost_[f] = 0;
    supporter_[f] = -1;
    push(0, f);
  }
  const bool blocking = !monotone_.empty();
  if (blocking) {
    ++block_stamp_;
    for (AtomId a = 0; a < static_cast<AtomId>(monotone_.size()); ++a) {
      if (!monotone_[a]) continue;
      const Truth t = s.kf(a);
      if (t == Truth::kTrue) blocked_[3 * a + 1] = block_stamp_;
      if (t == Truth::kFalse) blocked_[3 * a] = block_stamp_;
    }
  }
  const bool skip_known_branches = !unforgotten_.empty();
  auto fire = [&](int o) {
    if (skip_known_branches) {
      const AtomId p = op_branch_[o];
      if (p >= 0 && unforgotten_[p] && s.kf(p) != Truth::kUnknown) return;
    }
    int c = op_cost_[o] + op_base_cost_[o];
    for (int i = add_begin_[o], e = add_begin_[o + 1]; i < e; ++i) {
      int g = add_flat_[i];
      if (blocking && blocked_[g] == block_stamp_) continue;
      if (c < cost_[g]) {
        cost_[g] = c;
        supporter_[g] = o;
        push(c, g);
      }
    }
  };
  for (int o : no_pre_ops_) fire(o);
  ++stamp_;
  size_t goals_left = 0;
  for (int g : goal)
    if (g >= 0 && goal_mark_[g] != stamp_) {
      goal_mark_[g] = stamp_;
      ++goals_left;
    }
  std::vector<int>& seen = fact_mark_;
  int c = 0, k = 0;
  while (goals_left > 0 && pop(c, k)) {
    const int f = fact_of_key_[k];
    if (c > cost_[f] || seen[f] == stamp_) continue;
    seen[f] = stamp_;
    if (goal_mark_[f] == stamp_) --goals_left;
    for (int i = pre_of_begin_[f], e = pre_of_begin_[f + 1]; i < e; ++i) {
      int o = pre_of_flat_[i];
      // h_add: an operator costs the sum of its preconditions' costs (saturating).
      op_cost_[o] = std::min(op_cost_[o] + c, kInfinity / 4);
      if (--unsat_[o] == 0) fire(o);
    }
  }
  // An early stop (all goals reached) leaves keys behind: empty the buckets for the next call.
  in_buckets -= same_.size();
  for (int b = cur; in_buckets > 0 && b < kBuckets; ++b) {
    in_buckets -= bucket_[b].size();
    bucket_[b].clear();
  }
  for (int g : goal)
    if (g == RelaxedTask::kImpossible || (g >= 0 && cost_[g] == kInfinity)) return kInfinity;
  // Relaxed plan extraction from best supporters.
  ++stamp_;
  std::vector<int> open;
  for (int g : goal)
    if (g >= 0) open.push_back(g);
  int h = 0;
  std::vector<int> plan_ops;
  while (!open.empty()) {
    int f = open.back();
    open.pop_back();
    if (fact_mark_[f] == stamp_) continue;
    fact_mark_[f] = stamp_;
    int o = supporter_[f];
    if (cost_[f] == 0 && o < 0) continue;
    if (o < 0 || op_mark_[o] == stamp_) continue;
    op_mark_[o] = stamp_;
    plan_ops.push_back(o);
    const auto& op = ops[o];
    if (op.action >= 0) {
      if (action_mark_[op.action] != stamp_) {
        action_mark_[op.action] = stamp_;
        h += op.cost;
      }
    } else if (op.branch >= 0) {
      h += op.cost;
    }
    for (int p : op.pre) open.push_back(p);
  }
  if (helpful) {
    helpful->actions.clear();
    helpful->branches.clear();
    for (int o : plan_ops) {
      const auto& op = ops[o];
      if (op.action < 0 && op.branch < 0) continue;
      bool now = true;
      for (int p : op.pre)
        if (cost_[p] != 0) now = false;
      if (!now) continue;
      if (op.action >= 0)
        helpful->actions.push_back(op.action);
      else
        helpful->branches.push_back(op.branch);
    }
    if (action_rank_.empty())
      std::sort(helpful->actions.begin(), helpful->actions.end());
    else
      std::sort(helpful->actions.begin(), helpful->actions.end(),
                [&](ActionId a, ActionId b) { return action_rank_[a] < action_rank_[b]; });
    helpful->actions.erase(std::unique(helpful->actions.begin(), helpful->actions.end()),
                           helpful->actions.end());
  }
  return h;
}

}  // namespace kvp::knowledge
