#include "server/core/geometric_world.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <numeric>

#include <fmt/format.h>

#include "geometry/shapes.h"

namespace kvp::server::core {

namespace k = kvp::knowledge;
namespace g = kvp::geometry;

namespace {

int find_type(const k::Task& task, const std::string& name) {
  const auto& types = task.types();
  auto it = std::find(types.begin(), types.end(), name);
  return it == types.end() ? -1 : static_cast<int>(it - types.begin());
}

}  // namespace

std::expected<StackingWorld, std::string> StackingWorld::create(const k::Task& task,
                                                                const k::ast::Problem& problem,
                                                                const WorldLayoutOptions& options) {
  StackingWorld w;
  w.task_ = &task;
  w.options_ = options;
  const int n = static_cast<int>(task.objects().size());
  const int location_type = find_type(task, "location");
  const int object_type = find_type(task, "object");
  w.locations_.assign(n, {});
  w.is_location_.assign(n, 0);
  w.candidates_.assign(n, {});
  w.location_term_.assign(n, -1);
  w.in_hand_atom_.assign(n, -1);
  for (k::ObjectId o = 0; o < n; ++o) {
    const auto& obj = task.objects()[o];
    if (obj.runtime_of) continue;
    if (obj.type == location_type) w.is_location_[o] = 1;
    if (obj.type == object_type) w.blocks_.push_back(o);
  }

  // Static relations from the initial knowledge.
  std::vector<int> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  std::function<int(int)> root = [&](int x) {
    return parent[x] == x ? x : parent[x] = root(parent[x]);
  };
  std::vector<int> rests_on(n, -1);
  std::vector<char> on_table(n, 0), related(n, 0);
  std::map<std::string, k::ObjectId> by_name;
  for (k::ObjectId o = 0; o < n; ++o) by_name[task.objects()[o].name] = o;
  auto id = [&](const k::ast::Term& t) -> int {
    auto it = by_name.find(t.name);
    return it == by_name.end() ? -1 : it->second;
  };
  for (const auto& item : problem.init) {
    if (item.kind != k::ast::InitItem::Kind::kK || item.lits.size() != 1) continue;
    const auto& lit = item.lits[0];
    if (lit.negated) continue;
    const auto& atom = lit.atom;
    std::vector<int> args;
    for (const auto& a : atom.args) args.push_back(id(a));
    if (std::find(args.begin(), args.end(), -1) != args.end()) continue;
    if (atom.name == "onTable" && args.size() == 1 && !lit.value) {
      on_table[args[0]] = 1;
      related[args[0]] = 1;
    } else if ((atom.name == "restsOn" || atom.name == "overlaps") && args.size() == 2 &&
               !lit.value) {
      parent[root(args[0])] = root(args[1]);
      related[args[0]] = related[args[1]] = 1;
      if (atom.name == "restsOn") rests_on[args[0]] = args[1];
    } else if (atom.name == "requestedSpaceFor" && args.size() == 1 && lit.value) {
      const int v = id(*lit.value);
      if (v >= 0) w.candidates_[v].push_back(args[0]);
    }
  }
  for (k::TermId t = 0; t < task.num_terms(); ++t) {
    const auto& term = task.terms()[t];
    if (term.function == "getObjectLocation") w.location_term_[term.args[0]] = t;
  }
  for (k::AtomId a = 0; a < task.num_atoms(); ++a) {
    const auto& atom = task.atoms()[a];
    if (atom.predicate == "inHand") w.in_hand_atom_[atom.args[0]] = a;
  }

  // Levels.
  std::vector<int> level(n, -1);
  for (k::ObjectId l = 0; l < n; ++l) {
    if (!w.is_location_[l] || !related[l]) continue;
    int depth = 0;
    int x = l;
    while (!on_table[x] && rests_on[x] >= 0 && depth <= n) {
      x = rests_on[x];
      ++depth;
    }
    if (depth > n) {
      return std::unexpected(
          fmt::format("location {}: restsOn relations form a cycle", task.objects()[l].name));
    }
    level[l] = depth;
  }

  // Positions: group the related locations by their root.
  std::map<int, std::vector<k::ObjectId>> groups;
  for (k::ObjectId l = 0; l < n; ++l) {
    if (w.is_location_[l] && related[l]) groups[root(l)].push_back(l);
  }
  std::vector<std::vector<k::ObjectId>> parking, stacks;
  for (auto& [r, members] : groups) {
    const bool is_parking = std::all_of(members.begin(), members.end(), [&](k::ObjectId l) {
      return task.objects()[l].name.starts_with("p_");
    });
    (is_parking ? parking : stacks).push_back(members);
  }
  std::stable_sort(stacks.begin(), stacks.end(),
                   [](const auto& a, const auto& b) { return a.size() > b.size(); });
  std::sort(parking.begin(), parking.end(), [&](const auto& a, const auto& b) {
    const auto &na = task.objects()[a[0]].name, &nb = task.objects()[b[0]].name;
    return std::pair(na.size(), na) < std::pair(nb.size(), nb);
  });
  const double half_block = options.block_size / 2;
  const double half_depth = options.table_depth / 2;
  auto place = [&](const std::vector<k::ObjectId>& members, double x, double y) {
    for (k::ObjectId l : members) {
      w.locations_[l].position =
          Eigen::Vector3d(x, y, options.table_top + half_block + level[l] * options.block_size);
    }
  };
  const double table_z = options.table_top / 2;
  double p0_min_y = -0.15;
  for (size_t i = 0; i < parking.size(); ++i) {
    const double y = -0.30 - 0.15 * static_cast<double>(i);
    place(parking[i], 1.0, y);
    p0_min_y = std::min(p0_min_y, y - 0.10);
  }
  for (size_t k = 0; k < stacks.size(); ++k) {
    const double y = 1.0 * static_cast<double>(k);
    place(stacks[k], 1.0, y);
    if (k > 0) {
      w.tables_.push_back({fmt::format("table_T{}", k), Eigen::Vector3d(1.0, y, table_z),
                           Eigen::Vector3d(half_depth, 0.15, table_z)});
    }
  }
  // P0 spans the first stack and every parking place.
  const double p0_max_y = 0.15;
  w.tables_.insert(w.tables_.begin(),
                   {"table_P0", Eigen::Vector3d(1.0, (p0_min_y + p0_max_y) / 2, table_z),
                    Eigen::Vector3d(half_depth, (p0_max_y - p0_min_y) / 2, table_z)});
  for (k::ObjectId l = 0; l < n; ++l) {
    if (w.is_location_[l] && !related[l]) {
      w.locations_[l].position = Eigen::Vector3d(0.0, -1.0, 0.0);
      w.locations_[l].on_floor = true;
    }
  }
  return w;
}

std::vector<k::ObjectId> StackingWorld::blocks_near(k::ObjectId l, double radius) const {
  std::vector<k::ObjectId> out;
  const Eigen::Vector2d p = locations_.at(l).position.head<2>();
  for (k::ObjectId b : blocks_) {
    for (k::ObjectId m : candidates_[b]) {
      if ((locations_[m].position.head<2>() - p).norm() <= radius) {
        out.push_back(b);
        break;
      }
    }
  }
  return out;
}

std::optional<k::ObjectId> StackingWorld::block_location(const k::KnowledgeState& s,
                                                         k::ObjectId b) const {
  if (in_hand_atom_[b] >= 0 && s.kf(in_hand_atom_[b]) == k::Truth::kTrue) return std::nullopt;
  if (location_term_[b] < 0) return std::nullopt;
  const k::ObjectId l = s.value(location_term_[b]);
  if (l == k::kNoObject || !is_location_.at(l) || locations_[l].on_floor) return std::nullopt;
  return l;
}

g::ConvexSet StackingWorld::block_at(k::ObjectId l, double shrink) const {
  const double h = options_.block_size / 2 - shrink;
  // make_box only fails for non-positive sizes, which the options never give.
  g::ConvexSet set({*g::make_box(Eigen::Vector3d::Constant(h))});
  (void)set.set_pose(g::make_translation(
      locations_.at(l).position.x(), locations_.at(l).position.y(), locations_.at(l).position.z()));
  return set;
}

g::Scene StackingWorld::scene(const k::KnowledgeState& s,
                              const std::vector<k::ObjectId>* only) const {
  g::Scene scene;
  for (const auto& t : tables_) {
    g::ConvexSet set({*g::make_box(t.half_extents)});
    (void)set.set_pose(g::make_translation(t.center.x(), t.center.y(), t.center.z()));
    (void)scene.add(t.name, std::move(set), g::Role::kStatic);
  }
  const auto& which = only != nullptr ? *only : blocks_;
  for (k::ObjectId b : which) {
    if (auto l = block_location(s, b)) {
      (void)scene.add(task_->objects()[b].name, block_at(*l), g::Role::kMovable);
    }
  }
  return scene;
}

}  // namespace kvp::server::core
