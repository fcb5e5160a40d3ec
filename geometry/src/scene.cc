#include "geometry/scene.h"

#include <fcl/broadphase/broadphase_dynamic_AABB_tree.h>
#include <fmt/format.h>
#include <mutex>

#include <algorithm>
#include <map>
#include <set>

#include "fcl_bridge.h"

namespace kvp::geometry {

std::string_view to_string(Role role) {
  switch (role) {
    case Role::kStatic:
      return "static";
    case Role::kMovable:
      return "movable";
    case Role::kRobot:
      return "robot";
    case Role::kSwept:
      return "swept";
    case Role::kViewCone:
      return "view_cone";
  }
  return "unknown";
}

namespace {

struct Entry;
struct Tag {
  Entry* entry;
  std::size_t piece;
};

struct Entry {
  std::string name;
  ConvexSet set;
  Role role;
  std::vector<std::unique_ptr<fcl::CollisionObjectd>> objects;
  std::vector<Tag> tags;
  std::size_t order;
};

const Tag* tag_of(fcl::CollisionObjectd* o) { return static_cast<const Tag*>(o->getUserData()); }

}  // namespace

struct Scene::Impl {
  std::map<std::string, std::unique_ptr<Entry>, std::less<>> entries;
  std::size_t next_order = 0;
  fcl::DynamicAABBTreeCollisionManagerd manager;
  // Queries are const but were seen to disagree when run concurrently on one scene
  // (SceneQueries.ConcurrentConstQueriesAgree failed 19 of 20 runs): FCL's broad phase and
  // narrow phase are not safe for concurrent use here, so queries on one scene are serialised.
  mutable std::recursive_mutex query_mutex;

  const Entry* lookup(std::string_view name) const {
    auto it = entries.find(name);
    return it == entries.end() ? nullptr : it->second.get();
  }

