#include "knowledge/role_ranks.h"

#include <algorithm>
#include <numeric>

namespace kvp::knowledge {

namespace {

void mark_args(const std::vector<ObjectId>& args, int role, std::vector<int>& out) {
  for (ObjectId o : args)
    if (o >= 0 && o < static_cast<ObjectId>(out.size())) out[o] = std::min(out[o], role);
}

void mark_cond(const Task& task, const Condition& c, int role, std::vector<int>& out) {
  if (c.is_atom_query()) {
    mark_args(task.atoms()[c.id].args, role, out);
  } else if (c.is_term_query()) {
    mark_args(task.terms()[c.id].args, role, out);
    if (c.value >= 0) mark_args({c.value}, role, out);
  }
}

// A permutation of 0..n-1 ordering items by (key, base rank or id).
template <typename Key>
std::vector<int> rank_by(size_t n, Key key, const std::vector<int>* base) {
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    const auto& ka = key(a);
    const auto& kb = key(b);
    if (ka != kb) return ka < kb;
    return base ? (*base)[a] < (*base)[b] : a < b;
  });
  std::vector<int> rank(n);
  for (size_t i = 0; i < n; ++i) rank[order[i]] = static_cast<int>(i);
  return rank;
}

}  // namespace

std::vector<int> object_roles(const Task& task) {
  std::vector<char> fluent_atom(task.num_atoms(), 0), fluent_term(task.num_terms(), 0);
  auto note = [&](const std::vector<Effect>& effects) {
    for (const auto& e : effects) (e.on_atom() ? fluent_atom : fluent_term)[e.id] = 1;
  };
  for (const auto& a : task.actions()) {
    note(a.effects);
    for (const auto& ce : a.conditional) note(ce.effects);
  }
  // 3: not mentioned (mark_args keeps the smallest role given).
  std::vector<int> init_role(task.objects().size(), 3), role(task.objects().size(), 1);
  for (auto [a, v] : task.initial().kf_atoms)
    if (fluent_atom[a]) mark_args(task.atoms()[a].args, 2, init_role);
  for (auto [t, v] : task.initial().kf_values)
    if (fluent_term[t]) {
      mark_args(task.terms()[t].args, 2, init_role);
      mark_args({v}, 2, init_role);
    }
  // Goal first: a goal object keeps role 0 even if it is also mentioned initially.
  std::vector<int> goal_role(task.objects().size(), 1);
  for (const auto& c : task.goal()) mark_cond(task, c, 0, goal_role);
  for (size_t o = 0; o < role.size(); ++o)
    role[o] = goal_role[o] == 0 ? 0 : (init_role[o] == 2 ? 2 : 1);
  return role;
}

TieRanks goal_role_ranks(const RelaxedTask& relaxed, const TieRanks* base) {
  const Task& task = relaxed.task();
  const auto role = object_roles(task);
  // Run-time variables (objects past the declared ones) count as "other".
  auto roles_of = [&](const std::vector<ObjectId>& args, std::vector<int>& key) {
    for (ObjectId o : args)
      key.push_back(o >= 0 && o < static_cast<ObjectId>(role.size()) ? role[o] : 1);
  };
  const auto& actions = task.actions();
  std::vector<std::vector<int>> akey(actions.size());
  for (size_t a = 0; a < actions.size(); ++a) roles_of(actions[a].args, akey[a]);
  TieRanks out;
  out.action = rank_by(
      actions.size(), [&](int a) -> const std::vector<int>& { return akey[a]; },
      base ? &base->action : nullptr);
  // Operators: by their action's rank (axioms and branches after every action, then by base).
  const auto& ops = relaxed.ops();
  const int na = static_cast<int>(actions.size());
  std::vector<int> okey(ops.size());
  for (size_t o = 0; o < ops.size(); ++o)
    okey[o] = ops[o].action >= 0 ? out.action[ops[o].action] : na;
  out.op = rank_by(
      ops.size(), [&](int o) -> const int& { return okey[o]; }, base ? &base->op : nullptr);
  // Facts: an atom's facts by the roles of its arguments, VAL(t, v) by those of t's arguments
  // and v's; derived facts (Kv, Kw queries, forallK instances) after them.
  std::vector<std::vector<int>> fkey(relaxed.num_facts(), std::vector<int>{9});
  std::vector<std::vector<int>> atkey(task.num_atoms());
  for (AtomId a = 0; a < task.num_atoms(); ++a) {
    roles_of(task.atoms()[a].args, atkey[a]);
    for (int k = 0; k < 3; ++k) fkey[3 * a + k] = atkey[a];
  }
  for (TermId t = 0; t < task.num_terms(); ++t)
    for (auto [v, f] : relaxed.values_of(t)) {
      fkey[f].clear();
      roles_of(task.terms()[t].args, fkey[f]);
      roles_of({v}, fkey[f]);
    }
  out.fact = rank_by(
      fkey.size(), [&](int f) -> const std::vector<int>& { return fkey[f]; },
      base ? &base->fact : nullptr);
  out.atom = rank_by(
      atkey.size(), [&](int a) -> const std::vector<int>& { return atkey[a]; },
      base ? &base->atom : nullptr);
  if (base) {
    out.rounds = base->rounds;
    out.colours = base->colours;
  }
  return out;
}

}  // namespace kvp::knowledge
