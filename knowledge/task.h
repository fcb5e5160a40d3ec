#pragma once
/// @file
/// The grounded planning task: what the planner, the heuristic and the validator work on.
///
/// Overview
/// --------
/// A Task is independent of any surface language. The PKS text language (knowledge/compile.h)
/// and the contingent-PDDL front end (knowledge/pddl/) both build one through TaskBuilder.
/// Everything is interned and referred to by dense integer ids:
///
///  - objects (constants), each of one type; an object may be a *run-time variable*: the value
///    a Kv term will have at execution, printed `[f(a)]` (Object::runtime_of);
///  - fluent ground atoms (`inHand(box1)`): AtomId;
///  - fluent ground function terms (`isCloseTo`, `getObjectLocation(box1)`): TermId, with values
///    that are objects (ObjectId);
///  - ground extern atoms (`isReachableLocation(loc1)`): ExternAtomId, evaluated by an
///    ExternOracle (knowledge/extern_oracle.h);
///  - ground actions with knowledge-level preconditions (Condition), quantified preconditions
///    (Implication: "for every instance whose antecedent is known, the consequent holds"),
///    unconditional and conditional effects (Effect) on Kf, Kw and Kv.
///
/// Static facts (never changed by an effect) are not part of a Task: a front end evaluates
/// them while grounding and drops the conditions they decide. The initial knowledge state, the
/// goal, and exclusive-or sets (Kx) complete the task.
///
/// Example (one action, one atom, one term):
/// @code
///   TaskBuilder b;
///   TypeId loc_t = b.add_type("location");
///   ObjectId l1 = b.add_object("l1", loc_t), l2 = b.add_object("l2", loc_t);
///   TermId close = b.term("isCloseTo", {});          // 0-ary function term
///   AtomId empty = b.atom("handEmpty", {});
///   GroundAction move;
///   move.name = "moveCloseTo";
///   move.args = {l2};
///   move.pre = {Condition::not_k_eq(close, l2)};       // !K(isCloseTo = l2)
///   move.effects = {Effect::set_value(close, l2)};     // add(Kf, isCloseTo = l2)
///   b.add_action(std::move(move));
///   b.init_value(close, l1);                           // K(isCloseTo = l1)
///   b.init_atom(empty, true);                          // K(handEmpty)
///   b.add_goal(Condition::k_eq(close, l2));            // goal: K(isCloseTo = l2)
///   Task task = std::move(b).build();
/// @endcode
///
/// A Task is immutable after build() and may be shared read-only between threads.

#include <cstdint>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

namespace kvp::knowledge {

using TypeId = int32_t;
using ObjectId = int32_t;
using AtomId = int32_t;
using TermId = int32_t;
using ExternAtomId = int32_t;
using ActionId = int32_t;

inline constexpr ObjectId kNoObject = -1;

/// One knowledge-level query, already ground. Kinds and their meaning in a state s:
enum class CondKind : uint8_t {
  kK,           ///< K(p): p known true
  kKNot,        ///< K(!p): p known false
  kNotK,        ///< !K(p): p not known true
  kNotKNot,     ///< !K(!p): p not known false
  kKw,          ///< Kw(p): p known, or its value will be known at run time
  kNotKw,       ///< !Kw(p)
  kKEq,         ///< K(t = v): value of term t known to be v (v may be a run-time variable)
  kNotKEq,      ///< !K(t = v)
  kKv,          ///< Kv(t): value of t known, or will be known at run time
  kNotKv,       ///< !Kv(t)
  kExtern,      ///< extern(e): the oracle says e holds in s
  kExternStar,  ///< extern*(e): as kExtern; the oracle's payload is attached to the step
  kFalse,       ///< never holds (a front end's simplification of a statically false query)
};

struct Condition {
  CondKind kind = CondKind::kFalse;
  int32_t id = -1;             ///< AtomId, TermId or ExternAtomId depending on kind
  ObjectId value = kNoObject;  ///< kKEq / kNotKEq