  std::vector<const Entry*> resolve(const Exclusions& ex) const {
    std::vector<const Entry*> out;
    for (const auto& n : ex) {
      if (const Entry* e = lookup(n)) out.push_back(e);
    }
    return out;
  }
};

namespace {

bool excluded(const std::vector<const Entry*>& ex, const Entry* e) {
  return std::find(ex.begin(), ex.end(), e) != ex.end();
}

// The queried set's pieces as FCL objects sharing the pieces' shapes.
std::vector<fcl::CollisionObjectd> query_objects(const ConvexSet& set) {
  std::vector<fcl::CollisionObjectd> objs;
  objs.reserve(set.size());
  for (const auto& p : set.pieces()) {
    objs.emplace_back(std::static_pointer_cast<fcl::CollisionGeometryd>(p.data().fcl), set.pose());
  }
  return objs;
}

struct CollideData {
  const fcl::CollisionObjectd* query;
  const std::vector<const Entry*>* exclude;
  bool stop_at_first;
  bool want_contact;
  bool hit = false;
  std::set<std::string>* names = nullptr;
  std::optional<ScenePenetration>* deepest = nullptr;
  std::size_t query_piece = 0;
};

fcl::CollisionObjectd* other_of(fcl::CollisionObjectd* o1, fcl::CollisionObjectd* o2,
                                const fcl::CollisionObjectd* query) {
  return o1 == query ? o2 : o1;
}

bool collide_cb(fcl::CollisionObjectd* o1, fcl::CollisionObjectd* o2, void* cdata) {
  auto* d = static_cast<CollideData*>(cdata);
  fcl::CollisionObjectd* other = other_of(o1, o2, d->query);
  const Tag* tag = tag_of(other);
  if (!tag || excluded(*d->exclude, tag->entry)) return false;
  if (d->names && d->names->count(tag->entry->name)) return false;
  if (d->want_contact) {
    auto p = detail::fcl_penetration(d->query->collisionGeometry().get(), d->query->getTransform(),
                                     other->collisionGeometry().get(), other->getTransform());
    if (!p) return false;
    d->hit = true;
    if (d->deepest && (!*d->deepest || p->depth > (*d->deepest)->info.depth)) {
      p->piece_a = d->query_piece;
      p->piece_b = tag->piece;
      *d->deepest = ScenePenetration{tag->entry->name, *p};
    }
    return false;
  }
  if (!detail::fcl_collide(d->query->collisionGeometry().get(), d->query->getTransform(),
                           other->collisionGeometry().get(), other->getTransform())) {
    return false;
  }
  d->hit = true;
  if (d->names) d->names->insert(tag->entry->name);
  return d->stop_at_first;
}

struct DistanceData {
  const fcl::CollisionObjectd* query;
  const std::vector<const Entry*>* exclude;
  double max_distance;
  SceneDistance* best;
};

bool distance_cb(fcl::CollisionObjectd* o1, fcl::CollisionObjectd* o2, void* cdata, double& dist) {
  auto* d = static_cast<DistanceData*>(cdata);
  fcl::CollisionObjectd* other = other_of(o1, o2, d->query);
  const Tag* tag = tag_of(other);
  dist = std::min({dist, d->best->distance, d->max_distance});
  if (!tag || excluded(*d->exclude, tag->entry)) return false;
  auto info = detail::fcl_distance(d->query->collisionGeometry().get(), d->query->getTransform(),
                                   other->collisionGeometry().get(), other->getTransform(), true);
  if (info.distance <= d->max_distance && info.distance < d->best->distance) {
    d->best->distance = info.distance;
    d->best->name = tag->entry->name;
    d->best->point_on_set = info.point_a;
    d->best->point_on_object = info.point_b;
    dist = info.distance;
  }
  return d->best->distance <= 0;
}

}  // namespace

Scene::Scene() : impl_(std::make_unique<Impl>()) {}
Scene::~Scene() = default;
Scene::Scene(Scene&&) noexcept = default;
Scene& Scene::operator=(Scene&&) noexcept = default;

Result<void> Scene::add(std::string name, ConvexSet set, Role role) {
  if (name.empty()) return make_error(ErrorCode::kInvalidArgument, "scene object name is empty");
  if (set.empty()) {
    return make_error(ErrorCode::kInvalidArgument,
                      fmt::format("scene object '{}' has no pieces", name));
  }
  if (impl_->entries.count(name)) {
    return make_error(ErrorCode::kDuplicateName,
                      fmt::format("scene already has an object named '{}'", name));
  }
  auto e = std::make_unique<Entry>();
  e->name = name;
  e->set = std::move(set);
  e->role = role;
  e->order = impl_->next_order++;
  e->tags.reserve(e->set.size());
  std::vector<fcl::CollisionObjectd*> raw;
  for (std::size_t i = 0; i < e->set.size(); ++i) {
    e->tags.push_back(Tag{e.get(), i});
    auto obj = std::make_unique<fcl::CollisionObjectd>(
        std::static_pointer_cast<fcl::CollisionGeometryd>(e->set.pieces()[i].data().fcl),
        e->set.pose());
    obj->setUserData(&e->tags.back());
    raw.push_back(obj.get());
    e->objects.push_back(std::move(obj));
  }
  for (auto* o : raw) impl_->manager.registerObject(o);
  impl_->manager.setup();
  impl_->entries.emplace(std::move(name), std::move(e));
  return {};
}

Result<void> Scene::remove(std::string_view name) {
  auto it = impl_->entries.find(name);
  if (it == impl_->entries.end()) {
    return make_error(ErrorCode::kNotFound, fmt::format("no scene object named '{}'", name));
  }
  for (auto& o : it->second->objects) impl_->manager.unregisterObject(o.get());
  impl_->entries.erase(it);
  impl_->manager.setup();
  return {};
}

Result<void> Scene::set_pose(std::string_view name, const Pose& pose) {
  auto it = impl_->entries.find(name);
  if (it == impl_->entries.end()) {
    return make_error(ErrorCode::kNotFound, fmt::format("no scene object named '{}'", name));
  }
  Entry& e = *it->second;
  auto ok = e.set.set_pose(pose);
  if (!ok) return ok;
  std::vector<fcl::CollisionObjectd*> raw;
  for (auto& o : e.objects) {
    o->setTransform(pose);
    o->computeAABB();
    raw.push_back(o.get());
  }
  impl_->manager.update(raw);
  return {};
}

bool Scene::contains(std::string_view name) const { return impl_->lookup(name) != nullptr; }

const ConvexSet* Scene::find(std::string_view name) const {
  const Entry* e = impl_->lookup(name);
  return e ? &e->set : nullptr;
}

Result<Role> Scene::role(std::string_view name) const {
  const Entry* e = impl_->lookup(name);
  if (!e) return make_error(ErrorCode::kNotFound, fmt::format("no scene object named '{}'", name));
  return e->role;
}

std::vector<std::string> Scene::names() const {
  std::vector<const Entry*> es;
  for (const auto& [n, e] : impl_->entries) es.push_back(e.get());
  std::sort(es.begin(), es.end(), [](auto* a, auto* b) { return a->order < b->order; });
  std::vector<std::string> out;
  for (auto* e : es) out.push_back(e->name);
  return out;
}

std::size_t Scene::size() const { return impl_->entries.size(); }

bool Scene::collides(const ConvexSet& set, const Exclusions& exclude) const {
  std::lock_guard query_lock(impl_->query_mutex);
  const auto ex = impl_->resolve(exclude);
  auto objs = query_objects(set);
  for (auto& o : objs) {
    CollideData d{&o, &ex, true, false};
    impl_->manager.collide(&o, &d, collide_cb);
    if (d.hit) return true;
  }
  return false;
}

std::vector<std::string> Scene::colliding(const ConvexSet& set, const Exclusions& exclude) const {
  std::lock_guard query_lock(impl_->query_mutex);
  const auto ex = impl_->resolve(exclude);
  std::set<std::string> names;
  auto objs = query_objects(set);
  for (auto& o : objs) {
    CollideData d{&o, &ex, false, false};
    d.names = &names;
    impl_->manager.collide(&o, &d, collide_cb);
  }
  return {names.begin(), names.end()};
}

SceneDistance Scene::distance(const ConvexSet& set, const Exclusions& exclude,
                              double max_distance) const {
  std::lock_guard query_lock(impl_->query_mutex);
  const auto ex = impl_->resolve(exclude);
  SceneDistance best;
  auto objs = query_objects(set);
  for (auto& o : objs) {
    DistanceData d{&o, &ex, max_distance, &best};
    impl_->manager.distance(&o, &d, distance_cb);
    if (best.distance <= 0) break;
  }
  return best;
}

std::optional<ScenePenetration> Scene::penetration(const ConvexSet& set,
                                                   const Exclusions& exclude) const {
  std::lock_guard query_lock(impl_->query_mutex);
  const auto ex = impl_->resolve(exclude);
  std::optional<ScenePenetration> deepest;
  auto objs = query_objects(set);
  for (std::size_t i = 0; i < objs.size(); ++i) {
    CollideData d{&objs[i], &ex, false, true};
    d.deepest = &deepest;
    d.query_piece = i;
    impl_->manager.collide(&objs[i], &d, collide_cb);
  }
  return deepest;
}

Result<bool> Scene::collides(std::string_view name, const Exclusions& exclude) const {
  std::lock_guard query_lock(impl_->query_mutex);
  const Entry* e = impl_->lookup(name);
  if (!e) return make_error(ErrorCode::kNotFound, fmt::format("no scene object named '{}'", name));
  auto ex = impl_->resolve(exclude);
  ex.push_back(e);
  for (const auto& o : e->objects) {
    CollideData d{o.get(), &ex, true, false};
    impl_->manager.collide(o.get(), &d, collide_cb);
    if (d.hit) return true;
  }
  return false;
}

Result<SceneDistance> Scene::distance(std::string_view name, const Exclusions& exclude) const {
  std::lock_guard query_lock(impl_->query_mutex);
  const Entry* e = impl_->lookup(name);
  if (!e) return make_error(ErrorCode::kNotFound, fmt::format("no scene object named '{}'", name));
  auto ex = impl_->resolve(exclude);
  ex.push_back(e);
  SceneDistance best;
  for (const auto& o : e->objects) {
    DistanceData d{o.get(), &ex, std::numeric_limits<double>::infinity(), &best};
    impl_->manager.distance(o.get(), &d, distance_cb);
    if (best.distance <= 0) break;
  }
  return best;
}

Result<bool> Scene::inside(const ConvexSet& set, std::string_view volume_name,
                           double tolerance) const {
  std::lock_guard query_lock(impl_->query_mutex);
  const Entry* e = impl_->lookup(volume_name);
  if (!e) {
    return make_error(ErrorCode::kNotFound, fmt::format("no scene object named '{}'", volume_name));
  }
  return geometry::inside(set, e->set, tolerance);
}

std::vector<std::pair<std::string, std::string>> Scene::colliding_pairs() const {
  std::lock_guard query_lock(impl_->query_mutex);
  struct PairData {
    std::set<std::pair<std::string, std::string>> pairs;
  } data;
  impl_->manager.collide(
      &data, [](fcl::CollisionObjectd* o1, fcl::CollisionObjectd* o2, void* cdata) {
        auto* d = static_cast<PairData*>(cdata);
        const Tag* t1 = tag_of(o1);
        const Tag* t2 = tag_of(o2);
        if (t1->entry == t2->entry) return false;
        auto key = std::minmax(t1->entry->name, t2->entry->name);
        std::pair<std::string, std::string> p{key.first, key.second};
        if (d->pairs.count(p)) return false;
        if (detail::fcl_collide(o1->collisionGeometry().get(), o1->getTransform(),
                                o2->collisionGeometry().get(), o2->getTransform())) {
          d->pairs.insert(std::move(p));
        }
        return false;
      });
  return {data.pairs.begin(), data.pairs.end()};
}

}  // namespace kvp::geometry
