#include "knowledge/task.h"

#include <fmt/format.h>

#include <stdexcept>

#include "knowledge/semantics.h"
#include "knowledge/state.h"

namespace kvp::knowledge {

std::optional<Condition> Condition::negation() const {
  auto with = [&](CondKind k) { return Condition{k, id, value}; };
  switch (kind) {
    case CondKind::kK:
      return with(CondKind::kNotK);
    case CondKind::kNotK:
      return with(CondKind::kK);
    case CondKind::kKNot:
      return with(CondKind::kNotKNot);
    case CondKind::kNotKNot:
      return with(CondKind::kKNot);
    case CondKind::kKw:
      return with(CondKind::kNotKw);
    case CondKind::kNotKw:
      return with(CondKind::kKw);
    case CondKind::kKEq:
      return with(CondKind::kNotKEq);
    case CondKind::kNotKEq:
      return with(CondKind::kKEq);
    case CondKind::kKv:
      return with(CondKind::kNotKv);
    case CondKind::kNotKv:
      return with(CondKind::kKv);
    default:
      return std::nullopt;
  }
}

namespace {
std::string args_text(const Task& t, const std::vector<ObjectId>& args) {
  if (args.empty()) return "";
  std::string s = "(";
  for (size_t i = 0; i < args.size(); ++i) {
    if (i) s += ", ";
    s += t.object_name(args[i]);
  }
  return s + ")";
}
}  // namespace

std::string Task::object_name(ObjectId o) const {
  if (o < 0 || o >= static_cast<ObjectId>(objects_.size())) return "?";
  return objects_[o].name;
}
std::string Task::atom_name(AtomId a) const {
  return atoms_[a].predicate + args_text(*this, atoms_[a].args);
}
std::string Task::term_name(TermId t) const {
  return terms_[t].function + args_text(*this, terms_[t].args);
}
std::string Task::extern_name(ExternAtomId e) const {
  return externs_[e].name + args_text(*this, externs_[e].args);
}
std::string Task::action_name(ActionId a) const {
  const GroundAction& g = actions_[a];
  std::string s = g.name + "(";
  for (size_t i = 0; i < g.args.size(); ++i) {
    if (i) s += ", ";
    s += object_name(g.args[i]);
  }
  return s + ")";
}

std::string Task::condition_name(const Condition& c) const {
  switch (c.kind) {
    case CondKind::kK:
      return fmt::format("K({})", atom_name(c.id));
    case CondKind::kKNot:
      return fmt::format("K(!{})", atom_name(c.id));
    case CondKind::kNotK:
      return fmt::format("!K({})", atom_name(c.id));
    case CondKind::kNotKNot:
      return fmt::format("!K(!{})", atom_name(c.id));
    case CondKind::kKw:
      return fmt::format("Kw({})", atom_name(c.id));
    case CondKind::kNotKw:
      return fmt::format("!Kw({})", atom_name(c.id));
    case CondKind::kKEq:
      return fmt::format("K({} = {})", term_name(c.id), object_name(c.value));
    case CondKind::kNotKEq:
      return fmt::format("!K({} = {})", term_name(c.id), object_name(c.value));
    case CondKind::kKv:
      return fmt::format("Kv({})", term_name(c.id));
    case CondKind::kNotKv:
      return fmt::format("!Kv({})", term_name(c.id));
    case CondKind::kExtern:
      return fmt::format("extern({})", extern_name(c.id));
    case CondKind::kExternStar:
      return fmt::format("extern*({})", extern_name(c.id));
    case CondKind::kFalse:
      return "false";
  }
  return "?";
}

std::string Task::effect_name(const Effect& e) const {
  switch (e.kind) {
    case EffectKind::kAddKf:
      return fmt::format("add(Kf, {})", atom_name(e.id));
    case EffectKind::kAddKfNot:
      return fmt::format("add(Kf, !{})", atom_name(e.id));
    case EffectKind::kDelKf:
      return fmt::format("del(Kf, {})", atom_name(e.id));
    case EffectKind::kDelKfNot:
      return fmt::format("del(Kf, !{})", atom_name(e.id));
    case EffectKind::kSetValue:
      return fmt::format("add(Kf, {} = {})", term_name(e.id), object_name(e.value));
    case EffectKind::kDelValue:
      return fmt::format("del(Kf, {} = {})", term_name(e.id), object_name(e.value));
    case EffectKind::kAddKw:
      return fmt::format("add(Kw, {})", atom_name(e.id));
    case EffectKind::kDelKw:
      return fmt::format("del(Kw, {})", atom_name(e.id));
    case EffectKind::kAddKv:
      return fmt::format("add(Kv, {})", term_name(e.id));
    case EffectKind::kDelKv:
      return fmt::format("del(Kv, {})", term_name(e.id));
  }
  return "?";
}

KnowledgeState Task::initial_state() const {
  KnowledgeState s(num_atoms(), num_terms(), static_cast<int>(kx_.size()));
  for (auto [a, v] : init_.kf_atoms) s.set_kf(a, v ? Truth::kTrue : Truth::kFalse);
  for (auto [t, v] : init_.kf_values) s.set_value(t, v);
  for (AtomId a : init_.kw)
    if (s.kf(a) == Truth::kUnknown) s.set_kw(a, true);
  for (TermId t : init_.kv)
    if (s.value(t) == kNoObject) s.set_kv(t, true);
  for (int i = 0; i < static_cast<int>(kx_.size()); ++i) s.set_kx_active(i, true);
  apply_kx_inference(*this, s);
  return s;
}

std::string TaskBuilder::key(const std::string& name, const std::vector<ObjectId>& args) {
  std::string k = name;
  for (ObjectId a : args) {
    k += '\x1f';
    k += std::to_string(a);
  }
  return k;
}

TypeId TaskBuilder::add_type(const std::string& name) {
  auto [it, fresh] = type_ids_.try_emplace(name, static_cast<TypeId>(task_.types_.size()));
  if (fresh) task_.types_.push_back(name);
  return it->second;
}
std::optional<TypeId> TaskBuilder::find_type(const std::string& name) const {
  auto it = type_ids_.find(name);
  if (it == type_ids_.end()) return std::nullopt;
  return it->second;
}
ObjectId TaskBuilder::add_object(const std::string& name, TypeId type) {
  auto [it, fresh] = object_ids_.try_emplace(name, static_cast<ObjectId>(task_.objects_.size()));
  if (fresh) task_.objects_.push_back(Object{name, type, std::nullopt});
  return it->second;
}
std::optional<ObjectId> TaskBuilder::find_object(const std::string& name) const {
  auto it = object_ids_.find(name);
  if (it == object_ids_.end()) return std::nullopt;
  return it->second;
}
ObjectId TaskBuilder::runtime_variable(TermId t) {
  auto it = runtime_ids_.find(t);
  if (it != runtime_ids_.end()) return it->second;
  ObjectId id = static_cast<ObjectId>(task_.objects_.size());
  std::string name = "[" + task_.term_name(t) + "]";
  task_.objects_.push_back(Object{name, task_.terms_[t].value_type, t});
  object_ids_.emplace(name, id);
  runtime_ids_.emplace(t, id);
  return id;
}
AtomId TaskBuilder::atom(const std::string& predicate, const std::vector<ObjectId>& args) {
  auto [it, fresh] =
      atom_ids_.try_emplace(key(predicate, args), static_cast<AtomId>(task_.atoms_.size()));
  if (fresh) task_.atoms_.push_back(GroundAtom{predicate, args});
  return it->second;
}
std::optional<AtomId> TaskBuilder::find_atom(const std::string& predicate,
                                             const std::vector<ObjectId>& args) const {
  auto it = atom_ids_.find(key(predicate, args));
  if (it == atom_ids_.end()) return std::nullopt;
  return it->second;
}
TermId TaskBuilder::term(const std::string& function, const std::vector<ObjectId>& args,
                         TypeId value_type) {
  auto [it, fresh] =
      term_ids_.try_emplace(key(function, args), static_cast<TermId>(task_.terms_.size()));
  if (fresh)
    task_.terms_.push_back(GroundTerm{function, args, value_type});
  else if (task_.terms_[it->second].value_type < 0)
    task_.terms_[it->second].value_type = value_type;
  return it->second;
}
std::optional<TermId> TaskBuilder::find_term(const std::string& function,
                                             const std::vector<ObjectId>& args) const {
  auto it = term_ids_.find(key(function, args));
  if (it == term_ids_.end()) return std::nullopt;
  return it->second;
}
ExternAtomId TaskBuilder::extern_atom(const std::string& name, const std::vector<ObjectId>& args) {
  auto [it, fresh] =
      extern_ids_.try_emplace(key(name, args), static_cast<ExternAtomId>(task_.externs_.size()));
  if (fresh) task_.externs_.push_back(GroundExternAtom{name, args});
  return it->second;
}
ActionId TaskBuilder::add_action(GroundAction action) {
  task_.actions_.push_back(std::move(action));
  return static_cast<ActionId>(task_.actions_.size() - 1);
}

Task TaskBuilder::build() && {
  // Ids referenced by actions, goal and init must exist: a front end bug, not bad input.
  auto check = [&](const Condition& c) {
    if (c.is_atom_query() && (c.id < 0 || c.id >= task_.num_atoms()))
      throw std::logic_error("TaskBuilder: condition refers to an unknown atom");
    if (c.is_term_query() && (c.id < 0 || c.id >= task_.num_terms()))
      throw std::logic_error("TaskBuilder: condition refers to an unknown term");
    if (c.is_extern() && (c.id < 0 || c.id >= static_cast<int>(task_.externs_.size())))
      throw std::logic_error("TaskBuilder: condition refers to an unknown extern atom");
  };
  for (const auto& a : task_.actions_) {
    for (const auto& c : a.pre) check(c);
    for (const auto& i : a.foralls) {
      for (const auto& c : i.antecedent) check(c);
      for (const auto& c : i.consequent) check(c);
    }
  }
  for (const auto& c : task_.goal_) check(c);
  task_.kx_of_atom_.assign(task_.atoms_.size(), {});
  for (int i = 0; i < static_cast<int>(task_.kx_.size()); ++i)
    for (auto [a, pos] : task_.kx_[i].literals) {
      (void)pos;
      task_.kx_of_atom_[a].push_back(i);
    }
  return std::move(task_);
}

}  // namespace kvp::knowledge
