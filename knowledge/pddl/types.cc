#include "knowledge/pddl/types.h"

namespace kvp::pddl {

TypeHierarchy::TypeHierarchy(const Domain& domain) {
  implicit_types_ = !domain.has_types_section;
  parent_["object"] = "";
  for (const TypeDecl& t : domain.types) {
    if (t.name == "object") continue;
    parent_[t.name] = t.parent;
  }
  for (const TypeDecl& t : domain.types) {
    if (!parent_.contains(t.parent)) parent_[t.parent] = "object";
  }
}

bool TypeHierarchy::is_subtype(const std::string& sub, const std::string& super) const {
  std::string t = sub;
  // Bounded walk: a cyclic hierarchy is reported by cycle() and must not hang us here.
  for (std::size_t steps = 0; steps <= parent_.size() && !t.empty(); ++steps) {
    if (t == super) return true;
    auto it = parent_.find(t);
    t = it != parent_.end() ? it->second : "object";
  }
  return false;
}

std::string TypeHierarchy::cycle() const {
  for (const auto& [name, parent] : parent_) {
    std::string t = parent;
    for (std::size_t steps = 0; steps <= parent_.size() && !t.empty(); ++steps) {
      if (t == name) return name;
      auto it = parent_.find(t);
      if (it == parent_.end()) break;
      t = it->second;
    }
  }
  return "";
}

}  // namespace kvp::pddl
