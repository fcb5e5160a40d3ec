#pragma once
/// @file
/// The geometric world of the stacking task (mobile manipulation domain): where each location
/// is, the tables, and the scene implied by a knowledge state.
///
/// Layout of a generated stacking problem (deploy/domains/generate.py), derived from the
/// problem's static facts only, so any stack shapes work:
///  - locations joined by `overlaps` or `restsOn` form one stack position; a location's level is
///    0 when `onTable`, else one above the location it `restsOn`;
///  - the position holding `p_*` (parking) locations: one per block, on table P0 at
///    (1.0, -0.30 - 0.15 i, .) for the i-th parking place (i = 0, 1, ...);
///  - the largest other position: P0 at (1.0, 0.0);
///  - every further position k = 1, 2, ...: its own table T<k> at (1.0, 1.0 k);
///  - `home` (and any location in no relation): on the floor at (0.0, -1.0, 0.0), no table.
/// A location's position is the centre of a block placed there: z = table_top + block/2 +
/// level * block (defaults: 0.10 m platforms, 0.05 m blocks, so z = 0.125 + 0.05 level). Bases
/// approach every table from -x (yaw 0). World frame, metres.

#include <Eigen/Core>
#include <expected>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "geometry/scene.h"
#include "knowledge/ast.h"
#include "knowledge/state.h"
#include "knowledge/task.h"

namespace kvp::server::core {

struct TableBox {
  std::string name;
  Eigen::Vector3d center;
  Eigen::Vector3d half_extents;
};

struct LocationInfo {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< block centre, world, m
  double approach_yaw = 0.0;  ///< rad: the direction a base faces when standing before it
  bool on_floor = false;      ///< `home`: no table, nothing is ever placed there
};

struct WorldLayoutOptions {
  double table_top = 0.10;    ///< m: a low workstation platform (RoboCup@Work-like 0.10 m)
  double block_size = 0.05;   ///< m, cube edge
  double table_depth = 0.40;  ///< m, along x
};

/// Location poses and tables of one task; immutable after creation, safe for concurrent use.
class StackingWorld {
 public:
  /// Errors: a location whose level cannot be derived (a restsOn cycle).
  /// The static facts (onTable, restsOn, overlaps, requestedSpaceFor) are read from the
  /// problem's init section (compile() prunes them from the task); `problem` is not kept.
  static std::expected<StackingWorld, std::string> create(const knowledge::Task& task,
                                                          const knowledge::ast::Problem& problem,
                                                          const WorldLayoutOptions& options = {});

  /// With the location poses given by a world/scene file (e.g. the `locations:` of
  /// deploy/scenarios/mobile_manipulation.yaml: name -> block-centre position, approach yaw;
  /// world frame, m, rad) instead of the generated layout. The static relations still come from
  /// the problem (levels, candidates); `on_floor` is derived (a location in no relation). Tables:
  /// `tables` when given, else one derived pad under each distinct location on a table (level 0),
  /// from the floor to the block's bottom face, table_depth x 0.15 m. Errors name the element: a
  /// name that is not a location of the problem, a related location without a pose, a non-finite
  /// pose, a table location too low for a table.
  static std::expected<StackingWorld, std::string> create(
      const knowledge::Task& task, const knowledge::ast::Problem& problem,
      const WorldLayoutOptions& options, const std::map<std::string, LocationInfo>& locations,
      std::vector<TableBox> tables = {});
  // Both: the blocks where the initial knowledge places them must not overlap each other or a
  // table (checked 1 mm shrunk): "world: blocks b1 (at s_b1) and b2 (at s_b2) overlap",
  // "world: block b1 at s_b1 is inside table_P0".

  const WorldLayoutOptions& options() const { return options_; }
  /// Indexed by ObjectId (entries of non-location objects are unused).
  const LocationInfo& location(knowledge::ObjectId l) const { return locations_.at(l); }
  bool is_location(knowledge::ObjectId l) const { return is_location_.at(l) != 0; }
  const std::string& name(knowledge::ObjectId o) const { return task_->objects().at(o).name; }
  const std::vector<TableBox>& tables() const { return tables_; }
  /// The blocks (objects of type `object`).
  const std::vector<knowledge::ObjectId>& blocks() const { return blocks_; }
  /// Locations a block can ever be at (requestedSpaceFor(l) = b in the initial knowledge).
  const std::vector<knowledge::ObjectId>& candidate_locations(knowledge::ObjectId b) const {
    return candidates_.at(b);
  }
  /// Term getObjectLocation(b) and atom inHand(b) (-1 if the task has none).
  knowledge::TermId location_term(knowledge::ObjectId b) const { return location_term_.at(b); }
  knowledge::AtomId in_hand_atom(knowledge::ObjectId b) const { return in_hand_atom_.at(b); }
  /// Blocks some candidate location of which lies within `radius` (m, horizontally) of l and
  /// whose level range intersects; used for footprints.
  std::vector<knowledge::ObjectId> blocks_near(knowledge::ObjectId l, double radius) const;

  /// Where block b is in state s: its known location unless it is known to be in the hand.
  std::optional<knowledge::ObjectId> block_location(const knowledge::KnowledgeState& s,
                                                    knowledge::ObjectId b) const;
  /// Tables (role static, names "table_<name>") and every placed block (role movable, named as
  /// the block) of state s. Only the blocks in `only` when given (others are far away).
  geometry::Scene scene(const knowledge::KnowledgeState& s,
                        const std::vector<knowledge::ObjectId>* only = nullptr) const;
  /// A block's convex set at location l, its half extents reduced by `shrink` (m).
  geometry::ConvexSet block_at(knowledge::ObjectId l, double shrink = 0.0) const;

 private:
  static std::expected<StackingWorld, std::string> build(
      const knowledge::Task& task, const knowledge::ast::Problem& problem,
      const WorldLayoutOptions& options, const std::map<std::string, LocationInfo>* given,
      std::vector<TableBox> given_tables);
  void place_generated(const std::function<int(int)>& root, const std::vector<char>& related,
                       const std::vector<int>& level);
  std::expected<void, std::string> place_explicit(const std::map<std::string, LocationInfo>& given,
                                                  std::vector<TableBox> tables,
                                                  const std::vector<char>& related,
                                                  const std::vector<int>& level);
  std::expected<void, std::string> check_initial_placement() const;

  const knowledge::Task* task_ = nullptr;
  WorldLayoutOptions options_;
  std::vector<LocationInfo> locations_;
  std::vector<char> is_location_;
  std::vector<TableBox> tables_;
  std::vector<knowledge::ObjectId> blocks_;
  std::vector<std::vector<knowledge::ObjectId>> candidates_;
  std::vector<knowledge::TermId> location_term_;
  std::vector<knowledge::AtomId> in_hand_atom_;
};

}  // namespace kvp::server::core
