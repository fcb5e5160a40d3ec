// The translation's entry point: to_knowledge_task() and the driver Translator::run().
#include "knowledge/pddl/translate.h"

#include <fmt/core.h>

#include <unordered_map>

#include "knowledge/pddl/translate_internal.h"

namespace kvp::pddl {
namespace translate_detail {

std::expected<std::vector<kn::Condition>, Error> Translator::conjunction(const GroundFormula& f,
                                                                         const std::string& what,
                                                                         const Error& where) const {
  std::vector<kn::Condition> out;
  if (f.kind == GroundFormula::Kind::kFalse)
    return std::vector<kn::Condition>{kn::Condition::never()};
  if (!f.is_conjunction_of_literals()) {
    Error e = where;
    e.message = fmt::format(
        "{} is not a conjunction of literals; the knowledge level has no disjunctive queries",
        what);
    return std::unexpected(std::move(e));
  }
  std::vector<GroundLiteral> lits;
  f.collect_literals(lits);
  for (const GroundLiteral& l : lits) out.push_back(k_of(l, atom_));
  return out;
}
std::expected<Translation, Error> Translator::run() {
  b_.set_name(t_.problem_name);
  std::unordered_map<std::string, kn::TypeId> types;
  for (const GroundObject& o : t_.objects) {
    auto it = types.find(o.type);
    if (it == types.end()) it = types.emplace(o.type, b_.add_type(o.type)).first;
    b_.add_object(o.name, it->second);
  }
  for (const GroundAtomParts& p : t_.atoms) {
    std::vector<kn::ObjectId> args;
    for (const std::string& a : p.args) args.push_back(*b_.find_object(a));
    atom_.push_back(b_.atom(p.predicate, args));
  }
  changes_.assign(t_.num_atoms(), false);
  for (const GroundAction& g : t_.actions) {
    for (const GroundEffect& e : g.effects) {
      for (const auto* list : {&e.add, &e.del}) {
        for (int atom : *list) changes_[static_cast<std::size_t>(atom)] = true;
      }
    }
  }
  sensed_.assign(t_.num_atoms(), false);
  for (const GroundAction& g : t_.actions) {
    if (g.observe) sensed_[static_cast<std::size_t>(*g.observe)] = true;
  }
  known_init_.assign(t_.num_atoms(), false);
  init_value_.assign(t_.num_atoms(), false);
  for (int a : t_.init_true) {
    known_init_[static_cast<std::size_t>(a)] = true;
    init_value_[static_cast<std::size_t>(a)] = true;
  }
  std::vector<bool> unknown(t_.num_atoms(), false);
  for (int a : t_.unknown) unknown[static_cast<std::size_t>(a)] = true;
  for (std::size_t a = 0; a < t_.num_atoms(); ++a) {
    if (!unknown[a]) known_init_[a] = true;  // not mentioned as uncertain: known (true/false)
  }
  if (auto c = clauses(); !c) return std::unexpected(c.error());
  analyse_unknown();
  for (std::size_t a = 0; a < t_.num_atoms(); ++a) {
    if (known_init_[a]) b_.init_atom(atom_[a], init_value_[a]);
  }
  exactly_one_sets();
  if (options_.observation_links) find_links();
  std::size_t useless = 0;
  for (std::size_t i = 0; i < t_.actions.size(); ++i) {
    if (knowledge_noop(t_.actions[i])) {
      ++useless;
      continue;
    }
    if (auto r = action(i); !r) return std::unexpected(r.error());
  }
  if (useless > 0) {
    out_.notes.push_back(fmt::format(
        "{} actions left out: no effect, and sensing (if at all) an atom that is always known",
        useless));
  }
  propagation_actions();
  if (approximated_effects_ > 0) {
    out_.notes.push_back(fmt::format(
        "{} conditional effects whose condition may be unknown approximated by knowledge loss "
        "(sound, incomplete; first in {})",
        approximated_effects_, first_approximated_));
    out_.incomplete.push_back(
        fmt::format("{} conditional effects approximated by knowledge loss (first in {})",
                    approximated_effects_, first_approximated_));
  }
  auto goal = conjunction(t_.goal, "the goal", error(t_.goal_where, ""));
  if (!goal) return std::unexpected(goal.error());
  for (const kn::Condition& c : *goal) b_.add_goal(c);
  out_.atom_of = atom_;
  out_.task = std::move(b_).build();
  return std::move(out_);
}

}  // namespace translate_detail

std::expected<Translation, Error> to_knowledge_task(const GroundTask& task,
                                                    const TranslateOptions& options) {
  return translate_detail::Translator(task, options).run();
}

}  // namespace kvp::pddl
