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
  return build(task, problem, options, nullptr, {});
}

std::expected<StackingWorld, std::string> StackingWorld::create(
    const k::Task& task, const k::ast::Problem& problem, const WorldLayoutOptions& options,
    const std::map<std::string, LocationInfo>& locations, std::vector<TableBox> tables) {
  return build(task, problem, options, &locations, std::move(tables));
}

std::expected<StackingWorld, std::string> StackingWorld::build(
    const k::Task& task, const k::ast::Problem& problem, const WorldLayoutOptions& options,
    const std::map<std::string, LocationInfo>* given, std::vector<TableBox> given_tables) {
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

  if (given != nullptr) {
    if (auto ok = w.place_explicit(*given, std::move(given_tables), related, level); !ok) {
      return std::unexpected(ok.error());
    }
  } else {
    w.place_generated(root, related, level);
  }
  if (auto ok = w.check_initial_placement(); !ok) return std::unexpected(ok.error());
  return w;
}

void StackingWorld::place_generated(const std::function<int(int)>& root,
                                    const std::vector<char>& related,
                                    const std::vector<int>& level) {
  const k::Task& task = *task_;
  const WorldLayoutOptions& options = options_;
  StackingWorld& w = *this;
  const int n = static_cast<int>(task.objects().size());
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
}

std::expected<void, std::string> StackingWorld::place_explicit(
    const std::map<std::string, LocationInfo>& given, std::vector<TableBox> tables,
    const std::vector<char>& related, const std::vector<int>& level) {
  const int n = static_cast<int>(task_->objects().size());
  for (const auto& [name, info] : given) {
    k::ObjectId l = -1;
    for (k::ObjectId o = 0; o < n; ++o) {
      if (task_->objects()[o].name == name) l = o;
    }
    if (l < 0 || !is_location_[l]) {
      return std::unexpected(
          fmt::format("world file: location {}: not a location of the problem", name));
    }
    if (!info.position.allFinite() || !std::isfinite(info.approach_yaw)) {
      return std::unexpected(fmt::format("world file: location {}: pose not finite", name));
    }
  }
  for (k::ObjectId l = 0; l < n; ++l) {
    if (!is_location_[l]) continue;
    const std::string& name = task_->objects()[l].name;
    auto it = given.find(name);
    if (it == given.end()) {
      if (related[l]) {
        return std::unexpected(fmt::format("world file: location {} has no pose", name));
      }
      locations_[l].position = Eigen::Vector3d(0.0, -1.0, 0.0);
      locations_[l].on_floor = true;
      continue;
    }
    locations_[l] = it->second;
    locations_[l].on_floor = !related[l];
  }
  if (!tables.empty()) {
    tables_ = std::move(tables);
    return {};
  }
  // Derived: a table under every location on a table (level 0), from the floor to the block's
  // bottom face, table_depth along x and 0.15 m wide (one pad per distinct position).
  const double half_block = options_.block_size / 2;
  for (k::ObjectId l = 0; l < n; ++l) {
    if (!is_location_[l] || !related[l] || level[l] != 0) continue;
    const Eigen::Vector3d& p = locations_[l].position;
    const bool seen = std::any_of(tables_.begin(), tables_.end(), [&](const TableBox& t) {
      return (t.center.head<2>() - p.head<2>()).norm() < 1e-6;
    });
    if (seen) continue;
    const double top = p.z() - half_block;
    if (!(top > 0)) {
      return std::unexpected(
          fmt::format("world file: location {}: on a table but z = {} (a table needs z > {})",
                      task_->objects()[l].name, p.z(), half_block));
    }
    tables_.push_back({"table_" + task_->objects()[l].name, Eigen::Vector3d(p.x(), p.y(), top / 2),
                       Eigen::Vector3d(options_.table_depth / 2, 0.075, top / 2)});
  }
  return {};
}

std::expected<void, std::string> StackingWorld::check_initial_placement() const {
  // Blocks as the initial knowledge places them, shrunk by 1 mm so resting contact is fine.
  const k::KnowledgeState s = task_->initial_state();
  std::vector<std::pair<k::ObjectId, k::ObjectId>> placed;  // block, location
  for (k::ObjectId b : blocks_) {
    if (auto l = block_location(s, b)) placed.emplace_back(b, *l);
  }
  const double shrink = 0.001;
  for (size_t i = 0; i < placed.size(); ++i) {
    const auto [b, l] = placed[i];
    const g::ConvexSet set = block_at(l, shrink);
    for (size_t j = i + 1; j < placed.size(); ++j) {
      const auto [c, m] = placed[j];
      g::Scene other;
      (void)other.add(name(c), block_at(m, shrink));
      if (other.collides(set)) {
        return std::unexpected(fmt::format("world: blocks {} (at {}) and {} (at {}) overlap",
                                           name(b), name(l), name(c), name(m)));
      }
    }
    for (const auto& t : tables_) {
      g::Scene table;
      g::ConvexSet box({*g::make_box(t.half_extents)});
      (void)box.set_pose(g::make_translation(t.center.x(), t.center.y(), t.center.z()));
      (void)table.add(t.name, std::move(box));
      if (table.collides(set)) {
        return std::unexpected(
            fmt::format("world: block {} at {} is inside {}", name(b), name(l), t.name));
      }
    }
  }
  return {};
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
