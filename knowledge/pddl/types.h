#pragma once
/// @file
/// The type hierarchy of a domain (`object` is the implicit root).

#include <string>
#include <unordered_map>
#include <vector>

#include "knowledge/pddl/ast.h"

namespace kvp::pddl {

/// Parent links of every declared type. A parent named in `(:types a - p)` but not declared
/// itself is taken as declared with parent `object` (the usual PDDL convention).
/// Immutable after construction; safe to share between threads for reading.
class TypeHierarchy {
 public:
  explicit TypeHierarchy(const Domain& domain);

  /// True for declared types, and for every name when the domain has no `:types` section.
  [[nodiscard]] bool defined(const std::string& type) const {
    return implicit_types_ || parent_.contains(type);
  }
  /// True when `sub` equals `super` or descends from it. Undeclared names count as direct
  /// subtypes of `object`.
  [[nodiscard]] bool is_subtype(const std::string& sub, const std::string& super) const;
  /// True when one type is a subtype of the other, i.e. some object may have both.
  [[nodiscard]] bool compatible(const std::string& a, const std::string& b) const {
    return is_subtype(a, b) || is_subtype(b, a);
  }
  /// Name of a type on a cycle, or empty when the hierarchy is acyclic.
  [[nodiscard]] std::string cycle() const;

 private:
  std::unordered_map<std::string, std::string> parent_;  // "object" maps to ""
  bool implicit_types_ = false;
};

}  // namespace kvp::pddl
