// Formula and literal helpers of the translation: DNF, K/maybe conditions, literal codes.
#include "knowledge/pddl/translate_internal.h"

namespace kvp::pddl::translate_detail {

// DNF of a ground formula, or nullopt when it would exceed `limit` terms.
std::optional<Dnf> to_dnf(const GroundFormula& f, std::size_t limit) {
  using K = GroundFormula::Kind;
  switch (f.kind) {
    case K::kTrue:
      return Dnf{Term{}};
    case K::kFalse:
      return Dnf{};
    case K::kLiteral:
      return Dnf{Term{f.literal}};
    case K::kOr: {
      Dnf out;
      for (const GroundFormula& c : f.children) {
        auto d = to_dnf(c, limit);
        if (!d) return std::nullopt;
        out.insert(out.end(), d->begin(), d->end());
        if (out.size() > limit) return std::nullopt;
      }
      return out;
    }
    case K::kAnd: {
      Dnf out{Term{}};
      for (const GroundFormula& c : f.children) {
        auto d = to_dnf(c, limit);
        if (!d) return std::nullopt;
        Dnf next;
        for (const Term& a : out) {
          for (const Term& b : *d) {
            Term t = a;
            t.insert(t.end(), b.begin(), b.end());
            next.push_back(std::move(t));
            if (next.size() > limit) return std::nullopt;
          }
        }
        out = std::move(next);
      }
      return out;
    }
  }
  return std::nullopt;
}

kn::Condition k_of(const GroundLiteral& l, const std::vector<kn::AtomId>& atom) {
  const kn::AtomId a = atom[static_cast<std::size_t>(l.atom)];
  return l.positive ? kn::Condition::k(a) : kn::Condition::k_not(a);
}
// "l may hold": its negation is not known.
kn::Condition maybe_of(const GroundLiteral& l, const std::vector<kn::AtomId>& atom) {
  const kn::AtomId a = atom[static_cast<std::size_t>(l.atom)];
  return l.positive ? kn::Condition::not_k_not(a) : kn::Condition::not_k(a);
}

int literal_code(const GroundLiteral& l) { return 2 * l.atom + (l.positive ? 1 : 0); }
GroundLiteral negate(GroundLiteral l) {
  l.positive = !l.positive;
  return l;
}

}  // namespace kvp::pddl::translate_detail
