// Translation of the :init clauses: known literals, Kx sets, implied clauses, unit propagation.
#include "knowledge/pddl/translate_internal.h"

#include <fmt/core.h>

#include <algorithm>
#include <set>

namespace kvp::pddl::translate_detail {

std::expected<void, Error> Translator::clauses() {
  std::set<std::pair<int, int>> binary;
  for (const auto& c : t_.clauses) {
    if (c.size() == 2) {
      const int x = literal_code(c[0]), y = literal_code(c[1]);
      binary.emplace(std::min(x, y), std::max(x, y));
    }
  }
  auto exclusive = [&](const GroundLiteral& a, const GroundLiteral& b) {
    const int x = literal_code(negate(a)), y = literal_code(negate(b));
    return binary.contains({std::min(x, y), std::max(x, y)});
  };
  // Exactly-one sets known so far (oneofs, then Kx sets made from clauses), to recognise the
  // clauses they imply. Exactly one of {x, y} is also exactly one of {not x, not y}.
  std::vector<std::set<int>> exactly_one;
  auto add_exactly_one = [&](const std::vector<GroundLiteral>& lits) {
    std::set<int> set;
    for (const GroundLiteral& l : lits) set.insert(literal_code(l));
    exactly_one.push_back(set);
    if (lits.size() == 2) {
      exactly_one.push_back({literal_code(negate(lits[0])), literal_code(negate(lits[1]))});
    }
  };
  for (const auto& o : t_.oneof) add_exactly_one(o);
  auto implied_by_exactly_one = [&](const std::vector<GroundLiteral>& c) {
    std::set<int> lits;
    for (const GroundLiteral& l : c) lits.insert(literal_code(l));
    for (const auto& set : exactly_one) {
      // "at least one of" a superset of the set's literals is implied by it ...
      if (std::includes(lits.begin(), lits.end(), set.begin(), set.end())) return true;
      // ... and so is "not both" of two of its literals.
      if (c.size() == 2 && set.contains(literal_code(negate(c[0]))) &&
          set.contains(literal_code(negate(c[1])))) {
        return true;
      }
    }
    return false;
  };
  std::vector<bool> used(t_.clauses.size(), false);
  std::size_t as_kx = 0, as_known = 0, implied = 0;
  for (std::size_t i = 0; i < t_.clauses.size(); ++i) {
    const auto& c = t_.clauses[i];
    if (c.size() == 1) {
      const auto a = static_cast<std::size_t>(c[0].atom);
      if (known_init_[a] && init_value_[a] != c[0].positive) {
        return std::unexpected(error(
            t_.clause_where[i],
            fmt::format("the :init clause {} is false in every initial state (each literal is "
                        "known false)",
                        clause_text(c))));
      }
      known_init_[a] = true;
      init_value_[a] = c[0].positive;
      used[i] = true;
      ++as_known;
      continue;
    }
    if (implied_by_exactly_one(c)) {
      used[i] = true;
      ++implied;
      continue;
    }
    bool pairwise = true;
    for (std::size_t x = 0; x < c.size() && pairwise; ++x) {
      for (std::size_t y = x + 1; y < c.size() && pairwise; ++y) pairwise = exclusive(c[x], c[y]);
    }
    if (!pairwise) continue;
    extra_kx_.push_back(c);
    add_exactly_one(c);
    used[i] = true;
    ++as_kx;
  }
  // Binary "not both" clauses seen before the Kx set that implies them.
  for (std::size_t i = 0; i < t_.clauses.size(); ++i) {
    if (!used[i] && implied_by_exactly_one(t_.clauses[i])) {
      used[i] = true;
      ++implied;
    }
  }
  if (as_kx + as_known + implied > 0) {
    out_.notes.push_back(fmt::format(
        "{} :init clauses expressed exactly: {} as Kx sets, {} as known literals, {} implied "
        "by oneof/Kx",
        as_kx + as_known + implied, as_kx, as_known, implied));
  }
  // Unit propagation of the remaining clauses over the known initial literals (sound for any
  // clause: they all hold initially): satisfied clauses are redundant, a clause with one
  // literal left fixes it, a clause with none left contradicts :init.
  auto lit_value = [&](const GroundLiteral& l) -> int {  // 1 true, 0 false, -1 unknown
    const auto a = static_cast<std::size_t>(l.atom);
    if (!known_init_[a]) return -1;
    return init_value_[a] == l.positive ? 1 : 0;
  };
  std::size_t unit_propagated = 0, satisfied = 0;
  for (bool changed = true; changed;) {
    changed = false;
    for (std::size_t i = 0; i < t_.clauses.size(); ++i) {
      if (used[i]) continue;
      int open = 0;
      const GroundLiteral* last = nullptr;
      bool sat = false;
      for (const GroundLiteral& l : t_.clauses[i]) {
        const int v = lit_value(l);
        if (v == 1) sat = true;
        if (v == -1) {
          ++open;
          last = &l;
        }
      }
      if (sat) {
        used[i] = true;
        ++satisfied;
        continue;
      }
      if (open == 0) {
        return std::unexpected(error(
            t_.clause_where[i],
            fmt::format("the :init clause {} is false in every initial state (each literal is "
                        "known false)",
                        clause_text(t_.clauses[i]))));
      }
      if (open == 1) {
        known_init_[static_cast<std::size_t>(last->atom)] = true;
        init_value_[static_cast<std::size_t>(last->atom)] = last->positive;
        used[i] = true;
        changed = true;
        ++unit_propagated;
      }
    }
  }
  if (unit_propagated + satisfied > 0) {
    out_.notes.push_back(fmt::format(
        "{} :init clauses decided by unit propagation over the known literals: {} fixed a "
        "literal, {} already satisfied",
        unit_propagated + satisfied, unit_propagated, satisfied));
  }
  // A clause over atoms that some effect changes may stop holding after an action, so it
  // cannot be kept as a constraint of every state.
  const std::vector<bool>& changes = changes_;
  std::size_t left = 0, first = 0, fluent = 0, first_fluent = 0;
  for (std::size_t i = 0; i < t_.clauses.size(); ++i) {
    if (used[i]) continue;
    if (left++ == 0) first = i;
    bool is_static = true;
    for (const GroundLiteral& l : t_.clauses[i]) {
      is_static = is_static && !changes[static_cast<std::size_t>(l.atom)];
    }
    if (!is_static && fluent++ == 0) first_fluent = i;
  }
  if (left == 0) return {};
  if (options_.clauses == TranslateOptions::Clauses::kReject) {
    return std::unexpected(error(
        t_.clause_where[first],
        fmt::format("{} of the {} :init clauses are general disjunctions, which the knowledge "
                    "level cannot express (first: {}); rerun with clauses propagated (static "
                    "clauses) or weakened (dropped: sound, incomplete)",
                    left, t_.clauses.size(), clause_text(t_.clauses[first]))));
  }
  if (fluent > 0 && options_.clauses == TranslateOptions::Clauses::kPropagate) {
    return std::unexpected(error(
        t_.clause_where[first_fluent],
        fmt::format("{} of the {} :init clauses are general disjunctions over atoms that "
                    "actions change (first: {}); only clauses over static atoms can be kept as "
                    "constraints; rerun with clauses weakened to drop them (sound, incomplete)",
                    fluent, t_.clauses.size(), clause_text(t_.clauses[first_fluent]))));
  }
  std::size_t dropped = 0;
  for (std::size_t i = 0; i < t_.clauses.size(); ++i) {
    if (used[i]) continue;
    bool is_static = true;
    for (const GroundLiteral& l : t_.clauses[i]) {
      is_static = is_static && !changes[static_cast<std::size_t>(l.atom)];
    }
    if (is_static) {
      propagated_.push_back(i);
    } else {
      ++dropped;
    }
  }
  if (dropped > 0) {
    const Location w = t_.clause_where[first_fluent];
    out_.notes.push_back(fmt::format(
        "{} :init clauses over changing atoms dropped (weakened: sound, incomplete), first {} "
        "at {}:{}:{}",
        dropped, clause_text(t_.clauses[first_fluent]), t_.problem_file, w.line, w.column));
    out_.incomplete.push_back(
        fmt::format("{} :init clauses over changing atoms dropped (weakened)", dropped));
  }
  return {};
}

}  // namespace kvp::pddl::translate_detail
