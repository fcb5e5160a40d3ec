#include "knowledge/pddl/checker.h"

#include <fmt/core.h>

#include <string>
#include <unordered_map>

#include "knowledge/pddl/types.h"

namespace kvp::pddl {
namespace {

using Status = std::expected<void, Error>;
using NameTypes = std::unordered_map<std::string, std::string>;

class Checker {
 public:
  Checker(const Domain& domain, const std::string& file)
      : domain_(domain), types_(domain), file_(file) {
    for (const PredicateDecl& p : domain.predicates) predicates_.emplace(p.name, &p);
  }

  Status domain();
  Status problem(const Problem& problem, CheckReport& report);

 private:
  Error error(Location where, std::string message) const {
    return make_error(file_, where, std::move(message));
  }
  Status type_defined(const std::string& type, Location where) const {
    if (types_.defined(type)) return {};
    return std::unexpected(error(where, fmt::format("undefined type '{}'", type)));
  }
  Status typed_names(const std::vector<TypedName>& names, const char* what, NameTypes& out) const;
  Status atom(const Atom& a, const NameTypes& vars, bool ground) const;
  Status formula(const Formula& f, const NameTypes& vars, bool ground) const;
  Status effect(const Effect& e, const NameTypes& vars) const;

  const Domain& domain_;
  TypeHierarchy types_;
  std::string file_;
  std::unordered_map<std::string, const PredicateDecl*> predicates_;
  NameTypes objects_;  // constants, then (for a problem) objects
};

Status Checker::typed_names(const std::vector<TypedName>& names, const char* what,
                            NameTypes& out) const {
  for (const TypedName& n : names) {
    if (auto s = type_defined(n.type, n.type_where); !s) return s;
    auto [it, fresh] = out.emplace(n.name, n.type);
    if (!fresh && it->second != n.type) {
      return std::unexpected(error(n.where, fmt::format("{} '{}' declared twice with types '{}' "
                                                        "and '{}'",
                                                        what, n.name, it->second, n.type)));
    }
    if (!fresh && std::string(what) == "parameter") {
      return std::unexpected(error(n.where, fmt::format("parameter '{}' declared twice", n.name)));
    }
  }
  return {};
}

Status Checker::atom(const Atom& a, const NameTypes& vars, bool ground) const {
  const PredicateDecl* decl = nullptr;
  if (a.predicate != "=") {
    auto it = predicates_.find(a.predicate);
    if (it == predicates_.end()) {
      return std::unexpected(error(a.where, fmt::format("undefined predicate '{}'", a.predicate)));
    }
    decl = it->second;
  }
  const std::size_t arity = decl ? decl->params.size() : 2;
  if (a.args.size() != arity) {
    return std::unexpected(
        error(a.where, fmt::format("predicate '{}' takes {} argument{}, got {}", a.predicate, arity,
                                   arity == 1 ? "" : "s", a.args.size())));
  }
  for (std::size_t i = 0; i < a.args.size(); ++i) {
    const Term& t = a.args[i];
    std::string type;
    if (t.is_variable) {
      if (ground) {
        return std::unexpected(
            error(t.where, fmt::format("variable '{}' in a ground formula", t.name)));
      }
      auto v = vars.find(t.name);
      if (v == vars.end()) {
        return std::unexpected(error(t.where, fmt::format("undefined variable '{}'", t.name)));
      }
      type = v->second;
    } else {
      auto o = objects_.find(t.name);
      if (o == objects_.end()) {
        return std::unexpected(error(t.where, fmt::format("undefined object '{}'", t.name)));
      }
      type = o->second;
    }
    if (decl && !types_.compatible(type, decl->params[i].type)) {
      return std::unexpected(
          error(t.where, fmt::format("'{}' has type '{}' but argument {} of '{}' has type '{}'",
                                     t.name, type, i + 1, a.predicate, decl->params[i].type)));
    }
  }
  return {};
}

Status Checker::formula(const Formula& f, const NameTypes& vars, bool ground) const {
  if (f.kind == Formula::Kind::kAtom) return atom(f.atom, vars, ground);
  for (const Formula& c : f.children) {
    if (auto s = formula(c, vars, ground); !s) return s;
  }
  return {};
}

Status Checker::effect(const Effect& e, const NameTypes& vars) const {
  switch (e.kind) {
    case Effect::Kind::kLiteral:
      if (e.literal.atom.predicate == "=") {
        return std::unexpected(error(e.where, "an effect cannot change '='"));
      }
      return atom(e.literal.atom, vars, false);
    case Effect::Kind::kWhen:
      if (auto s = formula(e.condition, vars, false); !s) return s;
      break;
    case Effect::Kind::kAnd:
      break;
  }
  for (const Effect& c : e.children) {
    if (auto s = effect(c, vars); !s) return s;
  }
  return {};
}

Status Checker::domain() {
  if (std::string c = types_.cycle(); !c.empty()) {
    for (const TypeDecl& t : domain_.types) {
      if (t.name == c)
        return std::unexpected(error(t.where, fmt::format("type '{}' is its own "
                                                          "ancestor",
                                                          c)));
    }
    return std::unexpected(error(domain_.where, fmt::format("type '{}' is its own ancestor", c)));
  }
  if (auto s = typed_names(domain_.constants, "constant", objects_); !s) return s;
  std::unordered_map<std::string, Location> seen;
  for (const PredicateDecl& p : domain_.predicates) {
    if (p.name == "=") return std::unexpected(error(p.where, "'=' is built in"));
    if (auto [it, fresh] = seen.emplace(p.name, p.where); !fresh) {
      return std::unexpected(
          error(p.where, fmt::format("predicate '{}' declared twice (first "
                                     "at {}:{})",
                                     p.name, it->second.line, it->second.column)));
    }
    NameTypes params;
    if (auto s = typed_names(p.params, "parameter", params); !s) return s;
  }
  seen.clear();
  for (const Action& a : domain_.actions) {
    if (auto [it, fresh] = seen.emplace(a.name, a.where); !fresh) {
      return std::unexpected(
          error(a.where, fmt::format("action '{}' declared twice (first at "
                                     "{}:{})",
                                     a.name, it->second.line, it->second.column)));
    }
    NameTypes vars;
    if (auto s = typed_names(a.params, "parameter", vars); !s) return s;
    for (const TypedName& p : a.params) {
      if (p.name.empty() || p.name[0] != '?') {
        return std::unexpected(
            error(p.where, fmt::format("parameter '{}' must start with '?'", p.name)));
      }
    }
    if (a.precondition) {
      if (auto s = formula(*a.precondition, vars, false); !s) return s;
    }
    if (a.effect) {
      if (auto s = effect(*a.effect, vars); !s) return s;
    }
    if (a.observe) {
      if (a.observe->predicate == "=") {
        return std::unexpected(error(a.observe->where, "':observe' of '=' is not supported"));
      }
      if (auto s = atom(*a.observe, vars, false); !s) return s;
    }
  }
  return {};
}

Status Checker::problem(const Problem& p, CheckReport& report) {
  if (auto s = typed_names(domain_.constants, "constant", objects_); !s) return s;
  if (!p.domain_name.empty() && p.domain_name != domain_.name) {
    report.warnings.push_back(
        error(p.domain_where, fmt::format("problem names domain '{}' but the domain is '{}'",
                                          p.domain_name, domain_.name)));
  }
  if (auto s = typed_names(p.objects, "object", objects_); !s) return s;
  const NameTypes none;
  for (const InitElement& e : p.init) {
    for (const Literal& l : e.literals) {
      if (l.atom.predicate == "=") {
        return std::unexpected(error(l.where, "'=' cannot appear in :init"));
      }
      if (auto s = atom(l.atom, none, true); !s) return s;
    }
  }
  for (const Literal& l : p.hidden) {
    if (auto s = atom(l.atom, none, true); !s) return s;
  }
  return formula(p.goal, none, true);
}

}  // namespace

std::expected<CheckReport, Error> check_domain(const Domain& domain) {
  Checker c(domain, domain.file);
  if (auto s = c.domain(); !s) return std::unexpected(s.error());
  CheckReport report;
  if (!domain.has_types_section) {
    for (const TypedName& p : domain.constants) {
      if (p.type != "object") {
        report.warnings.push_back(
            make_error(domain.file, domain.where,
                       "the domain has no :types section; type names are taken as "
                       "implicitly declared subtypes of 'object'"));
        break;
      }
    }
  }
  return report;
}

std::expected<CheckReport, Error> check_problem(const Domain& domain, const Problem& problem) {
  Checker c(domain, problem.file);
  CheckReport report;
  if (auto s = c.problem(problem, report); !s) return std::unexpected(s.error());
  return report;
}

}  // namespace kvp::pddl