  static Condition k(AtomId a) { return {CondKind::kK, a, kNoObject}; }
  static Condition k_not(AtomId a) { return {CondKind::kKNot, a, kNoObject}; }
  static Condition not_k(AtomId a) { return {CondKind::kNotK, a, kNoObject}; }
  static Condition not_k_not(AtomId a) { return {CondKind::kNotKNot, a, kNoObject}; }
  static Condition kw(AtomId a) { return {CondKind::kKw, a, kNoObject}; }
  static Condition not_kw(AtomId a) { return {CondKind::kNotKw, a, kNoObject}; }
  static Condition k_eq(TermId t, ObjectId v) { return {CondKind::kKEq, t, v}; }
  static Condition not_k_eq(TermId t, ObjectId v) { return {CondKind::kNotKEq, t, v}; }
  static Condition kv(TermId t) { return {CondKind::kKv, t, kNoObject}; }
  static Condition not_kv(TermId t) { return {CondKind::kNotKv, t, kNoObject}; }
  static Condition ext(ExternAtomId e) { return {CondKind::kExtern, e, kNoObject}; }
  static Condition ext_star(ExternAtomId e) { return {CondKind::kExternStar, e, kNoObject}; }
  static Condition never() { return {CondKind::kFalse, -1, kNoObject}; }

  bool is_atom_query() const { return kind <= CondKind::kNotKw; }
  bool is_term_query() const { return kind >= CondKind::kKEq && kind <= CondKind::kNotKv; }
  bool is_extern() const { return kind == CondKind::kExtern || kind == CondKind::kExternStar; }
  /// The query that holds exactly when this one does not (externs and kFalse have none).
  std::optional<Condition> negation() const;
  friend bool operator==(const Condition&, const Condition&) = default;
};

/// A ground instance of `forallK(vars) (antecedent => consequent)`: when every antecedent query
/// holds, every consequent query must hold. A consequent holding Condition::never() means "the
/// antecedent must not hold".
struct Implication {
  std::vector<Condition> antecedent;
  std::vector<Condition> consequent;
};

enum class EffectKind : uint8_t {
  kAddKf,     ///< add(Kf, p): p known true (complement removed)
  kAddKfNot,  ///< add(Kf, !p): p known false
  kDelKf,     ///< del(Kf, p): if p is known true, it becomes unknown
  kDelKfNot,  ///< del(Kf, !p): if p is known false, it becomes unknown
  kSetValue,  ///< add(Kf, t = v): value of t known to be v (replaces an old value)
  kDelValue,  ///< del(Kf, t = v): if t is known to be v, its value becomes unknown
  kAddKw,     ///< add(Kw, p)
  kDelKw,     ///< del(Kw, p)
  kAddKv,     ///< add(Kv, t)
  kDelKv,     ///< del(Kv, t)
};

struct Effect {
  EffectKind kind = EffectKind::kAddKf;
  int32_t id = -1;             ///< AtomId or TermId
  ObjectId value = kNoObject;  ///< kSetValue / kDelValue

  static Effect add_kf(AtomId a) { return {EffectKind::kAddKf, a, kNoObject}; }
  static Effect add_kf_not(AtomId a) { return {EffectKind::kAddKfNot, a, kNoObject}; }
  static Effect del_kf(AtomId a) { return {EffectKind::kDelKf, a, kNoObject}; }
  static Effect del_kf_not(AtomId a) { return {EffectKind::kDelKfNot, a, kNoObject}; }
  static Effect set_value(TermId t, ObjectId v) { return {EffectKind::kSetValue, t, v}; }
  static Effect del_value(TermId t, ObjectId v) { return {EffectKind::kDelValue, t, v}; }
  static Effect add_kw(AtomId a) { return {EffectKind::kAddKw, a, kNoObject}; }
  static Effect del_kw(AtomId a) { return {EffectKind::kDelKw, a, kNoObject}; }
  static Effect add_kv(TermId t) { return {EffectKind::kAddKv, t, kNoObject}; }
  static Effect del_kv(TermId t) { return {EffectKind::kDelKv, t, kNoObject}; }

