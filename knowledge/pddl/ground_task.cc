#include "knowledge/pddl/ground_task.h"

namespace kvp::pddl {
namespace {

std::string action_key(std::string_view name, const std::vector<std::string>& args) {
  std::string key(name);
  for (const std::string& a : args) {
    key.push_back(' ');
    key += a;
  }
  return key;
}

}  // namespace

bool GroundFormula::holds(const std::vector<bool>& state) const {
  switch (kind) {
    case Kind::kTrue:
      return true;
    case Kind::kFalse:
      return false;
    case Kind::kLiteral:
      return state[static_cast<std::size_t>(literal.atom)] == literal.positive;
    case Kind::kAnd:
      for (const GroundFormula& c : children) {
        if (!c.holds(state)) return false;
      }
      return true;
    case Kind::kOr:
      for (const GroundFormula& c : children) {
        if (c.holds(state)) return true;
      }
      return false;
  }
  return false;
}

bool GroundFormula::is_conjunction_of_literals() const {
  if (kind == Kind::kTrue || kind == Kind::kLiteral) return true;
  if (kind != Kind::kAnd) return false;
  for (const GroundFormula& c : children) {
    if (c.kind != Kind::kLiteral) return false;
  }
  return true;
}

void GroundFormula::collect_literals(std::vector<GroundLiteral>& out) const {
  if (kind == Kind::kLiteral) out.push_back(literal);
  for (const GroundFormula& c : children) c.collect_literals(out);
}

std::string GroundAction::label() const { return "(" + action_key(name, args) + ")"; }

std::optional<std::size_t> GroundTask::find_action(std::string_view name,
                                                   const std::vector<std::string>& args) const {
  auto it = action_index_.find(action_key(name, args));
  if (it == action_index_.end()) return std::nullopt;
  return it->second;
}

std::optional<int> GroundTask::find_atom(std::string_view name) const {
  auto it = atom_index_.find(std::string(name));
  if (it == atom_index_.end()) return std::nullopt;
  return it->second;
}

void GroundTask::build_indices() {
  action_index_.clear();
  atom_index_.clear();
  for (std::size_t i = 0; i < actions.size(); ++i) {
    action_index_.emplace(action_key(actions[i].name, actions[i].args), i);
  }
  for (std::size_t i = 0; i < atom_names.size(); ++i) {
    atom_index_.emplace(atom_names[i], static_cast<int>(i));
  }
}

}  // namespace kvp::pddl
