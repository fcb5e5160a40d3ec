// Planner: AND-OR search over branch outcomes, greedy action elimination, plan-tree compaction.
#include <string>

#include "knowledge/plan_shortcut.h"
#include "knowledge/planner_internal.h"

namespace kvp::knowledge::planner_internal {

// ---- AND-OR: linear plans per branch, other outcomes solved recursively -------------

std::optional<int> Planner::solve(const KnowledgeState& s, int tier, int depth) {
  if (limit_hit_ || dead_.count(s)) return std::nullopt;
  if (goal_holds(task_, s, &cache_)) return goal_node_;
  // Outcomes can lead back to a state being solved further up (e.g. sensing, then losing the
  // knowledge again): the recursion has no cycle check, so it is bounded instead of
  // overflowing the stack.
  if (depth > kMaxBranchNesting) {
    limit_hit_ = true;
    limit_reason_ = "branch nesting limit reached";
    return std::nullopt;
  }
  bool reuse = reuse_ok_ && depth > 0;
  if (reuse) {
    int r = find_reuse(s);
    if (r >= 0) {
      ++stats_.reused;
      return r;
    }
  }
  for (int attempt = 0; attempt < opt_.and_or_attempts; ++attempt) {
    Path path;
    path.end = s;
    bool ok = true, exhausted = false;
    for (int j = tier; j <= last_tier(); ++j) {
      auto seg = find_path(path.end, j, reuse, exhausted);
      if (!seg) {
        ok = false;
        break;
      }
      for (auto& m : seg->moves) {
        m.tier = j;
        path.moves.push_back(m);
      }
      path.end = std::move(seg->end);
      if (seg->reuse >= 0) {
        path.reuse = seg->reuse;
        break;
      }
    }
    if (!ok && limit_hit_) return std::nullopt;
    if (!ok && (last_tier() > tier || !exhausted)) {
      // The agenda can lead into a state from which a later tier is unreachable: search
      // for the whole goal at once before concluding anything.
      auto seg = find_path(s, last_tier(), reuse, exhausted);
      if (!seg) {
        if (!limit_hit_ && exhausted) dead_.insert(s);
        return std::nullopt;
      }
      path = std::move(*seg);
      for (auto& m : path.moves) m.tier = last_tier();
      ok = true;
    }
    if (!ok) {
      if (!limit_hit_ && exhausted) dead_.insert(s);
      return std::nullopt;
    }
    if (path.reuse >= 0) ++stats_.reused;
    if (opt_.eliminate_redundant) eliminate(s, path);
    if (opt_.shortcut_window > 1) shortcut(s, path);
    auto node = build(s, path, depth);
    if (node || limit_hit_) return node;
    // A branch outcome turned out unsolvable (now in dead_): search again around it.
  }
  // Every attempt marked one more state dead, so a further one could still succeed: giving up
  // here proves nothing (returning without the flag made run() report "unsolvable").
  limit_hit_ = true;
  limit_reason_ = "AND-OR attempt limit reached (" + std::to_string(opt_.and_or_attempts) +
                  " re-searches from one state after unsolvable branch outcomes)";
  return std::nullopt;
}

bool Planner::path_end_ok(const KnowledgeState& e, int reuse) {
  if (reuse >= 0) return reusable(reuse, e);
  return goal_holds(task_, e, &cache_);
}

bool Planner::move_ok(const KnowledgeState& s, const Move& m) {
  if (m.action >= 0) return applicable(task_, m.action, s, &cache_);
  return can_branch(s, m.atom);
}

KnowledgeState Planner::do_move(const KnowledgeState& s, const Move& m) {
  if (m.action >= 0) return step(m.action, s);
  auto n = outcome(s, m.atom, m.outcome);
  return n ? std::move(*n) : s;
}

// Greedy action elimination (Nakhost & Müller 2010): drop a step, and every later step that
// becomes inapplicable, whenever the rest still reaches the goal. Only on linear paths.
void Planner::eliminate(const KnowledgeState& s, Path& path) {
  for (const auto& m : path.moves)
    if (m.action < 0) return;
  std::vector<KnowledgeState> st{s};
  for (const auto& m : path.moves) st.push_back(do_move(st.back(), m));
  size_t i = 0;
  while (i < path.moves.size()) {
    if (out_of_limits()) return;
    KnowledgeState cur = st[i];
    std::vector<Move> kept(path.moves.begin(), path.moves.begin() + i);
    for (size_t j = i + 1; j < path.moves.size(); ++j)
      if (move_ok(cur, path.moves[j])) {
        cur = do_move(cur, path.moves[j]);
        kept.push_back(path.moves[j]);
      }
    if (path_end_ok(cur, path.reuse)) {
      path.moves = std::move(kept);
      path.end = cur;
      st.resize(i + 1);
      for (size_t j = i; j < path.moves.size(); ++j)
        st.push_back(do_move(st.back(), path.moves[j]));
    } else {
      ++i;
    }
  }
}

// Window shortcuts (knowledge/plan_shortcut.h) on every run of actions between branch moves;
// the state at the end of each run is unchanged, so the branches after it are too.
void Planner::shortcut(const KnowledgeState& s, Path& path) {
  KnowledgeState cur = s;
  std::vector<Move> out;
  for (size_t k = 0; k < path.moves.size();) {
    if (path.moves[k].action < 0) {
      cur = do_move(cur, path.moves[k]);
      out.push_back(path.moves[k++]);
      continue;
    }
    const KnowledgeState run_start = cur;
    const int tier = path.moves[k].tier;
    std::vector<ActionId> run;
    for (; k < path.moves.size() && path.moves[k].action >= 0; ++k) {
      run.push_back(path.moves[k].action);
      cur = do_move(cur, path.moves[k]);
    }
    // Replayed through step(): with automatic actions, the states compared include what
    // close() adds after every step, as in the plan's execution.
    run = shortcut_windows(
        task_, run_start, std::move(run), &cache_, opt_.shortcut_window,
        [this] { return out_of_limits(); }, nullptr,
        [this](ActionId a, const KnowledgeState& from) { return step(a, from); });
    for (ActionId a : run) out.push_back(Move{a, -1, false, tier});
  }
  path.moves = std::move(out);
}

std::optional<int> Planner::build(const KnowledgeState& s, const Path& path, int depth) {
  std::vector<KnowledgeState> st{s};
  for (const auto& m : path.moves) st.push_back(do_move(st.back(), m));
  int node = path.reuse >= 0 ? path.reuse : goal_node_;
  for (int i = static_cast<int>(path.moves.size()) - 1; i >= 0; --i) {
    const Move& m = path.moves[i];
    if (m.action >= 0) {
      PlanNode n;
      n.kind = PlanNode::Kind::kStep;
      n.action = m.action;
      n.next = node;
      for (const auto& c : task_.actions()[m.action].pre)
        if (c.kind == CondKind::kExternStar)
          n.payloads.push_back(cache_.evaluate(c.id, st[i]).payload);
      auto w = reuse_ok_ ? step_w(m.action, st[i], st[i + 1], node) : std::nullopt;
      node = add_node(std::move(n), std::move(w));
      continue;
    }
    // A branch whose chosen continuation works without the observation is not needed.
    if (reusable(node, st[i])) continue;
    auto other = outcome(st[i], m.atom, !m.outcome);
    int other_node = -1;
    if (other) {
      auto o = solve(*other, m.tier, depth + 1);
      if (!o) return std::nullopt;
      other_node = *o;
    }
    PlanNode n;
    n.kind = PlanNode::Kind::kBranch;
    n.atom = m.atom;
    n.if_true = m.outcome ? node : other_node;
    n.if_false = m.outcome ? other_node : node;
    const KnowledgeState* other_state = other ? &*other : nullptr;
    auto w = reuse_ok_ ? branch_w(m.atom, n.if_true, n.if_false, st[i],
                                  m.outcome ? &st[i + 1] : other_state,
                                  m.outcome ? other_state : &st[i + 1])
                       : std::nullopt;
    node = add_node(std::move(n), std::move(w));
  }
  return node;
}

// Drops nodes not reachable from the root (left by abandoned attempts), renumbering so
// that a parent always precedes its children in a depth-first order.
void Planner::compact() {
  const auto& nodes = tree_.nodes();
  std::vector<int> order, id(nodes.size(), -1);
  std::vector<int> stack{tree_.root()};
  while (!stack.empty()) {
    int i = stack.back();
    stack.pop_back();
    if (i < 0 || id[i] >= 0) continue;
    id[i] = static_cast<int>(order.size());
    order.push_back(i);
    const PlanNode& n = nodes[i];
    if (n.kind == PlanNode::Kind::kStep) stack.push_back(n.next);
    if (n.kind == PlanNode::Kind::kBranch) {
      stack.push_back(n.if_false);
      stack.push_back(n.if_true);
    }
  }
  PlanTree out;
  for (int i : order) {
    PlanNode n = nodes[i];
    auto map = [&](int c) { return c < 0 ? -1 : id[c]; };
    n.next = map(n.next);
    n.if_true = map(n.if_true);
    n.if_false = map(n.if_false);
    out.add(std::move(n));
  }
  out.set_root(0);
  tree_ = std::move(out);
}

}  // namespace kvp::knowledge::planner_internal
