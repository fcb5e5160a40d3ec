#include "geometry/convex.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "convex_data.h"
#include "point_distance.h"
#include "qhull_wrap.h"

namespace kvp::geometry {
namespace detail {

ConvexPolyhedron ConvexData::make(std::vector<Eigen::Vector3d> vertices,
                                  std::vector<std::vector<int>> faces, std::vector<Plane> planes) {
  auto d = std::make_shared<ConvexData>();
  d->vertices = std::move(vertices);
  d->faces = std::move(faces);
  d->planes = std::move(planes);
  for (const auto& v : d->vertices) d->box.extend(v);
  // Fan triangulation; volume and centroid by the divergence theorem about an inner point.
  Eigen::Vector3d ref = Eigen::Vector3d::Zero();
  for (const auto& v : d->vertices) ref += v;
  ref /= static_cast<double>(d->vertices.size());
  double vol = 0.0;
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const auto& f : d->faces) {
    for (std::size_t k = 1; k + 1 < f.size(); ++k) {
      std::array<int, 3> t{f[0], f[k], f[k + 1]};
      d->triangles.push_back(t);
      const Eigen::Vector3d& a = d->vertices[t[0]];
      const Eigen::Vector3d& b = d->vertices[t[1]];
      const Eigen::Vector3d& e = d->vertices[t[2]];
      d->area += 0.5 * (b - a).cross(e - a).norm();
      const double tv = (a - ref).dot((b - ref).cross(e - ref)) / 6.0;
      vol += tv;
      c += tv * (ref + a + b + e) / 4.0;
    }
  }
  d->volume = vol;
  d->centroid = vol > 0 ? Eigen::Vector3d(c / vol) : ref;
  auto fv = std::make_shared<std::vector<Eigen::Vector3d>>(d->vertices);
  auto ff = std::make_shared<std::vector<int>>();
  for (const auto& f : d->faces) {
    ff->push_back(static_cast<int>(f.size()));
    ff->insert(ff->end(), f.begin(), f.end());
  }
  d->fcl = std::make_shared<fcl::Convexd>(fv, static_cast<int>(d->faces.size()), ff);
  d->fcl->computeLocalAABB();
  return ConvexPolyhedron(std::move(d));
}

}  // namespace detail

namespace {

// Orders a facet's vertices counter-clockwise around its outward normal.
std::vector<int> order_face(const std::vector<int>& ids, const std::vector<Eigen::Vector3d>& pts,
                            const Eigen::Vector3d& n) {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (int i : ids) c += pts[i];
  c /= static_cast<double>(ids.size());
  const Eigen::Vector3d u = n.unitOrthogonal();
  const Eigen::Vector3d v = n.cross(u);
  std::vector<std::pair<double, int>> ang;
  ang.reserve(ids.size());
  for (int i : ids) {
    const Eigen::Vector3d r = pts[i] - c;
    ang.emplace_back(std::atan2(r.dot(v), r.dot(u)), i);
  }
  std::sort(ang.begin(), ang.end());
  std::vector<int> out;
  out.reserve(ids.size());
  for (auto& a : ang) out.push_back(a.second);
  return out;
}

}  // namespace

Result<ConvexPolyhedron> ConvexPolyhedron::from_points(std::span<const Eigen::Vector3d> points,
                                                       const HullOptions& options) {
  for (const auto& p : points) {
    if (!p.allFinite()) {
      return make_error(ErrorCode::kNonFinite, "hull input has NaN or infinite coordinates");
    }
  }
  if (points.size() < 4) {
    return make_error(ErrorCode::kTooFewPoints,
                      fmt::format("a hull needs at least 4 points, got {}", points.size()));
  }
  auto raw = detail::qhull3(points);
  if (!raw) return std::unexpected(raw.error());
  // Compact the vertices and remap facet indices.
  std::vector<int> remap(points.size(), -1);
  std::vector<Eigen::Vector3d> verts;
  verts.reserve(raw->vertex_ids.size());
  for (int id : raw->vertex_ids) {
    remap[id] = static_cast<int>(verts.size());
    verts.push_back(points[id]);
  }
  std::vector<std::vector<int>> faces;
  std::vector<Plane> planes;
  faces.reserve(raw->facets.size());
  planes.reserve(raw->facets.size());
  for (const auto& f : raw->facets) {
    std::vector<int> ids;
    ids.reserve(f.vertices.size());
    for (int id : f.vertices) ids.push_back(remap[id]);
    faces.push_back(order_face(ids, verts, f.normal));
    planes.push_back(Plane{f.normal, f.offset});
  }
  // Thickness: the smallest extent along a face normal.
  double thickness = std::numeric_limits<double>::infinity();
  for (const auto& pl : planes) {
    double lo = std::numeric_limits<double>::infinity();
    for (const auto& v : verts) lo = std::min(lo, pl.normal.dot(v));
    thickness = std::min(thickness, pl.offset - lo);
  }
  auto poly = detail::ConvexData::make(std::move(verts), std::move(faces), std::move(planes));
  if (!(poly.volume() >= options.min_volume) || !(thickness >= options.min_thickness)) {
    return make_error(
        ErrorCode::kDegenerate,
        fmt::format("hull has volume {:.3g} m^3 and thickness {:.3g} m (minimum "
                    "{:.3g} m^3, {:.3g} m)",
                    poly.volume(), thickness, options.min_volume, options.min_thickness));
  }
  return poly;
}