  bool on_atom() const {
    return kind <= EffectKind::kDelKfNot || kind == EffectKind::kAddKw ||
           kind == EffectKind::kDelKw;
  }
  friend bool operator==(const Effect&, const Effect&) = default;
};

/// `condition => effects`; the condition is evaluated in the state before the action.
struct ConditionalEffect {
  std::vector<Condition> condition;
  std::vector<Effect> effects;
};

struct GroundAction {
  std::string name;            ///< schema name, e.g. "pickUp"
  std::vector<ObjectId> args;  ///< parameter values
  std::vector<Condition> pre;  ///< conjunction
  std::vector<Implication> foralls;
  std::vector<Effect> effects;  ///< unconditional
  std::vector<ConditionalEffect> conditional;
  int cost = 1;
  /// False: left out of the delete relaxation (FF heuristic, helpful actions). For actions
  /// that are sound only where the knowledge is contradictory (the PDDL front end's ex-falso
  /// declarations): the relaxation reaches every sensed literal both ways, so they would be
  /// the cheapest relaxed route to any goal and flatten the heuristic.
  bool in_relaxation = true;
  /// True: an inference rule, not a step. The planner applies every such action that is
  /// applicable after each step and branch, to a fixpoint, and never searches it as a step
  /// (the PDDL front end's unit propagation of static clauses; an automatic action that is
  /// also out of the relaxation marks the knowledge contradictory: that outcome cannot happen).
  bool automatic = false;
};

/// Exclusive-or knowledge: exactly one of the literals holds (atom, positive?).
struct KxSet {
  std::vector<std::pair<AtomId, bool>> literals;
};

struct Object {
  std::string name;
  TypeId type = -1;
  /// For a run-time variable `[t]`: the term whose run-time value it denotes.
  std::optional<TermId> runtime_of;
};

struct GroundAtom {
  std::string predicate;
  std::vector<ObjectId> args;
};

struct GroundTerm {
  std::string function;
  std::vector<ObjectId> args;
  TypeId value_type = -1;
};

struct GroundExternAtom {
  std::string name;
  std::vector<ObjectId> args;
};

/// Initial knowledge, in database form (turned into a KnowledgeState by initial_state()).
struct InitialKnowledge {
  std::vector<std::pair<AtomId, bool>> kf_atoms;       ///< known literals
  std::vector<std::pair<TermId, ObjectId>> kf_values;  ///< known function values
  std::vector<AtomId> kw;
  std::vector<TermId> kv;
};

class KnowledgeState;

/// The grounded task. Build with TaskBuilder; immutable afterwards.
class Task {
 public:
  const std::string& name() const { return name_; }
  const std::vector<std::string>& types() const { return types_; }
  const std::vector<Object>& objects() const { return objects_; }
  const std::vector<GroundAtom>& atoms() const { return atoms_; }
  const std::vector<GroundTerm>& terms() const { return terms_; }
  const std::vector<GroundExternAtom>& extern_atoms() const { return externs_; }
  const std::vector<GroundAction>& actions() const { return actions_; }
  const std::vector<KxSet>& kx_sets() const { return kx_; }
  const InitialKnowledge& initial() const { return init_; }
  const std::vector<Condition>& goal() const { return goal_; }
  const std::vector<Implication>& goal_foralls() const { return goal_foralls_; }
  /// Set by a front end that drops unreachable actions while grounding: queries each of which,
  /// known initially, would make every goal reachable (e.g. a forgotten `K(handEmpty)`), in
  /// condition_name form. Used by failure explanations (explain.h); empty if unknown.
  const std::vector<std::string>& missing_knowledge() const { return missing_knowledge_; }

  int num_atoms() const { return static_cast<int>(atoms_.size()); }
  int num_terms() const { return static_cast<int>(terms_.size()); }

