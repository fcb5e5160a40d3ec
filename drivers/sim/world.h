#pragma once
// The simulator's ground truth: a scenario's world, changed by the effects agents report.
// Pure logic, no DDS (drivers/sim/simulator.h publishes it).
//
//   World world(scenario);
//   publish(world.observable());  // source "simulator": no hidden attributes, no faults
//   publish(world.truth());       // source "simulator/truth": everything
//   if (world.merge(report)) { publish both again; }

#include <map>
#include <set>
#include <string>
#include <vector>

#include "drivers/sim/scenario.h"
#include "idl/msg/types.h"

namespace kvp::drivers::sim {

inline constexpr const char* kObservableSource = "simulator";
inline constexpr const char* kTruthSource = "simulator/truth";
/// The WorldState source an agent reports its effects under: "agent/<robot>/<role>".
std::string agent_source(const std::string& robot_id, msg::Role role);

/// Thread safety: none (the simulator's loop thread owns it).
class World {
 public:
  explicit World(const Scenario& scenario);

  /// What anyone may see: objects with their observable attributes (incl. held_by), robots,
  /// locations. Source "simulator"; stamped now.
  msg::WorldState observable() const;
  /// Everything: observable plus hidden attributes, plus the faults as objects of type
  /// kFaultType. Source "simulator/truth"; stamped now.
  msg::WorldState truth() const;

  /// Merges an agent's report (objects: new pose and changed attributes, "" removes one;
  /// robots: new base pose and joints; held objects move rigidly with their robot's base).
  /// Reports from one source are applied in sequence order: an old or repeated sequence number
  /// is ignored. Returns whether the world changed.
  bool merge(const msg::WorldState& report);

  uint64_t sequence() const { return sequence_; }

 private:
  msg::WorldState state(bool truth) const;

  std::vector<msg::ObjectState> objects_;                // all attributes, observable and hidden
  std::map<std::string, std::set<std::string>> hidden_;  // object id -> hidden attribute keys
  std::vector<msg::RobotState> robots_;
  std::vector<msg::NamedLocation> locations_;
  std::vector<FaultSpec> faults_;
  std::map<std::string, uint64_t> last_report_;  // source -> last merged sequence number
  uint64_t sequence_ = 1;
};

}  // namespace kvp::drivers::sim