Result<ConvexPolyhedron> ConvexPolyhedron::from_planes(std::span<const Plane> planes,
                                                       const Eigen::Vector3d& interior,
                                                       const HullOptions& options) {
  if (!interior.allFinite()) {
    return make_error(ErrorCode::kNonFinite, "interior point has NaN or infinite coordinates");
  }
  if (planes.size() < 4) {
    return make_error(
        ErrorCode::kTooFewPoints,
        fmt::format("a bounded polyhedron needs at least 4 planes, got {}", planes.size()));
  }
  // Polar duality about the interior point: plane n.x <= d  <->  dual point n / (d - n.c).
  std::vector<Eigen::Vector3d> dual;
  dual.reserve(planes.size());
  for (const auto& p : planes) {
    if (!p.normal.allFinite() || !std::isfinite(p.offset)) {
      return make_error(ErrorCode::kNonFinite, "plane has NaN or infinite coefficients");
    }
    const double len = p.normal.norm();
    if (len <= 0) return make_error(ErrorCode::kInvalidArgument, "plane with zero normal");
    const double slack = (p.offset - p.normal.dot(interior)) / len;
    if (!(slack > 0)) {
      return make_error(
          ErrorCode::kInvalidArgument,
          fmt::format("interior point is not strictly inside a plane (slack {:.3g} m)", slack));
    }
    dual.push_back(p.normal / len / slack);
  }
  auto raw = detail::qhull3(dual);
  if (!raw) {
    return make_error(raw.error().code, "half-space intersection: " + raw.error().message);
  }
  std::vector<Eigen::Vector3d> verts;
  verts.reserve(raw->facets.size());
  for (const auto& f : raw->facets) {
    if (!(f.offset > 1e-12)) {
      return make_error(ErrorCode::kDegenerate, "half-space intersection is unbounded");
    }
    verts.push_back(interior + f.normal / f.offset);
  }
  return from_points(verts, options);
}

const std::vector<Eigen::Vector3d>& ConvexPolyhedron::vertices() const { return data_->vertices; }
const std::vector<std::vector<int>>& ConvexPolyhedron::faces() const { return data_->faces; }
const std::vector<Plane>& ConvexPolyhedron::planes() const { return data_->planes; }
const std::vector<std::array<int, 3>>& ConvexPolyhedron::triangles() const {
  return data_->triangles;
}
double ConvexPolyhedron::volume() const { return data_->volume; }
double ConvexPolyhedron::surface_area() const { return data_->area; }
Eigen::Vector3d ConvexPolyhedron::centroid() const { return data_->centroid; }
Aabb ConvexPolyhedron::aabb() const { return data_->box; }

Aabb ConvexPolyhedron::aabb(const Pose& pose) const {
  Aabb box;
  for (const auto& v : data_->vertices) box.extend(pose * v);
  return box;
}

