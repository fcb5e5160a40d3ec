#pragma once
/// @file
/// Extern predicates: atoms computed outside the knowledge level (geometry, in the server).
///
/// The planner never depends on an implementation: it calls an ExternOracle through an
/// ExternCache. The cache key is the extern atom plus the values, in the state, of exactly the
/// atoms and terms the oracle declares it reads (ExternOracle::footprint); an oracle that does
/// not declare a footprint is keyed by the whole state.
///
/// @code
///   SymbolicOracle oracle(compiled.oracle);     // rules from the problem's `oracle:` section
///   ExternCache cache(task, oracle);
///   bool ok = cache.holds(e, state);             // evaluates once per (e, footprint values)
///   const std::string& motion = cache.evaluate(e, state).payload;
/// @endcode

#include <memory>
#include <optional>
#include <string>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "knowledge/semantics.h"
#include "knowledge/state.h"
#include "knowledge/task.h"

namespace kvp::knowledge {

struct ExternResult {
  bool value = false;
  /// Opaque data the step needs at run time (e.g. a serialized motion); attached to the plan
  /// step whose precondition used `extern*`.
  std::string payload;
};

/// The part of a state an evaluation reads.
struct StateFootprint {
  std::vector<AtomId> atoms;
  std::vector<TermId> terms;
};

/// Implementations must be deterministic: equal footprint values give equal results. Called
/// from the planning thread only (one oracle per planning request), so need not be thread safe.
class ExternOracle {
 public:
  virtual ~ExternOracle() = default;
  /// What evaluate(e, s) reads of s; nullopt means "possibly everything".
  virtual std::optional<StateFootprint> footprint(const Task& task, ExternAtomId e) const = 0;
  virtual ExternResult evaluate(const Task& task, ExternAtomId e, const KnowledgeState& s) = 0;
};

/// Memoizing front of an oracle. Not thread safe. References returned by evaluate() stay valid
/// until the cache is destroyed.
class ExternCache : public ExternEvaluator {
 public:
  ExternCache(const Task& task, ExternOracle& oracle) : task_(task), oracle_(oracle) {}
  const ExternResult& evaluate(ExternAtomId e, const KnowledgeState& s);
  bool holds(ExternAtomId e, const KnowledgeState& s) override { return evaluate(e, s).value; }
  const std::optional<StateFootprint>& footprint(ExternAtomId e);
  long hits() const { return hits_; }
  /// True once some evaluation of `e` (in any state) held: a failure explanation names only
  /// the checks that never held, not those that merely fail in one state.
  bool ever_held(ExternAtomId e) const { return holds_somewhere_.count(e) != 0; }
  long misses() const { return misses_; }

 private:
  std::string key(ExternAtomId e, const KnowledgeState& s);
  const Task& task_;
  ExternOracle& oracle_;
  std::unordered_map<ExternAtomId, std::optional<StateFootprint>> footprints_;
  std::unordered_map<std::string, std::unique_ptr<ExternResult>> results_;
  std::unordered_set<ExternAtomId> holds_somewhere_;
  long hits_ = 0;
  long misses_ = 0;
};

/// One ground rule of a symbolic oracle: when `when` holds, the atom has `value`.
struct SymbolicRule {
  std::vector<Condition> when;
  bool value = true;
  std::string payload;
};

/// Ground rules per extern atom (index = ExternAtomId), first matching rule wins, else
/// `default_value`.
struct SymbolicRules {
  std::vector<std::vector<SymbolicRule>> by_extern;
  bool default_value = true;
};

/// Oracle for tests and `kvp-plan`: answers from SymbolicRules; its footprint is the atoms and
/// terms its rules' conditions mention. Payload: the rule's, else "name(args)".
class SymbolicOracle : public ExternOracle {
 public:
  explicit SymbolicOracle(SymbolicRules rules) : rules_(std::move(rules)) {}
  std::optional<StateFootprint> footprint(const Task& task, ExternAtomId e) const override;
  ExternResult evaluate(const Task& task, ExternAtomId e, const KnowledgeState& s) override;
  long evaluations() const { return evaluations_; }

 private:
  SymbolicRules rules_;
  long evaluations_ = 0;
};

}  // namespace kvp::knowledge
