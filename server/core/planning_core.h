#pragma once
// The planning core: request + domain -> knowledge problem -> plan tree -> validated plan.
// Embeddable: no DDS, no threads of its own; a program links kvp_server_core and calls plan().
//
//   auto core = kvp::server::core::PlanningCore::create(config);
//   if (!core) return fail(core.error());
//   core::Plan plan = core->plan({.request_id = "r1", .domain = "force_sensing",
//                                 .problem = problem_text});
//
// Thread safety: plan() and contradiction() are const and may run concurrently from several
// threads (each call has its own oracle and search state; contradiction()'s cache of compiled
// problems is locked); the domains are parsed once at create().

#include <expected>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "knowledge/ast.h"
#include "knowledge/extern_oracle.h"
#include "knowledge/task.h"
#include "server/core/types.h"

namespace kvp::server::core {

/// Makes the extern oracle of one request from its compiled task and parsed problem, e.g. the
/// geometric oracle on the world the problem implies (make_stacking_oracle). The oracle is
/// owned by that request: it answers the search, the replay of executed steps and the
/// validation, so all three see the same externs. Called on planning threads, possibly
/// concurrently: the factory itself must be thread safe. An error makes the request INVALID
/// with the reason.
using OracleFactory =
    std::function<std::expected<std::unique_ptr<knowledge::ExternOracle>, std::string>(
        const knowledge::Task&, const knowledge::ast::Problem&)>;

struct DomainSpec {
  std::string name;                   ///< the name requests use
  std::string file;                   ///< path of the domain file
  std::map<std::string, Role> roles;  ///< action name -> agent role; every action needs one
  /// Empty: externs answered by the problem's own `oracle:` rules (knowledge::SymbolicOracle).
  OracleFactory oracle;
  /// Problem text a goal-only request plans from (its goal replaced by the request's); empty:
  /// such requests are INVALID. The standing description of the world the server serves.
  std::string standing_problem;
  std::string standing_problem_file;  ///< where it came from, for error messages
  /// The relation "object is at location" of the domain (a predicate rel(o, l) or a function
  /// rel(o) = l), through which Request::seen corrects the knowledge; empty: the world state is
  /// not used.
  std::string object_at;
  double object_at_within = 0.05;  ///< m: an object this close to a named location is at it
  /// The predicate "the hand holds o" (e.g. holding, inHand) and the 0-ary "the hand is empty"
  /// (handEmpty): what the world shows held corrects them (world_facts.h apply_held); "" none.
  std::string held;
  std::string hand_empty;
  bool uses_world() const { return !object_at.empty() || !held.empty(); }
};

struct CoreConfig {
  std::vector<DomainSpec> domains;
  double default_time_limit = 10.0;  ///< s
  long node_limit = 5'000'000;
  bool validate = true;  ///< check every plan with the independent validator
};

class PlanningCore {
 public:
  /// Parses and checks every domain; the error names the file, line and column.
  static std::expected<PlanningCore, std::string> create(const CoreConfig& config);

  Plan plan(const Request& request) const;
  /// Whether the world (request.seen) contradicts the knowledge after request.history: the
  /// corrections it would make, joined ("c2 is at target, not at source; ..."), or nullopt when
  /// none (or the domain has no object_at). Cheap: replays, no search; externs are not
  /// evaluated (taken as holding). The compiled problem is kept for the next call of the same
  /// request (the last 16 requests'), since compiling costs more than replaying.
  std::optional<std::string> contradiction(const Request& request) const;
  bool has_domain(const std::string& name) const;
  /// The configuration of a domain, or null.
  const DomainSpec* domain(const std::string& name) const;
  std::vector<std::string> domain_names() const;

  PlanningCore(PlanningCore&&) noexcept;
  PlanningCore& operator=(PlanningCore&&) noexcept;
  ~PlanningCore();

 private:
  struct Impl;
  explicit PlanningCore(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

/// Parses a role name: "base", "arm", "force" / "force_sensor".
std::expected<Role, std::string> parse_role(const std::string& name);

}  // namespace kvp::server::core