Result<ConvexPolyhedron> ConvexPolyhedron::transformed(const Pose& pose) const {
  auto ok = validate_pose(pose);
  if (!ok) return std::unexpected(ok.error());
  std::vector<Eigen::Vector3d> verts;
  verts.reserve(data_->vertices.size());
  for (const auto& v : data_->vertices) verts.push_back(pose * v);
  std::vector<Plane> planes;
  planes.reserve(data_->planes.size());
  for (const auto& p : data_->planes) {
    const Eigen::Vector3d n = pose.linear() * p.normal;
    planes.push_back(Plane{n, p.offset + n.dot(pose.translation())});
  }
  return detail::ConvexData::make(std::move(verts), data_->faces, std::move(planes));
}

bool ConvexPolyhedron::contains(const Eigen::Vector3d& p, double tolerance) const {
  for (const auto& pl : data_->planes) {
    if (pl.signed_distance(p) > tolerance) return false;
  }
  return true;
}

double ConvexPolyhedron::plane_distance(const Eigen::Vector3d& p) const {
  double d = -std::numeric_limits<double>::infinity();
  for (const auto& pl : data_->planes) d = std::max(d, pl.signed_distance(p));
  return d;
}

double ConvexPolyhedron::distance(const Eigen::Vector3d& p) const {
  if (plane_distance(p) <= 0) return 0.0;
  double best = std::numeric_limits<double>::infinity();
  for (const auto& t : data_->triangles) {
    best =
        std::min(best, detail::point_triangle_distance(
                           p, data_->vertices[t[0]], data_->vertices[t[1]], data_->vertices[t[2]]));
  }
  return best;
}

Result<ConvexPolyhedron> ConvexPolyhedron::inflated(double r) const {
  if (!std::isfinite(r) || r < 0) {
    return make_error(ErrorCode::kInvalidArgument,
                      fmt::format("inflation radius must be finite and >= 0, got {}", r));
  }
  if (r == 0) return *this;
  std::vector<Plane> planes = data_->planes;
  for (auto& p : planes) p.offset += r;
  return from_planes(planes, data_->centroid);
}

Result<ConvexPolyhedron> ConvexPolyhedron::reduced(std::size_t max_vertices,
                                                   double* max_error) const {
  if (max_vertices < 4) {
    return make_error(ErrorCode::kInvalidArgument,
                      fmt::format("a vertex budget must be >= 4, got {}", max_vertices));
  }
  const auto& v = data_->vertices;
  if (v.size() <= max_vertices) {
    if (max_error) *max_error = 0.0;
    return *this;
  }
  const std::size_t n = v.size();
  std::vector<char> chosen(n, 0);
  std::vector<Eigen::Vector3d> pts;
  auto pick = [&](std::size_t i) {
    chosen[i] = 1;
    pts.push_back(v[i]);
  };
  // Initial tetrahedron: far from centroid, far from that, far from the line, far from the plane.
  auto argmax = [&](auto&& score) {
    std::size_t best = 0;
    double bs = -1;
    for (std::size_t i = 0; i < n; ++i) {
      if (chosen[i]) continue;
      const double s = score(v[i]);
      if (s > bs) {
        bs = s;
        best = i;
      }
    }
    return best;
  };
  const Eigen::Vector3d c = data_->centroid;
  pick(argmax([&](const Eigen::Vector3d& p) { return (p - c).squaredNorm(); }));
  const Eigen::Vector3d a = pts[0];
  pick(argmax([&](const Eigen::Vector3d& p) { return (p - a).squaredNorm(); }));
  const Eigen::Vector3d ab = (pts[1] - a).normalized();
  pick(argmax([&](const Eigen::Vector3d& p) { return (p - a).cross(ab).squaredNorm(); }));
  const Eigen::Vector3d nrm = (pts[1] - a).cross(pts[2] - a).normalized();
  pick(argmax([&](const Eigen::Vector3d& p) { return std::abs((p - a).dot(nrm)); }));
  auto hull = from_points(pts);
  if (!hull) return std::unexpected(hull.error());
  while (pts.size() < max_vertices) {
    std::size_t best = n;
    double bd = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      if (chosen[i]) continue;
      const double d = hull->plane_distance(v[i]);
      if (d > bd) {
        bd = d;
        best = i;
      }
    }
    if (best == n) break;  // everything left is inside already
    pick(best);
    auto next = from_points(pts);
    if (!next) return std::unexpected(next.error());
    hull = std::move(next);
  }
  if (max_error) {
    double e = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      if (!chosen[i]) e = std::max(e, hull->distance(v[i]));
    }
    *max_error = e;
  }
  return hull;
}

}  // namespace kvp::geometry
