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
  /// Positive K(...) conjuncts of `f` that can enumerate bindings: static predicates and
  /// functions, and (when `fluent_ok` and possible values are known) fluent function values.
  /// Static generators come first.
  void collect_generators(const ast::Formula& f, std::vector<const ast::Formula*>& out,
                          bool fluent_ok = true) const;
  void collect_generators_rec(const ast::Formula& f, std::vector<const ast::Formula*>& out,
                              bool fluent_ok) const;
  /// Tuples (args, then the value for a function) of a generator literal, indexed by the
  /// positions `mask` binds (bit i: position i is known, with the values in `key`).
  const std::vector<std::vector<ObjectId>>* generator_tuples(const ast::Literal& l, uint32_t mask,
                                                             const std::vector<ObjectId>& key);
  /// Over-approximates, per fluent function without Kv, the (args, value) pairs that can ever
  /// be known: the initial values plus every add(Kf, f(..) = v) of an action instance whose
  /// static preconditions hold. K(f(..) = v) outside that set never holds, so such literals
  /// generate bindings like static ones (grounding follows what is reachable).
  void compute_possible_values();
  void collect_set_values(const std::vector<ast::Effect>& effects, Binding& b);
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
  /// Fluent function -> possible (args..., value) tuples (compute_possible_values).
  std::unordered_map<std::string, std::set<std::vector<ObjectId>>> possible_value_;
  bool use_possible_ = false;
  /// Generator relations and their indexes, built lazily ("T:" / "F:" static predicate true /
  /// false, "V:" static function, "P:" possible fluent values).
  struct Relation {
    std::vector<std::vector<ObjectId>> tuples;
    std::map<std::pair<uint32_t, std::vector<ObjectId>>, std::vector<std::vector<ObjectId>>> index;
    std::set<uint32_t> indexed;
  };
  std::unordered_map<std::string, Relation> relations_;
};

}  // namespace kvp::knowledge::compile_internal
