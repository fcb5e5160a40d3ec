// Observation links: detecting (when q p) on a sensed p and the effects that track the link.
#include "knowledge/pddl/translate_internal.h"

#include <fmt/core.h>

#include <algorithm>
#include <map>
#include <optional>
#include <set>

namespace kvp::pddl::translate_detail {

void Translator::find_links() {
  std::set<int> sensed;
  for (const GroundAction& g : t_.actions) {
    if (g.observe) sensed.insert(*g.observe);
  }
  auto touches = [](const GroundEffect& e, int atom) {
    return std::find(e.add.begin(), e.add.end(), atom) != e.add.end() ||
           std::find(e.del.begin(), e.del.end(), atom) != e.del.end();
  };
  std::map<std::pair<int, int>, std::size_t> index;
  for (std::size_t ai = 0; ai < t_.actions.size(); ++ai) {
    const GroundAction& g = t_.actions[ai];
    for (std::size_t ei = 0; ei < g.effects.size(); ++ei) {
      const GroundEffect& e = g.effects[ei];
      if (e.condition.kind != GroundFormula::Kind::kLiteral || !e.condition.literal.positive) {
        continue;
      }
      const int q = e.condition.literal.atom;
      for (int p : e.add) {
        if (p == q || !sensed.contains(p)) continue;
        // `(when (not q) (not p))` next to it makes the pair an assignment p := q.
        std::optional<std::size_t> partner;
        for (std::size_t other = 0; other < g.effects.size(); ++other) {
          const GroundEffect& o = g.effects[other];
          if (other != ei && o.condition.kind == GroundFormula::Kind::kLiteral &&
              o.condition.literal.atom == q && !o.condition.literal.positive && o.add.empty() &&
              o.del == std::vector<int>{p}) {
            partner = other;
          }
        }
        // Exact only if nothing else in the action touches p or q.
        bool alone = !touches(e, q) && std::find(e.del.begin(), e.del.end(), p) == e.del.end();
        for (std::size_t other = 0; other < g.effects.size() && alone; ++other) {
          if (other != ei && other != partner &&
              (touches(g.effects[other], p) || touches(g.effects[other], q))) {
            alone = false;
          }
        }
        if (!alone) continue;
        auto [it, fresh] = index.emplace(std::make_pair(p, q), link_info_.size());
        if (fresh) {
          LinkInfo info;
          info.link.observed = p;
          info.link.informed = q;
          info.link.link_atom =
              b_.atom(fmt::format("link[{}={}]", t_.atom_names[static_cast<std::size_t>(p)],
                                  t_.atom_names[static_cast<std::size_t>(q)]),
                      {});
          link_info_.push_back(std::move(info));
        }
        (partner ? link_info_[it->second].assigners : link_info_[it->second].establishers)
            .insert(ai);
      }
    }
  }
  for (LinkInfo& l : link_info_) {
    b_.init_atom(l.link.link_atom, false);
    l.link.establishers.assign(l.establishers.begin(), l.establishers.end());
    l.link.assigners.assign(l.assigners.begin(), l.assigners.end());
    out_.links.push_back(l.link);
  }
  if (!link_info_.empty()) {
    out_.notes.push_back(fmt::format(
        "{} observation links: sensing an atom set by (when q p) on a known-false p also "
        "senses q (first: {} tells {})",
        link_info_.size(), t_.atom_names[static_cast<std::size_t>(link_info_[0].link.observed)],
        t_.atom_names[static_cast<std::size_t>(link_info_[0].link.informed)]));
  }
}

namespace {

bool touches_link_atoms(const GroundAction& g, const ObservationLink& l) {
  for (const GroundEffect& e : g.effects) {
    for (const auto* list : {&e.add, &e.del}) {
      for (int atom : *list) {
        if (atom == l.observed || atom == l.informed) return true;
      }
    }
  }
  return false;
}

}  // namespace

void Translator::link_effects(std::size_t index, kn::GroundAction& a) const {
  const GroundAction& g = t_.actions[index];
  for (const LinkInfo& l : link_info_) {
    const kn::AtomId p = atom_[static_cast<std::size_t>(l.link.observed)];
    const kn::AtomId q = atom_[static_cast<std::size_t>(l.link.informed)];
    if (l.assigners.contains(index)) {
      // p := q whatever p was before.
      a.effects.push_back(kn::Effect::add_kf(l.link.link_atom));
    } else if (l.establishers.contains(index)) {
      // p == q afterwards exactly when p was false before (the effect only ever adds p).
      a.conditional.push_back({{kn::Condition::k_not(p)}, {kn::Effect::add_kf(l.link.link_atom)}});
      a.conditional.push_back(
          {{kn::Condition::not_k_not(p)}, {kn::Effect::add_kf_not(l.link.link_atom)}});
    } else if (touches_link_atoms(g, l.link)) {
      // Any change to p or q (even a conditional one) may break p == q.
      a.effects.push_back(kn::Effect::add_kf_not(l.link.link_atom));
    }
    if (g.observe && *g.observe == l.link.observed && !touches_link_atoms(g, l.link)) {
      a.conditional.push_back({{kn::Condition::k(l.link.link_atom)}, {kn::Effect::add_kw(q)}});
    }
  }
}

}  // namespace kvp::pddl::translate_detail
