#pragma once
/// @file
/// What the world state shows, as knowledge: where objects are. A domain names the relation that
/// says an object is at a named location, either a predicate `rel(object, location)` (e.g.
/// force_sensing's `on(c, t)`) or a function `rel(object) = location` (mobile_manipulation's
/// `getObjectLocation(b)`). An object seen at a named location contradicts knowledge that puts
/// it elsewhere; apply_seen() corrects the knowledge, so that replanning starts from the world
/// as it is. Only contradictions change anything: what the knowledge does not know it keeps not
/// knowing (perception actions stay in plans), and an object seen at no named location (in a
/// hand, in transit) tells nothing.

#include <string>
#include <vector>

#include "knowledge/state.h"
#include "knowledge/task.h"

namespace kvp::server::core {

/// One object of a world state: the named locations its pose is at (several where locations
/// coincide, e.g. a stack slot named twice). Names are the problem's.
struct SeenObject {
  std::string object;
  std::vector<std::string> locations;  ///< empty for a held object (it moves with the hand)
  std::string held_by;                 ///< the robot holding it; "" when nobody does
};

/// One fact where the world state replaced the knowledge: `fact` (e.g. "on(c2, ?)",
/// "getObjectLocation(b1)", "holding(c1)"), what the knowledge said (`problem_value`: the
/// problem after the steps executed, e.g. "source"; "unknown" when it did not know) and what
/// the world shows (`world_value`, e.g. "target"); `text` says it in a sentence ("c2 is at
/// target, not at source").
struct WorldOverride {
  std::string fact, problem_value, world_value;
  std::string text;
  bool operator==(const WorldOverride&) const = default;
};

/// The world's facts of a domain: where objects are, and what a hand holds.
struct WorldRelations {
  std::string object_at;   ///< rel(o, l) or rel(o) = l; "" none
  std::string held;        ///< held(o): the hand holds o (e.g. holding, inHand); "" none
  std::string hand_empty;  ///< 0-ary: the hand holds nothing (e.g. handEmpty); "" none
  /// Only objects held by this robot count as held ("" any robot).
  std::string robot;
  bool empty() const { return object_at.empty() && held.empty(); }
};

/// apply_seen for `object_at`, then apply_held: every correction the world makes to `s`.
std::vector<WorldOverride> apply_world(const knowledge::Task& task, const WorldRelations& relations,
                                       const std::vector<SeenObject>& seen,
                                       knowledge::KnowledgeState& s);

/// Corrects what `s` knows of held objects where the world contradicts it: an object the world
/// shows held by the robot becomes known held and the hand known not empty; an object known
/// held that the world shows held by nobody becomes known not held, and the hand known empty
/// once the world shows it holds nothing. Kx inference is applied afterwards.
std::vector<WorldOverride> apply_held(const knowledge::Task& task, const WorldRelations& relations,
                                      const std::vector<SeenObject>& seen,
                                      knowledge::KnowledgeState& s);

/// Corrects `s` where it contradicts `seen`, for the relation named `relation` (predicate or
/// function, see the file comment); Kx inference is applied afterwards. Objects, locations or
/// atoms the task does not have are ignored (the world holds more than a problem). Returns one
/// override per correction (text e.g. "c2 is at target, not at source"). Seen at one location,
/// the object becomes known there; at several (coinciding) ones, its location becomes unknown.
std::vector<WorldOverride> apply_seen(const knowledge::Task& task, const std::string& relation,
                                      const std::vector<SeenObject>& seen,
                                      knowledge::KnowledgeState& s);

}  // namespace kvp::server::core
