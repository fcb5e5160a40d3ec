#pragma once
/// @file
/// Internal to compile(): the Compiler class and its helper types, shared by the compile*.cc
/// files (compile.cc: entry points and declarations; compile_check.cc: name resolution and
/// type checking; compile_init.cc: fluents and the initial / static database;
/// compile_ground.cc: grounding of formulas and the oracle; compile_actions.cc: grounding of
/// actions and effects; compile_prune.cc: relaxed reachability). Not a public header.

#include <functional>
#include <map>
#include <set>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "knowledge/compile.h"

namespace kvp::knowledge::compile_internal {

struct CompileError {
  Error error;
};

struct PredInfo {
  std::vector<TypeId> params;
  bool fluent = false;
};
struct FuncInfo {
  std::vector<TypeId> params;
  TypeId value = -1;
  bool fluent = false;
  bool kv_capable = false;
};
struct ExtInfo {
  std::vector<TypeId> params;
};

using Env = std::map<std::string, TypeId>;
using Binding = std::map<std::string, ObjectId>;

struct GroundConj {
  std::vector<Condition> conds;
  std::vector<Implication> imps;
  bool is_false = false;
};

enum class Ctx { kPrecondition, kGoal, kEffectCondition, kOracle, kForallBody };

class Compiler {
 public:
  explicit Compiler(const ast::Domain& d) : d_(d) {}

  // compile.cc
  void declare_domain();
  CompiledProblem compile_problem(const ast::Problem& p);

 private:
  // compile.cc
  [[noreturn]] void fail(ast::Loc loc, std::string msg) const;
  TypeId type(const std::string& name, ast::Loc loc) const;
  const std::string& type_name(TypeId t) const;
  void add_object(const ast::Constant& c);

  // ---- checking (compile_check.cc) ------------------------------------------------------
  TypeId arg_type(const ast::Term& t, const Env& env) const;
  void check_args(const ast::Term& app, const std::vector<TypeId>& params, const Env& env,
                  std::string_view what) const;
  void check_predicate(const ast::Term& app, const Env& env) const;
  TypeId check_function(const ast::Term& app, const Env& env) const;
  void check_literal(const ast::Literal& l, const Env& env) const;
  void check_formula(const ast::Formula& f, const Env& env, Ctx ctx) const;
  void check_effect(const ast::Effect& e, Env& env) const;
  void no_vars(const ast::Term& t) const;
  void check_init(const ast::InitItem& it) const;
  Env rule_env(const ast::OracleRule& r) const;
  void check_rule(const ast::OracleRule& r) const;

  // ---- fluents and the static database (compile_init.cc) --------------------------------
  void mark_effect(const ast::Effect& e);
  void mark_fluents(const ast::Problem& p);
  std::vector<ObjectId> const_args(const ast::Term& t) const;
  TermId init_term(const ast::Term& t);
  void load_init(const ast::Problem& p);

  // ---- grounding (compile_ground.cc) ----------------------------------------------------
  ObjectId ground_arg(const ast::Term& t, const Binding& b) const;
  std::vector<ObjectId> ground_args(const ast::Term& t, const Binding& b) const;
  bool static_known(const std::string& pred, const std::vector<ObjectId>& args, bool value);
  ObjectId static_value(const std::string& f, const std::vector<ObjectId>& args);
  void ground_formula(const ast::Formula& f, Binding& b, GroundConj& out);
  void collect_generators(const ast::Formula& f, std::vector<const ast::Formula*>& out) const;
  bool bind(const ast::Term& t, ObjectId v, Binding& b, std::vector<std::string>& bound,
            const std::set<std::string>& open) const;
  void enumerate(const std::vector<ast::Param>& vars, const std::vector<const ast::Formula*>& gens,
                 Binding& b, size_t gi, bool runtime, const std::function<void(Binding&)>& cb);
  void ground_oracle(const ast::Problem& p, SymbolicRules& out);

  // ---- grounding actions (compile_actions.cc) -------------------------------------------
  void add_effect(GroundAction& ga, const std::vector<Condition>& cond, Effect e);
  void ground_effects(const std::vector<ast::Effect>& effects, Binding& b,
                      const std::vector<Condition>& cond, GroundAction& ga);
  static bool contradictory(const std::vector<Condition>& cs);
  std::vector<GroundAction> ground_actions();
  void collect_runtime_sources(const ast::Formula& f, std::vector<const ast::Formula*>& out);
  void collect_runtime_effect_vars(const std::vector<ast::Effect>& effects);
  bool runtime_binding_ok(const Binding& b, const std::vector<const ast::Formula*>& sources);

  // ---- relaxed reachability (compile_prune.cc) ------------------------------------------
  void prune_unreachable(std::vector<GroundAction>& actions);

  static constexpr long kMaxInstances = 1'000'000;
  const ast::Domain& d_;
  std::string file_;
  ast::Loc grounding_loc_;
  long instances_ = 0;
  TaskBuilder b_;
  std::unordered_map<std::string, PredInfo> preds_;
  std::unordered_map<std::string, FuncInfo> funcs_;
  std::unordered_map<std::string, ExtInfo> exts_;
  std::vector<std::vector<ObjectId>> objects_of_type_;
  std::vector<std::vector<ObjectId>> rt_objects_;
  std::set<std::string> runtime_vars_;
  std::unordered_map<std::string, std::set<std::vector<ObjectId>>> static_true_, static_false_;
  std::unordered_map<std::string, std::map<std::vector<ObjectId>, ObjectId>> static_value_;
};

}  // namespace kvp::knowledge::compile_internal