  /// For each atom, the Kx sets it occurs in (indices into kx_sets()).
  const std::vector<std::vector<int>>& kx_of_atom() const { return kx_of_atom_; }

  /// The initial knowledge state (Kx inference applied).
  KnowledgeState initial_state() const;

  /// `pickUp(box1, loc2)`; run-time variables print as `[getObjectLocation(box1)]`.
  std::string action_name(ActionId a) const;
  std::string object_name(ObjectId o) const;
  std::string atom_name(AtomId a) const;
  std::string term_name(TermId t) const;
  std::string extern_name(ExternAtomId e) const;
  /// `K(inHand(box1))`, `!K(isCloseTo = l1)`, ...
  std::string condition_name(const Condition& c) const;
  std::string effect_name(const Effect& e) const;

 private:
  friend class TaskBuilder;
  std::string name_;
  std::vector<std::string> types_;
  std::vector<Object> objects_;
  std::vector<GroundAtom> atoms_;
  std::vector<GroundTerm> terms_;
  std::vector<GroundExternAtom> externs_;
  std::vector<GroundAction> actions_;
  std::vector<KxSet> kx_;
  std::vector<std::vector<int>> kx_of_atom_;
  InitialKnowledge init_;
  std::vector<Condition> goal_;
  std::vector<Implication> goal_foralls_;
  std::vector<std::string> missing_knowledge_;
};

/// Builds a Task. Interning functions return the existing id for an already known name.
/// Not thread safe. Ids handed out stay valid in the built Task.
class TaskBuilder {
 public:
  void set_name(std::string name) { task_.name_ = std::move(name); }
  TypeId add_type(const std::string& name);
  std::optional<TypeId> find_type(const std::string& name) const;
  /// Adds (or returns) the object `name`; the type of an existing object is not changed.
  ObjectId add_object(const std::string& name, TypeId type);
  std::optional<ObjectId> find_object(const std::string& name) const;
  /// The run-time variable `[t]` (an object of t's value type), created on first use.
  ObjectId runtime_variable(TermId t);
  AtomId atom(const std::string& predicate, const std::vector<ObjectId>& args);
  std::optional<AtomId> find_atom(const std::string& predicate,
                                  const std::vector<ObjectId>& args) const;
  /// `value_type` is needed when the term is first interned (−1: unknown yet, set later).
  TermId term(const std::string& function, const std::vector<ObjectId>& args,
              TypeId value_type = -1);
  std::optional<TermId> find_term(const std::string& function,
                                  const std::vector<ObjectId>& args) const;
  ExternAtomId extern_atom(const std::string& name, const std::vector<ObjectId>& args);

  ActionId add_action(GroundAction action);
  void init_atom(AtomId a, bool value) { task_.init_.kf_atoms.push_back({a, value}); }
  void init_value(TermId t, ObjectId v) { task_.init_.kf_values.push_back({t, v}); }
  void init_kw(AtomId a) { task_.init_.kw.push_back(a); }
  void init_kv(TermId t) { task_.init_.kv.push_back(t); }
  void add_kx(KxSet set) { task_.kx_.push_back(std::move(set)); }
  void add_goal(Condition c) { task_.goal_.push_back(c); }
  void add_goal_forall(Implication i) { task_.goal_foralls_.push_back(std::move(i)); }
  void add_missing_knowledge(std::string q) { task_.missing_knowledge_.push_back(std::move(q)); }

  const Task& peek() const { return task_; }
  Task build() &&;

 private:
  static std::string key(const std::string& name, const std::vector<ObjectId>& args);
  Task task_;
  std::unordered_map<std::string, TypeId> type_ids_;
  std::unordered_map<std::string, ObjectId> object_ids_;
  std::unordered_map<std::string, AtomId> atom_ids_;
  std::unordered_map<std::string, TermId> term_ids_;
  std::unordered_map<std::string, ExternAtomId> extern_ids_;
  std::unordered_map<TermId, ObjectId> runtime_ids_;
};

}  // namespace kvp::knowledge
