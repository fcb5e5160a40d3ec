#pragma once
// The planning core's own request and plan types. They mirror the wire types in idl/msg/ but
// belong to the core, which knows nothing of DDS: the DDS shell converts between the two.

#include <atomic>
#include <cstdint>
#include <string>
#include <vector>

#include "server/core/world_facts.h"

namespace kvp::server::core {

/// Which robot-side agent executes a step (same values as the wire's ROLE_*).
enum class Role : uint8_t { kNone = 0, kBase = 1, kArm = 2, kForceSensor = 3 };

enum class OutcomeKind : uint8_t { kNone = 0, kBool = 1, kValue = 2 };
struct Outcome {
  OutcomeKind kind = OutcomeKind::kNone;
  bool flag = false;
  std::string value;
};

/// A step that ran, with its sensing outcome: replanning starts from the knowledge these imply.
struct ExecutedStep {
  std::string action;
  std::vector<std::string> arguments;  ///< run-time values substituted
  Outcome outcome;
};

struct Request {
  std::string request_id;
  std::string domain;   ///< a name of the core's configuration
  std::string problem;  ///< problem text in the domain's language
  /// Used when `problem` is empty: a goal formula (the language of a problem's `goal:`
  /// section), planned from the domain's standing problem (DomainSpec::standing_problem).
  std::string goal;
  double time_limit = 0;  ///< s; 0: the configured default
  std::vector<ExecutedStep> history;
  /// Where the world state shows objects (DomainSpec::object_at says what that means): where it
  /// contradicts the knowledge (after the history), the world wins (world_facts.h).
  std::vector<SeenObject> seen;
  /// The robot executing the request: only what its hand holds counts as held ("" any).
  std::string robot_id;
  const std::atomic<bool>* cancel = nullptr;
};

struct Edge {
  Outcome outcome;  ///< kNone for the successor of an action
  uint32_t child = 0;
};

struct Node {
  enum class Kind : uint8_t { kAction = 0, kGoal = 1, kBranch = 2 };
  Kind kind = Kind::kGoal;
  uint32_t step_id = 0;
  std::string action;
  std::vector<std::string> arguments;  ///< "[f(a)]": the run-time value sensed for f(a)
  Role role = Role::kNone;
  std::string sensed;  ///< sensing action: what it senses; branch: what it decides on
  std::vector<std::string> payloads;  ///< of the step's extern* preconditions, one each
  std::vector<Edge> edges;
};

enum class Status : uint8_t { kSolved, kUnsolvable, kLimit, kInvalid, kCanceled };

struct Plan {
  Status status = Status::kInvalid;
  std::string reason;
  double planning_time = 0;  ///< s
  std::vector<Node> nodes;   ///< nodes[0] is the root; children come after their parents
  long expanded = 0;
  std::string text, dot;  ///< the knowledge-level plan printed (when solved)
  /// Knowledge the world state overruled (Request::seen): the plan starts from the world's
  /// values. Empty when the request has no `seen` (e.g. PlanRequest ignore_world).
  std::vector<WorldOverride> world_corrections;
};

}  // namespace kvp::server::core
