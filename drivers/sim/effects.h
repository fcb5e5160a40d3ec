#pragma once
// What a simulated action does to the truth: pure functions from (action spec, arguments, the
// current truth) to the changes it makes and the sensing outcome, and the rigid motion of held
// objects with the base. No DDS, no timing (drivers/sim/sim_backend.h adds those).

#include <optional>
#include <string>
#include <vector>

#include "drivers/backend.h"
#include "drivers/sim/scenario.h"
#include "idl/msg/types.h"

namespace kvp::drivers::sim {

/// The changes of one step: the objects and robots it changed, with their new state. Object
/// attributes listed replace the truth's; an attribute with an empty value is removed.
struct Effects {
  StepOutcome outcome;      // kFailed with a reason when the step cannot be done in this truth
  msg::WorldState changes;  // source_id left empty
  msg::Pose2D base_start;   // kMoveBase: where the base starts (for partial motion)
  bool moves_base = false;
};

/// Computes the effects of executing `spec` with `arguments` by robot `robot_id` on `truth`.
/// `base_path` is the commanded base trajectory (its last point is the goal when non-empty).
Effects compute_effects(const ActionSpec& spec, const std::vector<std::string>& arguments,
                        const msg::WorldState& truth, const std::string& robot_id,
                        const std::vector<msg::BaseTrajectoryPoint>& base_path = {});

/// Adds to `effects` the robot's joint positions at the end of `trajectory` (joints named in
/// it change, the others keep their truth values; the base pose stays the truth's unless the
/// effects move it). Nothing when the trajectory has no points or the robot is unknown.
void add_joint_goal(Effects& effects, const msg::WorldState& truth, const std::string& robot_id,
                    const msg::JointTrajectory& trajectory);

/// The base pose a fraction `f` (0..1) of the way from `a` to `b` (angles the short way).
msg::Pose2D interpolate(const msg::Pose2D& a, const msg::Pose2D& b, double f);

/// Moves `pose` rigidly with a base going from `from` to `to` (held objects follow the base).
msg::Pose carry(const msg::Pose& pose, const msg::Pose2D& from, const msg::Pose2D& to);

/// True when every change in `changes` is reflected in `truth` (poses within 1e-6 m / 1e-6,
/// attributes equal, removed attributes absent).
bool reflects(const msg::WorldState& truth, const msg::WorldState& changes);

/// The value of an object's attribute in the truth, if present.
const std::string* find_attribute(const msg::ObjectState& object, const std::string& key);

/// The change "object is now at location" (pose of the location, held by nobody), or nullopt
/// when the truth has no such object or location.
std::optional<msg::WorldState> displacement(const msg::WorldState& truth, const std::string& object,
                                            const std::string& location);

/// Reads a boolean attribute value ("true"/"false", "yes"/"no", "1"/"0").
std::optional<bool> parse_bool(const std::string& value);

}  // namespace kvp::drivers::sim
