// compile(), check_domain() and compile_files(); the Compiler's declaration pass and driver.
#include "knowledge/compile.h"

#include <fmt/format.h>

#include <set>

#include "knowledge/compile_internal.h"
#include "knowledge/parser.h"

namespace kvp::knowledge {
namespace compile_internal {

void Compiler::declare_domain() {
  file_ = d_.file;
  for (const auto& [name, loc] : d_.types) {
    if (b_.find_type(name)) fail(loc, fmt::format("type '{}' is declared twice", name));
    b_.add_type(name);
  }
  std::set<std::string> names;
  auto fresh = [&](const std::string& n, ast::Loc loc) {
    if (!names.insert(n).second) fail(loc, fmt::format("'{}' is declared twice", n));
  };
  auto param_types = [&](const std::vector<ast::Param>& ps) {
    std::vector<TypeId> out;
    std::set<std::string> seen;
    for (const auto& p : ps) {
      if (!seen.insert(p.var).second)
        fail(p.loc, fmt::format("parameter '{}' is declared twice", p.var));
      out.push_back(type(p.type, p.type_loc));
    }
    return out;
  };
  for (const auto& p : d_.predicates) {
    fresh(p.name, p.loc);
    preds_[p.name].params = param_types(p.params);
  }
  for (const auto& f : d_.functions) {
    fresh(f.name, f.loc);
    auto& fi = funcs_[f.name];
    fi.params = param_types(f.params);
    fi.value = type(f.value_type, f.value_type_loc);
  }
  for (const auto& e : d_.externs) {
    fresh(e.name, e.loc);
    exts_[e.name].params = param_types(e.params);
  }
  for (const auto& c : d_.constants) add_object(c);
  std::set<std::string> actions;
  for (const auto& a : d_.actions) {
    if (!actions.insert(a.name).second)
      fail(a.loc, fmt::format("action '{}' is declared twice", a.name));
    Env env;
    param_types(a.params);
    for (const auto& p : a.params) env[p.var] = type(p.type, p.type_loc);
    check_formula(a.pre, env, Ctx::kPrecondition);
    for (const auto& e : a.effects) {
      Env env2 = env;
      check_effect(e, env2);
    }
  }
}

CompiledProblem Compiler::compile_problem(const ast::Problem& p) {
  file_ = p.file;
  if (p.domain_name != d_.name)
    fail(p.domain_loc,
         fmt::format("problem is for domain '{}', but the domain is '{}'", p.domain_name, d_.name));
  b_.set_name(p.name);
  for (const auto& o : p.objects) add_object(o);
  objects_of_type_.assign(b_.peek().types().size(), {});
  for (ObjectId o = 0; o < static_cast<ObjectId>(b_.peek().objects().size()); ++o)
    objects_of_type_[b_.peek().objects()[o].type].push_back(o);
  // Check init, goal and oracle before using them.
  Env none;
  for (const auto& it : p.init) check_init(it);
  check_formula(p.goal, none, Ctx::kGoal);
  for (const auto& r : p.oracle) check_rule(r);
  mark_fluents(p);
  load_init(p);

  // Pass 1 without run-time variables; pass 2 adds them if some term can be in Kv.
  std::vector<GroundAction> actions = ground_actions();
  std::set<TermId> kv_terms;
  for (const auto& it : p.init)
    if (it.kind == ast::InitItem::Kind::kKv) kv_terms.insert(init_term(it.term));
  for (const auto& a : actions) {
    for (const auto& e : a.effects)
      if (e.kind == EffectKind::kAddKv) kv_terms.insert(e.id);
    for (const auto& ce : a.conditional)
      for (const auto& e : ce.effects)
        if (e.kind == EffectKind::kAddKv) kv_terms.insert(e.id);
  }
  file_ = p.file;
  if (!kv_terms.empty()) {
    rt_objects_.assign(b_.peek().types().size(), {});
    for (TermId t : kv_terms) {
      ObjectId v = b_.runtime_variable(t);
      rt_objects_[b_.peek().objects()[v].type].push_back(v);
    }
    actions = ground_actions();
  }
  CompiledProblem out;
  file_ = p.file;
  grounding_loc_ = p.goal.loc;
  out.ground_actions_before_pruning = static_cast<long>(actions.size());

  GroundConj goal;
  Binding empty;
  ground_formula(p.goal, empty, goal);
  if (goal.is_false) b_.add_goal(Condition::never());
  for (const auto& c : goal.conds) b_.add_goal(c);
  for (auto& i : goal.imps) b_.add_goal_forall(std::move(i));

  prune_unreachable(actions);
  for (auto& a : actions) b_.add_action(std::move(a));

  out.oracle.default_value = p.oracle_default;
  ground_oracle(p, out.oracle);
  out.task = std::move(b_).build();
  return out;
}

void Compiler::fail(ast::Loc loc, std::string msg) const {
  throw CompileError{Error{file_, loc.line, loc.column, std::move(msg)}};
}

TypeId Compiler::type(const std::string& name, ast::Loc loc) const {
  auto t = b_.find_type(name);
  if (!t) fail(loc, fmt::format("unknown type '{}'", name));
  return *t;
}

const std::string& Compiler::type_name(TypeId t) const { return b_.peek().types()[t]; }

void Compiler::add_object(const ast::Constant& c) {
  TypeId t = type(c.type, c.type_loc);
  if (b_.find_object(c.name)) fail(c.loc, fmt::format("object '{}' is declared twice", c.name));
  if (preds_.count(c.name) || funcs_.count(c.name) || exts_.count(c.name))
    fail(c.loc, fmt::format("'{}' is already a predicate, function or extern name", c.name));
  b_.add_object(c.name, t);
}

}  // namespace compile_internal

using compile_internal::CompileError;
using compile_internal::Compiler;

std::expected<void, Error> check_domain(const ast::Domain& domain) {
  try {
    Compiler c(domain);
    c.declare_domain();
    return {};
  } catch (const CompileError& e) {
    return std::unexpected(e.error);
  }
}

std::expected<CompiledProblem, Error> compile(const ast::Domain& domain,
                                              const ast::Problem& problem) {
  try {
    Compiler c(domain);
    c.declare_domain();
    return c.compile_problem(problem);
  } catch (const CompileError& e) {
    return std::unexpected(e.error);
  }
}

std::expected<CompiledProblem, Error> compile_files(const std::string& domain_path,
                                                    const std::string& problem_path) {
  auto dt = read_text_file(domain_path);
  if (!dt) return std::unexpected(dt.error());
  auto pt = read_text_file(problem_path);
  if (!pt) return std::unexpected(pt.error());
  auto d = parse_domain(*dt, domain_path);
  if (!d) return std::unexpected(d.error());
  auto p = parse_problem(*pt, problem_path);
  if (!p) return std::unexpected(p.error());
  return compile(*d, *p);
}

}  // namespace kvp::knowledge
