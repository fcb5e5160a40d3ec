// Building the ground task: task atoms, simplified ground formulas, the initial atoms.
#include "knowledge/pddl/grounder_internal.h"

namespace kvp::pddl::grounder_detail {

int Grounder::task_atom(int id) {
  AtomInfo& a = atoms_[id];
  if (a.task_id >= 0) return a.task_id;
  a.task_id = static_cast<int>(task_.atom_names.size());
  std::string name = "(" + predicate_names_[a.key[0]];
  for (std::size_t k = 1; k < a.key.size(); ++k) name += " " + object_names_[a.key[k]];
  task_.atom_names.push_back(name + ")");
  GroundAtomParts parts{predicate_names_[a.key[0]], {}};
  for (std::size_t k = 1; k < a.key.size(); ++k) parts.args.push_back(object_names_[a.key[k]]);
  task_.atoms.push_back(std::move(parts));
  return a.task_id;
}

GroundFormula Grounder::literal(const std::vector<int>& key, bool positive) {
  GroundFormula f;
  auto id = find_atom(key);
  const bool fixed = !fluent_[key[0]] && !(id && atoms_[*id].uncertain);
  const bool never = fluent_[key[0]] && !(id && atoms_[*id].possible);
  if (fixed || never) {
    const bool value = fixed ? (id && atoms_[*id].init_true) : false;
    f.kind = value == positive ? GroundFormula::Kind::kTrue : GroundFormula::Kind::kFalse;
    return f;
  }
  f.kind = GroundFormula::Kind::kLiteral;
  f.literal = GroundLiteral{task_atom(*id), positive};
  return f;
}

GroundFormula Grounder::simplify_formula(const CFormula& f, const std::vector<int>& binding,
                                         bool negated) {
  using K = GroundFormula::Kind;
  GroundFormula out;
  switch (f.kind) {
    case Formula::Kind::kTrue:
      out.kind = negated ? K::kFalse : K::kTrue;
      return out;
    case Formula::Kind::kAtom:
      if (f.atom.predicate < 0) {
        const auto value = [&](const STerm& t) { return t.variable ? binding[t.id] : t.id; };
        const bool equal = value(f.atom.args[0]) == value(f.atom.args[1]);
        out.kind = equal != negated ? K::kTrue : K::kFalse;
        return out;
      }
      return literal(ground_key(f.atom, binding), !negated);
    case Formula::Kind::kNot:
      return simplify_formula(f.children[0], binding, !negated);
    case Formula::Kind::kImply:
    case Formula::Kind::kAnd:
    case Formula::Kind::kOr: {
      std::vector<GroundFormula> parts;
      bool conjunctive;
      if (f.kind == Formula::Kind::kImply) {
        conjunctive = negated;  // not(a -> b) == a and not b ; (a -> b) == not a or b
        parts.push_back(simplify_formula(f.children[0], binding, !negated));
        parts.push_back(simplify_formula(f.children[1], binding, negated));
      } else {
        conjunctive = (f.kind == Formula::Kind::kAnd) != negated;
        for (const CFormula& c : f.children) parts.push_back(simplify_formula(c, binding, negated));
      }
      const K absorbing = conjunctive ? K::kFalse : K::kTrue;
      const K neutral = conjunctive ? K::kTrue : K::kFalse;
      const K self = conjunctive ? K::kAnd : K::kOr;
      out.kind = self;
      for (GroundFormula& p : parts) {
        if (p.kind == absorbing) {
          GroundFormula a;
          a.kind = absorbing;
          return a;
        }
        if (p.kind == neutral) continue;
        if (p.kind == self) {  // flatten nested and/and, or/or
          for (GroundFormula& g : p.children) out.children.push_back(std::move(g));
        } else {
          out.children.push_back(std::move(p));
        }
      }
      if (out.children.empty()) {
        out.kind = neutral;
      } else if (out.children.size() == 1) {
        GroundFormula single = std::move(out.children[0]);
        return single;
      }
      return out;
    }
  }
  return out;
}

void Grounder::build_init() {
  // Known literals first: they fix an atom even if it is also listed as unknown.
  for (const InitElement& e : in_.problem.init) {
    if (e.kind != InitElement::Kind::kLiteral) continue;
    const Literal& l = e.literals[0];
    CAtom a = compile_atom(l.atom, {});
    AtomInfo& info = atoms_[intern_atom(ground_key(a, {}))];
    (l.positive ? info.init_true : info.init_false) = true;
  }
  for (const InitElement& e : in_.problem.init) {
    if (e.kind == InitElement::Kind::kLiteral) continue;
    for (const Literal& l : e.literals) {
      AtomInfo& info = atoms_[intern_atom(ground_key(compile_atom(l.atom, {}), {}))];
      if (!info.init_true && !info.init_false) info.uncertain = true;
    }
  }
  for (std::size_t id = 0; id < atoms_.size(); ++id) {
    if (atoms_[id].init_true || atoms_[id].uncertain) add_possible(static_cast<int>(id));
  }
}

}  // namespace kvp::pddl::grounder_detail
