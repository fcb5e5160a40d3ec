#include "knowledge/extern_oracle.h"

namespace kvp::knowledge {

const std::optional<StateFootprint>& ExternCache::footprint(ExternAtomId e) {
  auto it = footprints_.find(e);
  if (it == footprints_.end()) it = footprints_.emplace(e, oracle_.footprint(task_, e)).first;
  return it->second;
}

std::string ExternCache::key(ExternAtomId e, const KnowledgeState& s) {
  std::string k(reinterpret_cast<const char*>(&e), sizeof e);
  const auto& fp = footprint(e);
  auto put = [&](int32_t v) { k.append(reinterpret_cast<const char*>(&v), sizeof v); };
  if (fp) {
    for (AtomId a : fp->atoms) put(static_cast<int32_t>(s.kf(a)) | (s.kw(a) ? 4 : 0));
    for (TermId t : fp->terms) {
      put(s.value(t));
      put(s.kv(t) ? 1 : 0);
    }
  } else {
    for (AtomId a = 0; a < s.num_atoms(); ++a)
      put(static_cast<int32_t>(s.kf(a)) | (s.kw(a) ? 4 : 0));
    for (TermId t = 0; t < s.num_terms(); ++t) {
      put(s.value(t));
      put(s.kv(t) ? 1 : 0);
    }
  }
  return k;
}

const ExternResult& ExternCache::evaluate(ExternAtomId e, const KnowledgeState& s) {
  std::string k = key(e, s);
  auto it = results_.find(k);
  if (it != results_.end()) {
    ++hits_;
    return *it->second;
  }
  ++misses_;
  auto r = std::make_unique<ExternResult>(oracle_.evaluate(task_, e, s));
  if (r->value) holds_somewhere_.insert(e);
  return *results_.emplace(std::move(k), std::move(r)).first->second;
}

std::optional<StateFootprint> SymbolicOracle::footprint(const Task&, ExternAtomId e) const {
  StateFootprint fp;
  if (e < static_cast<ExternAtomId>(rules_.by_extern.size()))
    for (const SymbolicRule& r : rules_.by_extern[e])
      for (const Condition& c : r.when) {
        if (c.is_atom_query()) fp.atoms.push_back(c.id);
        if (c.is_term_query()) fp.terms.push_back(c.id);
      }
  return fp;
}

ExternResult SymbolicOracle::evaluate(const Task& task, ExternAtomId e, const KnowledgeState& s) {
  ++evaluations_;
  if (e < static_cast<ExternAtomId>(rules_.by_extern.size()))
    for (const SymbolicRule& r : rules_.by_extern[e])
      if (holds_all(task, r.when, s, nullptr))
        return {r.value, r.payload.empty() ? task.extern_name(e) : r.payload};
  return {rules_.default_value, task.extern_name(e)};
}

}  // namespace kvp::knowledge
