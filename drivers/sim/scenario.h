#pragma once
// A simulation scenario: the ground truth of a world (objects with poses and hidden attributes,
// robots, named locations), the mapping from the domain's action names to simulated effects, and
// a list of injected faults. Loaded from YAML (deploy/scenarios/*.yaml; the format is described
// in drivers/README.md). The action map is data because the domain files name the actions.
//
//   auto scenario = kvp::drivers::sim::load_scenario("deploy/scenarios/force_sensing.yaml");
//   if (!scenario) spdlog::error("{}", scenario.error().message);
//
// Poses are in the world frame, metres and radians.

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "drivers/error.h"
#include "idl/msg/types.h"

namespace kvp::drivers::sim {

/// What executing an action does to the simulated world.
enum class Effect {
  kNone,        // takes its duration, changes nothing (e.g. a knowledge-only check)
  kMoveBase,    // the robot's base goes to a location (standing off it by `standoff`)
  kPick,        // the object goes into the robot's hand (attribute held_by = robot)
  kPlace,       // the held object goes to a location
  kLift,        // the held object rises by `height`
  kTransfer,    // the held object goes `height` above a location, still held
  kSenseBool,   // senses a boolean attribute of an object (OUTCOME_BOOL)
  kSenseValue,  // senses an attribute's value (OUTCOME_VALUE)
  kObserve,     // checks that the object is where the location says; fails if not
};

/// The name used in scenario files ("move_base", "pick", ...).
std::string_view effect_name(Effect effect);
std::optional<Effect> parse_effect(std::string_view name);

/// One action of the domain as the simulator executes it.
struct ActionSpec {
  std::string name;
  msg::Role role = msg::Role::kNone;  // the agent that executes it
  Effect effect = Effect::kNone;
  int object_arg = -1;    // index of the argument naming the object, -1: none
  int location_arg = -1;  // index of the argument naming the location, -1: none
  /// Attribute sensed (kSenseBool/kSenseValue, or any effect: it then also senses).
  std::string attribute;
  bool sense_value = false;  // OUTCOME_VALUE instead of OUTCOME_BOOL
  double duration = 1.0;     // simulated seconds, when the command carries no trajectory
  double height = 0.1;       // kLift, kTransfer: metres
  double standoff = 0.5;     // kMoveBase: metres between the base and the location
  double tolerance = 0.05;   // kObserve: metres

  bool senses() const { return !attribute.empty(); }
};

/// "Fail the n-th execution of an action" (optionally only on one robot). With `displace` set,
/// the step does not fail: as it starts, someone else moves object `displace` to location `to`
/// (a world change the planner did not cause).
struct FaultSpec {
  std::string action;
  uint32_t execution = 1;  // 1-based; 0: every execution
  std::string robot;       // empty: any robot
  std::string reason = "injected fault";
  double at = 0.5;       // fraction of the motion done when it fails
  std::string displace;  // an object id
  std::string to;        // a location name

  bool operator==(const FaultSpec&) const = default;
};

/// An object: its observable state (attributes anyone may see) and hidden attributes, which
/// only the truth carries and only sensing reveals.
struct ObjectSpec {
  msg::ObjectState state;
  std::vector<msg::KeyValue> hidden;
};

struct Scenario {
  std::string name;
  std::vector<ObjectSpec> objects;
  std::vector<msg::RobotState> robots;
  std::vector<msg::NamedLocation> locations;
  std::map<std::string, ActionSpec> actions;
  std::vector<FaultSpec> faults;

  /// The actions executed by `role`, by name.
  std::vector<std::string> actions_of(msg::Role role) const;
};

/// Parses scenario YAML text; `origin` names it in errors.
Result<Scenario> parse_scenario(const std::string& yaml, const std::string& origin = "scenario");
/// Loads a scenario file.
Result<Scenario> load_scenario(const std::string& path);

/// Objects of this type in a "simulator/truth" WorldState carry the faults (attributes action,
/// execution, robot, reason, at), so that simulated agents learn them from the truth.
inline constexpr const char* kFaultType = "kvp.fault";
msg::ObjectState fault_to_object(const FaultSpec& fault, size_t index);
std::optional<FaultSpec> fault_from_object(const msg::ObjectState& object);

/// The attribute a picked object carries: the id of the robot holding it.
inline constexpr const char* kHeldBy = msg::kHeldByAttribute;

}  // namespace kvp::drivers::sim
