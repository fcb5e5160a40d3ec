// Planner: plan nodes and their weakest conditions (ReuseCond) for reusing solved sub-plans.
#include "knowledge/planner_internal.h"

#include <algorithm>
#include <tuple>
#include <unordered_map>
#include <unordered_set>

namespace kvp::knowledge::planner_internal {
namespace {

// One hash of a reuse condition's pinned components, from their hashes in order: equal
// component hashes give equal keys, so a lookup by key misses no candidate comps_match accepts.
template <class HashOf>
uint64_t components_key(const std::vector<int>& comps, HashOf hash_of) {
  uint64_t h = 1469598103934665603ull;
  for (size_t k = 0; k < comps.size(); ++k) h = h * 0x9E3779B97F4A7C15ull ^ hash_of(k);
  return h;
}

}  // namespace

// ---- plan nodes and their weakest conditions (for reuse) -------------------------------

int Planner::add_node(PlanNode n, std::optional<ReuseCond> w) {
  int id = tree_.add(std::move(n));
  if (w) {
    auto& c = w->w;
    std::sort(c.begin(), c.end(), [](const Condition& a, const Condition& b) {
      return std::tie(a.kind, a.id, a.value) < std::tie(b.kind, b.id, b.value);
    });
    c.erase(std::unique(c.begin(), c.end()), c.end());
    std::erase_if(c, [&](const Condition& q) { return always_holds(q); });
    for (const Condition& q : c)
      if (q.kind == CondKind::kK)
        w->known_true[(q.id >> 6) % ReuseCond::kBloomWords] |= uint64_t{1} << (q.id & 63);
  }
  w_.push_back(std::move(w));
  if (const auto& r = w_.back()) {
    const uint64_t key = components_key(r->comps, [&](size_t k) { return r->hash[k]; });
    AtomId anchor = -1;
    for (const Condition& q : r->w) {
      if (q.kind != CondKind::kK) continue;
      if (anchor < 0) anchor = q.id;
      if (!step_unsets_.empty() && step_unsets_[q.id]) {
        anchor = q.id;
        break;
      }
    }
    reuse_index_[r->comps][key][anchor].push_back(id);
  }
  return id;
}

std::optional<ReuseCond> Planner::goal_w() {
  if (!reuse_ok_ || !task_.goal_foralls().empty()) return std::nullopt;
  for (const auto& c : task_.goal())
    if (c.is_extern()) return std::nullopt;
  return ReuseCond{task_.goal(), {}, {}, {}};
}

// The reuse condition `w` plus the state of the components `comps` in s.
ReuseCond Planner::make_cond(Conds w, std::vector<int> comps, const KnowledgeState& s) {
  std::sort(comps.begin(), comps.end());
  comps.erase(std::unique(comps.begin(), comps.end()), comps.end());
  ReuseCond r{std::move(w), std::move(comps), {}, {}};
  for (int c : r.comps) {
    r.hash.push_back(comp_hash(s, c));
    comp_sig(s, c, r.sig);
  }
  return r;
}

// `hashes`: comp_hash of every component in s, or null (computed here).
bool Planner::comps_match(const ReuseCond& r, const KnowledgeState& s,
                          const std::vector<uint64_t>* hashes) const {
  for (size_t k = 0; k < r.comps.size(); ++k)
    if ((hashes ? (*hashes)[r.comps[k]] : comp_hash(s, r.comps[k])) != r.hash[k]) return false;
  size_t off = 0;
  for (int c : r.comps) {
    for (AtomId a : comp_atoms_[c])
      if (static_cast<uint8_t>(s.kf(a)) != r.sig[off++]) return false;
    for (int k : comp_sets_[c])
      if ((s.kx_active(k) ? 3 : 4) != r.sig[off++]) return false;
  }
  return true;
}

bool Planner::reusable(int node, const KnowledgeState& s) {
  const auto& r = w_[node];
  return r && comps_match(*r, s, nullptr) && holds_all(task_, r->w, s, &cache_);
}

// Prepares the regression of `next` (the successor's condition; `post` is the state the
// step or branch leads to, from which the successor must be reusable). A query on an atom of
// a Kx component is decided by the component's state (Kf and Kw once the atom is known), and
// that state after the step is a function of its state before (effects and Kx inference
// stay inside components; conditional effects are pinned by the caller): such a query is
// dropped and its component pinned instead. The other queries go to `rest` to be regressed.
bool Planner::absorb(int next, const KnowledgeState& post, Conds& rest, std::vector<int>& comps) {
  if (!reusable(next, post)) return false;
  const ReuseCond& r = *w_[next];
  comps.insert(comps.end(), r.comps.begin(), r.comps.end());
  for (const auto& c : r.w) {
    if (c.is_atom_query() && comp_of_atom_[c.id] >= 0) {
      comps.push_back(comp_of_atom_[c.id]);
      bool kw = c.kind == CondKind::kKw || c.kind == CondKind::kNotKw;
      // An unknown atom stays unknown through the step, and its Kw bit is not touched by Kx
      // inference: Kw queries on it are regressed like any other.
      if (!kw || post.kf(c.id) != Truth::kUnknown) continue;
    }
    if (!survives_closure(c)) return false;
    rest.push_back(c);
  }
  return true;
}

// Conditions that pin atom a to its value in s (Kf and Kw).
void Planner::exact_atom(AtomId a, const KnowledgeState& s, bool with_kw, Conds& out) {
  switch (s.kf(a)) {
    case Truth::kTrue:
      out.push_back(Condition::k(a));
      return;
    case Truth::kFalse:
      out.push_back(Condition::k_not(a));
      return;
    case Truth::kUnknown:
      out.push_back(Condition::not_k(a));
      out.push_back(Condition::not_k_not(a));
      if (with_kw) out.push_back(s.kw(a) ? Condition::kw(a) : Condition::not_kw(a));
      return;
  }
}

// Weakest condition (sufficient, not necessary) under which the step's sub-plan works:
// regression of the successor's condition through the action, made exact wherever the
// outcome of an effect depends on the state. `s` is the state before the step, `post` the
// state after it.
std::optional<ReuseCond> Planner::step_w(ActionId id, const KnowledgeState& s,
                                         const KnowledgeState& post, int next) {
  if (!w_[next]) return std::nullopt;
  const GroundAction& a = task_.actions()[id];
  if (!a.foralls.empty()) return std::nullopt;
  Conds rest;
  std::vector<int> comps;
  if (!absorb(next, post, rest, comps)) return std::nullopt;
  if (!automatic_.empty() &&
      !regress_closure(s, apply(task_, id, s, &cache_), effect_atoms_[id], rest, comps))
    return std::nullopt;
  Conds w;
  std::vector<const std::vector<Effect>*> fired{&a.effects};
  for (const auto& ce : a.conditional) {
    bool on = true;
    for (const auto& q : ce.condition) {
      if (q.is_extern()) return std::nullopt;
      if (holds(task_, q, s, &cache_)) {
        w.push_back(q);
      } else {
        w.push_back(*q.negation());
        on = false;
      }
    }
    if (on) fired.push_back(&ce.effects);
  }
  std::unordered_set<AtomId> atoms;
  std::unordered_map<TermId, bool> terms;  // term -> set by kSetValue
  for (const auto* l : fired)
    for (const auto& e : *l) {
      if (e.on_atom())
        atoms.insert(e.id);
      else
        terms[e.id] = terms[e.id] || e.kind == EffectKind::kSetValue;
    }
  for (const auto& c : rest) {
    if (c.is_atom_query() && atoms.count(c.id)) {
      exact_atom(c.id, s, false, w);
    } else if (c.is_term_query() && terms.count(c.id)) {
      if (terms[c.id]) continue;  // the value is set: the condition follows from the step
      if (s.value(c.id) == kNoObject) return std::nullopt;
      w.push_back(Condition::k_eq(c.id, s.value(c.id)));
    } else {
      w.push_back(c);
    }
  }
  for (const auto& c : a.pre) {
    if (!c.is_extern()) {
      w.push_back(c);
      continue;
    }
    const auto& fp = cache_.footprint(c.id);
    if (!fp) return std::nullopt;
    for (AtomId x : fp->atoms) exact_atom(x, s, true, w);
    for (TermId t : fp->terms) {
      if (s.value(t) != kNoObject)
        w.push_back(Condition::k_eq(t, s.value(t)));
      else if (s.kv(t))
        return std::nullopt;
      else
        w.push_back(Condition::not_kv(t));
    }
  }
  return make_cond(std::move(w), std::move(comps), s);
}

// `s`: the state of the branch; `st_t` / `st_f`: its outcomes (null when impossible).
std::optional<ReuseCond> Planner::branch_w(AtomId p, int t, int f, const KnowledgeState& s,
                                           const KnowledgeState* st_t, const KnowledgeState* st_f) {
  Conds w{Condition::kw(p)};
  std::vector<int> comps;
  // Which outcomes are possible depends only on p's component (pinned here).
  const int cp = comp_of_atom_[p];
  if (cp >= 0) comps.push_back(cp);
  for (auto [c, st, value] : {std::tuple{t, st_t, true}, std::tuple{f, st_f, false}}) {
    if (c < 0 || st == nullptr) {
      if (cp < 0) return std::nullopt;
      continue;
    }
    Conds rest;
    if (!absorb(c, *st, rest, comps)) return std::nullopt;
    if (!automatic_.empty()) {
      auto pre = branch(task_, s, p, value);
      if (!pre || !regress_closure(s, *pre, std::span<const AtomId>(&p, 1), rest, comps))
        return std::nullopt;
    }
    for (const auto& x : rest)
      if (!(x.is_atom_query() && x.id == p)) w.push_back(x);
  }
  return make_cond(std::move(w), std::move(comps), s);
}

// holds_all, moving the query that fails to the front: the states one search asks about are
// alike, so the query that rejected a candidate for one state mostly rejects it for the next
// at the first test (the order of a conjunction is free).
bool Planner::holds_first_failing_first(Conds& w, const KnowledgeState& s) {
  for (size_t i = 0; i < w.size(); ++i)
    if (!holds(task_, w[i], s, &cache_)) {
      if (i > 0) std::swap(w[0], w[i]);
      return false;
    }
  return true;
}

// The newest plan node whose condition holds in `s`, or -1. Candidates are looked up by the
// hash of the components their condition pins (reuse_index_), not scanned: a scan of every node
// made the search quadratic in the plan's size (colorballs-04-4: 70 % of the time in
// comps_match, the 60 s limit; with the index 9.8 s, the same search).
int Planner::find_reuse(const KnowledgeState& s) {
  std::vector<uint64_t> hashes;
  for (size_t c = 0; c < comp_atoms_.size(); ++c)
    hashes.push_back(comp_hash(s, static_cast<int>(c)));
  std::array<uint64_t, ReuseCond::kBloomWords> known_true{};
  for (int k = 0; 64 * k < s.num_atoms(); ++k)
    known_true[k % ReuseCond::kBloomWords] |= s.known_true_word(k);
  auto may_hold = [&](const ReuseCond& r) {
    for (size_t k = 0; k < known_true.size(); ++k)
      if ((r.known_true[k] & ~known_true[k]) != 0) return false;
    return true;
  };
  int best = -1;
  for (const auto& [comps, buckets] : reuse_index_) {
    const uint64_t key =
        components_key(comps, [&](size_t k) { return hashes[static_cast<size_t>(comps[k])]; });
    auto bucket = buckets.find(key);
    if (bucket == buckets.end()) continue;
    for (const auto& [anchor, ids] : bucket->second) {
      if (anchor >= 0 && s.kf(anchor) != Truth::kTrue) continue;
      for (auto it = ids.rbegin(); it != ids.rend() && *it > best; ++it) {
        ReuseCond& r = *w_[*it];
        if (may_hold(r) && comps_match(r, s, &hashes) && holds_first_failing_first(r.w, s)) {
          best = *it;
          break;
        }
      }
    }
  }
  return best;
}

}  // namespace kvp::knowledge::planner_internal
