#include "geometry/decompose.h"

#include <fmt/format.h>
#include <hacdHACD.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <mutex>
#include <numbers>
#include <random>
#include <set>
#include <sstream>
#include <unordered_map>

#include "point_distance.h"

namespace kvp::geometry {
namespace {

constexpr std::uint32_t kCacheVersion = 1;

// --- HACD -----------------------------------------------------------------------------------

// Bullet's HACD keeps global state (a cancel flag); one decomposition at a time.
std::mutex& hacd_mutex() {
  static std::mutex m;
  return m;
}

// Cluster index per triangle of `mesh`.
Result<std::vector<long>> run_hacd(const TriangleMesh& mesh, std::size_t min_clusters,
                                   double concavity_m, std::size_t max_vertices,
                                   std::size_t* clusters) {
  std::vector<HACD::Vec3<HACD::Real>> pts;
  pts.reserve(mesh.vertices.size());
  for (const auto& v : mesh.vertices) pts.emplace_back(v.x(), v.y(), v.z());
  std::vector<HACD::Vec3<long>> tris;
  tris.reserve(mesh.triangles.size());
  for (const auto& t : mesh.triangles) tris.emplace_back(t[0], t[1], t[2]);
  const double diag = mesh.bounds().diagonal().norm();
  const double scale = 1000.0;  // HACD normalises the mesh to a diagonal of 2 * scale
  std::lock_guard<std::mutex> lock(hacd_mutex());
  HACD::HACD hacd;
  hacd.SetPoints(pts.data());
  hacd.SetNPoints(pts.size());
  hacd.SetTriangles(tris.data());
  hacd.SetNTriangles(tris.size());
  hacd.SetScaleFactor(scale);
  hacd.SetCompacityWeight(0.1);
  hacd.SetVolumeWeight(0.0);
  hacd.SetConnectDist(30.0);  // join components closer than 1.5 % of the diagonal
  hacd.SetNClusters(min_clusters);
  hacd.SetNVerticesPerCH(std::max<std::size_t>(max_vertices, 32));  // HACD's own hulls: unused
  hacd.SetConcavity(std::isfinite(concavity_m) ? concavity_m * 2 * scale / diag : 1e30);
  hacd.SetAddExtraDistPoints(false);  // O(n^2) ray casts
  hacd.SetAddNeighboursDistPoints(false);
  hacd.SetAddFacesPoints(true);
  if (!hacd.Compute(false, false)) {
    return make_error(ErrorCode::kDecompositionFailed, "HACD rejected the mesh");
  }
  *clusters = hacd.GetNClusters();
  const long* part = hacd.GetPartition();
  return std::vector<long>(part, part + tris.size());
}

struct Cluster {
  std::vector<Eigen::Vector3d> points;  // hull vertices once hulled
  std::optional<ConvexPolyhedron> hull;
  std::set<std::size_t> neighbours;
  bool alive = true;
};

Result<ConvexPolyhedron> hull_of(const std::vector<Eigen::Vector3d>& pts) {
  return ConvexPolyhedron::from_points(pts);
}

// Clusters from a triangle partition, flat clusters folded into a neighbour, then greedy merging
// of adjacent clusters (least hull-volume increase) down to max_pieces.
Result<std::vector<ConvexPolyhedron>> build_pieces(const TriangleMesh& mesh,
                                                   const std::vector<long>& part,
                                                   std::size_t max_pieces) {
  long k = 0;
  for (long c : part) k = std::max(k, c + 1);
  std::vector<Cluster> cl(static_cast<std::size_t>(k));
  std::vector<std::set<std::uint32_t>> verts(cl.size());
  std::unordered_map<std::uint64_t, long> edge_owner;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const long c = part[t];
    for (int e = 0; e < 3; ++e) {
      std::uint32_t a = mesh.triangles[t][e], b = mesh.triangles[t][(e + 1) % 3];
      verts[c].insert(a);
      if (a > b) std::swap(a, b);
      const std::uint64_t key = (static_cast<std::uint64_t>(a) << 32) | b;
      auto [it, fresh] = edge_owner.emplace(key, c);
      if (!fresh && it->second != c) {
        cl[c].neighbours.insert(static_cast<std::size_t>(it->second));
        cl[it->second].neighbours.insert(static_cast<std::size_t>(c));
      }
    }
  }
  for (std::size_t c = 0; c < cl.size(); ++c) {
    for (auto v : verts[c]) cl[c].points.push_back(mesh.vertices[v]);
  }
  auto centroid = [](const std::vector<Eigen::Vector3d>& p) {
    Eigen::Vector3d s = Eigen::Vector3d::Zero();
    for (const auto& x : p) s += x;
    return Eigen::Vector3d(s / std::max<std::size_t>(1, p.size()));
  };
  auto merge_into = [&](std::size_t dst, std::size_t src) {
    cl[dst].points.insert(cl[dst].points.end(), cl[src].points.begin(), cl[src].points.end());
    for (auto n : cl[src].neighbours) {
      if (n == dst) continue;
      cl[n].neighbours.erase(src);
      cl[n].neighbours.insert(dst);
      cl[dst].neighbours.insert(n);
    }
    cl[dst].neighbours.erase(src);
    cl[src].alive = false;
    cl[src].points.clear();
    cl[src].hull.reset();
    cl[dst].hull.reset();
  };
  auto rehull = [&](std::size_t c) -> bool {
    auto h = hull_of(cl[c].points);
    if (!h) return false;
    cl[c].points = h->vertices();
    cl[c].hull = std::move(*h);
    return true;
  };
  // Hull every cluster; fold flat ones into the nearest neighbour (or nearest cluster).
  bool changed = true;
  while (changed) {
    changed = false;
    for (std::size_t c = 0; c < cl.size(); ++c) {
      if (!cl[c].alive || cl[c].hull) continue;
      if (rehull(c)) continue;
      const Eigen::Vector3d cc = centroid(cl[c].points);
      std::size_t best = cl.size();
      double bd = std::numeric_limits<double>::infinity();
      auto consider = [&](std::size_t n) {
        if (n == c || !cl[n].alive) return;
        const double d = (centroid(cl[n].points) - cc).squaredNorm();
        if (d < bd) {
          bd = d;
          best = n;
        }
      };
      for (auto n : cl[c].neighbours) consider(n);
      if (best == cl.size()) {
        for (std::size_t n = 0; n < cl.size(); ++n) consider(n);
      }
      if (best == cl.size()) {
        return make_error(ErrorCode::kDegenerate,
                          "mesh spans no volume (flat, or smaller than the hull minimum of "
                          "1e-12 m^3): no convex piece can be built");
      }
      merge_into(best, c);
      changed = true;
    }
  }
  auto alive_count = [&] {
    return static_cast<std::size_t>(
        std::count_if(cl.begin(), cl.end(), [](const Cluster& c) { return c.alive; }));
  };
  // Greedy merging of adjacent pairs (any pairs if no adjacency is left).
  std::map<std::pair<std::size_t, std::size_t>, double> cost;
  auto pair_cost = [&](std::size_t a, std::size_t b) {
    auto key = std::minmax(a, b);
    auto it = cost.find({key.first, key.second});
    if (it != cost.end()) return it->second;
    std::vector<Eigen::Vector3d> pts = cl[a].points;
    pts.insert(pts.end(), cl[b].points.begin(), cl[b].points.end());
    auto h = hull_of(pts);
    const double c = h ? h->volume() - cl[a].hull->volume() - cl[b].hull->volume()
                       : std::numeric_limits<double>::infinity();
    cost[{key.first, key.second}] = c;
    return c;
  };
  while (alive_count() > max_pieces) {
    std::size_t ba = 0, bb = 0;
    double best = std::numeric_limits<double>::infinity();
    bool any_adjacent = false;
    for (std::size_t a = 0; a < cl.size(); ++a) {
      if (!cl[a].alive) continue;
      for (auto b : cl[a].neighbours) {
        if (b <= a || !cl[b].alive) continue;
        any_adjacent = true;
        const double c = pair_cost(a, b);
        if (c < best) {
          best = c;
          ba = a;
          bb = b;
        }
      }
    }
    if (!any_adjacent) {
      // Disconnected clusters: merge the two with the closest hull centroids (no hulls needed).
      for (std::size_t a = 0; a < cl.size(); ++a) {
        for (std::size_t b = a + 1; b < cl.size(); ++b) {
          if (!cl[a].alive || !cl[b].alive) continue;
          const double c = (cl[a].hull->centroid() - cl[b].hull->centroid()).squaredNorm();
          if (c < best) {
            best = c;
            ba = a;
            bb = b;
          }
        }
      }
    }
    if (!std::isfinite(best)) {
      return make_error(ErrorCode::kDecompositionFailed, "could not merge clusters");
    }
    merge_into(ba, bb);
    for (auto it = cost.begin(); it != cost.end();) {
      if (it->first.first == ba || it->first.second == ba || it->first.first == bb ||
          it->first.second == bb) {
        it = cost.erase(it);
      } else {
        ++it;
      }
    }
    if (!rehull(ba)) return make_error(ErrorCode::kDecompositionFailed, "merged hull failed");
  }
  std::vector<ConvexPolyhedron> out;
  for (auto& c : cl) {
    if (c.alive) out.push_back(*c.hull);
  }
  return out;
}

// --- quality --------------------------------------------------------------------------------

struct SurfaceSampler {
  std::vector<double> cumulative;
  std::vector<std::array<Eigen::Vector3d, 3>> tris;
  void add(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
    const double area = 0.5 * (b - a).cross(c - a).norm();
    if (!(area > 0)) return;
    cumulative.push_back((cumulative.empty() ? 0.0 : cumulative.back()) + area);
    tris.push_back({a, b, c});
  }
  std::vector<Eigen::Vector3d> sample(std::size_t n, std::mt19937_64& rng) const {
    std::vector<Eigen::Vector3d> out;
    if (tris.empty()) return out;
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (std::size_t i = 0; i < n; ++i) {
      const double r = u(rng) * cumulative.back();
      const std::size_t t = std::min<std::size_t>(
          tris.size() - 1,
          static_cast<std::size_t>(std::upper_bound(cumulative.begin(), cumulative.end(), r) -
                                   cumulative.begin()));
      double s = u(rng), q = u(rng);
      if (s + q > 1) {
        s = 1 - s;
        q = 1 - q;
      }
      const auto& [a, b, c] = tris[t];
      out.push_back(a + s * (b - a) + q * (c - a));
    }
    return out;
  }
};

double winding_number(const TriangleMesh& m, const Eigen::Vector3d& p) {
  double total = 0;
  for (const auto& t : m.triangles) {
    const Eigen::Vector3d a = m.vertices[t[0]] - p, b = m.vertices[t[1]] - p,
                          c = m.vertices[t[2]] - p;
    const double la = a.norm(), lb = b.norm(), lc = c.norm();
    const double num = a.dot(b.cross(c));
    const double den = la * lb * lc + a.dot(b) * lc + a.dot(c) * lb + b.dot(c) * la;
    total += 2 * std::atan2(num, den);
  }
  return total / (4 * std::numbers::pi);
}

double mesh_surface_distance(const TriangleMesh& m, const Eigen::Vector3d& p) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& t : m.triangles) {
    best = std::min(best, detail::point_triangle_distance(p, m.vertices[t[0]], m.vertices[t[1]],
                                                          m.vertices[t[2]]));
  }
  return best;
}

// --- hashing and cache ----------------------------------------------------------------------

struct Hasher {
  std::uint64_t a = 1469598103934665603ULL, b = 0x9E3779B97F4A7C15ULL;
  void bytes(const void* data, std::size_t n) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < n; ++i) {
      a = (a ^ p[i]) * 1099511628211ULL;
      b = (b ^ p[i]) * 0x100000001B3ULL + 0x2545F4914F6CDD1DULL;
      b ^= b >> 29;
    }
  }
  template <class T>
  void value(const T& v) {
    bytes(&v, sizeof(T));
  }
  std::string hex() const { return fmt::format("{:016x}{:016x}", a, b); }
};

void hash_params(Hasher& h, const DecompositionParams& p) {
  h.value(kCacheVersion);
  h.value(p.max_pieces);
  h.value(p.concavity);
  h.value(p.max_vertices_per_piece);
  h.value(p.target_triangles);
  h.value(p.simplify_error);
  h.value(p.max_boundary_fraction);
  h.value(p.max_non_manifold_fraction);
  h.value(p.quality_samples);
  h.value(p.seed);
}

template <class T>
void put(std::ostream& o, const T& v) {
  o.write(reinterpret_cast<const char*>(&v), sizeof(T));
}
template <class T>
bool get(std::istream& i, T& v) {
  return static_cast<bool>(i.read(reinterpret_cast<char*>(&v), sizeof(T)));
}

}  // namespace

// --- public ---------------------------------------------------------------------------------

std::string QualityReport::to_json() const {
  std::string v;
  for (std::size_t i = 0; i < vertices_per_piece.size(); ++i) {
    v += fmt::format("{}{}", i ? ", " : "", vertices_per_piece[i]);
  }
  return fmt::format(
      "{{\"pieces\": {}, \"vertices_per_piece\": [{}], \"input_triangles\": {}, "
      "\"simplified_triangles\": {}, \"hacd_clusters\": {}, \"hausdorff_mesh_to_pieces_m\": "
      "{:.6f}, "
      "\"hausdorff_pieces_to_mesh_m\": {:.6f}, \"mean_mesh_to_pieces_m\": {:.6f}, "
      "\"volume_ratio\": {:.4f}, \"max_reduction_error_m\": {:.6f}, \"seconds\": {:.4f}, "
      "\"from_cache\": {}}}",
      pieces, v, input_triangles, simplified_triangles, hacd_clusters, hausdorff_mesh_to_pieces,
      hausdorff_pieces_to_mesh, mean_mesh_to_pieces, volume_ratio, max_reduction_error, seconds,
      from_cache);
}

std::string QualityReport::to_text() const {
  std::size_t maxv = 0;
  for (auto n : vertices_per_piece) maxv = std::max(maxv, n);
  return fmt::format(
      "pieces {} (max {} vertices), triangles {} -> {}, HACD clusters {}, Hausdorff mesh->pieces "
      "{:.1f} mm, pieces->mesh {:.1f} mm, mean {:.1f} mm, volume ratio {:.3f}, {:.3f} s{}",
      pieces, maxv, input_triangles, simplified_triangles, hacd_clusters,
      hausdorff_mesh_to_pieces * 1e3, hausdorff_pieces_to_mesh * 1e3, mean_mesh_to_pieces * 1e3,
      volume_ratio, seconds, from_cache ? " (cache)" : "");
}

void evaluate_quality(const TriangleMesh& mesh, const ConvexSet& set, std::size_t samples,
                      std::uint64_t seed, QualityReport& report) {
  std::mt19937_64 rng(seed);
  SurfaceSampler ms;
  for (const auto& t : mesh.triangles) {
    ms.add(mesh.vertices[t[0]], mesh.vertices[t[1]], mesh.vertices[t[2]]);
  }
  const ConvexSet world = set.in_world();
  std::vector<Aabb> boxes;
  for (const auto& p : world.pieces()) boxes.push_back(p.aabb());
  double hmax = 0, hsum = 0;
  const auto mpts = ms.sample(samples, rng);
  for (const auto& p : mpts) {
    double d = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < world.size() && d > 0; ++i) {
      if (boxes[i].exteriorDistance(p) >= d) continue;
      d = std::min(d, world.pieces()[i].distance(p));
    }
    hmax = std::max(hmax, d);
    hsum += d;
  }
  report.hausdorff_mesh_to_pieces = hmax;
  report.mean_mesh_to_pieces = mpts.empty() ? 0.0 : hsum / static_cast<double>(mpts.size());
  SurfaceSampler ps;
  for (const auto& piece : world.pieces()) {
    for (const auto& t : piece.triangles()) {
      ps.add(piece.vertices()[t[0]], piece.vertices()[t[1]], piece.vertices()[t[2]]);
    }
  }
  double back = 0;
  for (const auto& p : ps.sample(samples, rng)) {
    const double d = mesh_surface_distance(mesh, p);
    if (d < 1e-6 || d <= back) continue;  // on the surface, or cannot raise the maximum
    if (std::abs(winding_number(mesh, p)) > 0.5) continue;  // inside the mesh
    back = std::max(back, d);
  }
  report.hausdorff_pieces_to_mesh = back;
  const double mv = std::abs(mesh.volume());
  report.volume_ratio = mv > 0 ? set.volume() / mv : 0.0;
}

Result<Decomposition> decompose(const TriangleMesh& mesh, const DecompositionParams& p) {
  if (p.max_pieces < 1 || p.max_vertices_per_piece < 4 || !std::isfinite(p.concavity) ||
      p.concavity <= 0 || !std::isfinite(p.simplify_error) || p.simplify_error < 0) {
    return make_error(
        ErrorCode::kInvalidArgument,
        fmt::format("decomposition needs max_pieces >= 1, max_vertices_per_piece "
                    ">= 4, concavity > 0, simplify_error >= 0 (got {}, {}, {}, {})",
                    p.max_pieces, p.max_vertices_per_piece, p.concavity, p.simplify_error));
  }
  if (mesh.empty()) return make_error(ErrorCode::kEmptyMesh, "mesh has no triangles");
  for (const auto& v : mesh.vertices) {
    if (!v.allFinite()) return make_error(ErrorCode::kNonFinite, "mesh vertex is NaN or infinite");
  }
  for (const auto& t : mesh.triangles) {
    for (auto i : t) {
      if (i >= mesh.vertices.size()) {
        return make_error(
            ErrorCode::kInvalidArgument,
            fmt::format("triangle index {} out of range ({} vertices)", i, mesh.vertices.size()));
      }
    }
  }
  const auto t0 = std::chrono::steady_clock::now();
  const MeshCheck check = check_mesh(mesh);
  if (check.degenerate_triangles == check.triangles) {
    return make_error(ErrorCode::kDegenerate, "every triangle of the mesh has zero area");
  }
  const double edges = static_cast<double>(std::max<std::size_t>(1, check.edges));
  if (static_cast<double>(check.non_manifold_edges) > p.max_non_manifold_fraction * edges) {
    return make_error(ErrorCode::kNonManifold,
                      fmt::format("{} of {:.0f} edges are shared by more than two triangles "
                                  "(limit: a fraction {:g})",
                                  check.non_manifold_edges, edges, p.max_non_manifold_fraction));
  }
  if (static_cast<double>(check.boundary_edges) > p.max_boundary_fraction * edges) {
    return make_error(ErrorCode::kNonManifold,
                      fmt::format("mesh is open: {} of {:.0f} edges are boundary edges (limit: a "
                                  "fraction {:g})",
                                  check.boundary_edges, edges, p.max_boundary_fraction));
  }
  TriangleMesh clean = weld(mesh, 0.0);
  // An inside-out closed mesh (negative signed volume) is turned outward: HACD reads concavity
  // from the orientation.
  if (check.boundary_edges == 0 && clean.volume() < 0) {
    for (auto& t : clean.triangles) std::swap(t[1], t[2]);
  }
  auto simple = simplify(clean, p.target_triangles, p.simplify_error);
  if (!simple) return std::unexpected(simple.error());
  QualityReport report;
  report.input_triangles = clean.triangles.size();
  report.non_manifold_edges = check.non_manifold_edges;
  report.boundary_edges = check.boundary_edges;
  report.simplified_triangles = simple->triangles.size();
  std::size_t clusters = 0;
  // HACD merges while its concavity stays under the tolerance (down to one cluster); the greedy
  // merge in build_pieces then enforces max_pieces.
  auto part = run_hacd(*simple, 1, p.concavity, p.max_vertices_per_piece, &clusters);
  if (!part) return std::unexpected(part.error());
  report.hacd_clusters = clusters;
  const auto t1 = std::chrono::steady_clock::now();
  auto pieces = build_pieces(*simple, *part, p.max_pieces);
  if (!pieces) return std::unexpected(pieces.error());
  ConvexSet set;
  for (auto& piece : *pieces) {
    double err = 0;
    auto r = piece.reduced(p.max_vertices_per_piece, &err);
    if (!r) return std::unexpected(r.error());
    report.max_reduction_error = std::max(report.max_reduction_error, err);
    report.vertices_per_piece.push_back(r->vertex_count());
    set.add(std::move(*r));
  }
  report.pieces = set.size();
  const auto t2 = std::chrono::steady_clock::now();
  spdlog::debug("decompose: HACD {:.3f} s ({} clusters), pieces {:.3f} s",
                std::chrono::duration<double>(t1 - t0).count(), clusters,
                std::chrono::duration<double>(t2 - t1).count());
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  evaluate_quality(clean, set, p.quality_samples, p.seed, report);
  return Decomposition{std::move(set), std::move(report)};
}

std::string decomposition_key(const TriangleMesh& mesh, const DecompositionParams& params) {
  Hasher h;
  h.bytes("mesh", 4);
  for (const auto& v : mesh.vertices) h.bytes(v.data(), sizeof(double) * 3);
  for (const auto& t : mesh.triangles) h.bytes(t.data(), sizeof(std::uint32_t) * 3);
  hash_params(h, params);
  return h.hex();
}

std::optional<Decomposition> DecompositionCache::load(const std::string& key) const {
  std::ifstream in(dir_ / (key + ".kvpdec"), std::ios::binary);
  if (!in) return std::nullopt;
  char magic[8];
  std::uint32_t version = 0;
  if (!in.read(magic, 8) || std::memcmp(magic, "KVPDEC\n", 8) != 0 || !get(in, version) ||
      version != kCacheVersion) {
    return std::nullopt;
  }
  Decomposition d;
  auto& r = d.report;
  std::uint64_t n = 0;
  std::uint64_t in_tri = 0, s_tri = 0, clusters = 0;
  if (!get(in, in_tri) || !get(in, s_tri) || !get(in, clusters) ||
      !get(in, r.hausdorff_mesh_to_pieces) || !get(in, r.hausdorff_pieces_to_mesh) ||
      !get(in, r.mean_mesh_to_pieces) || !get(in, r.volume_ratio) ||
      !get(in, r.max_reduction_error) || !get(in, r.seconds) || !get(in, n) || n > 100000) {
    return std::nullopt;
  }
  r.input_triangles = in_tri;
  r.simplified_triangles = s_tri;
  r.hacd_clusters = clusters;
  for (std::uint64_t i = 0; i < n; ++i) {
    std::uint64_t nv = 0;
    if (!get(in, nv) || nv > 100000) return std::nullopt;
    std::vector<Eigen::Vector3d> pts(nv);
    for (auto& v : pts) {
      if (!get(in, v.x()) || !get(in, v.y()) || !get(in, v.z())) return std::nullopt;
    }
    auto piece = ConvexPolyhedron::from_points(pts);
    if (!piece) return std::nullopt;
    r.vertices_per_piece.push_back(piece->vertex_count());
    d.set.add(std::move(*piece));
  }
  r.pieces = d.set.size();
  r.from_cache = true;
  return d;
}

Result<void> DecompositionCache::store(const std::string& key, const Decomposition& d) const {
  std::error_code ec;
  std::filesystem::create_directories(dir_, ec);
  if (ec) {
    return make_error(ErrorCode::kIoError, fmt::format("cannot create cache directory '{}': {}",
                                                       dir_.string(), ec.message()));
  }
  const auto final_path = dir_ / (key + ".kvpdec");
  const auto tmp = dir_ / fmt::format("{}.{}.tmp", key, std::random_device{}());
  {
    std::ofstream out(tmp, std::ios::binary);
    if (!out) {
      return make_error(ErrorCode::kIoError, fmt::format("cannot write '{}'", tmp.string()));
    }
    out.write("KVPDEC\n\0", 8);
    put(out, kCacheVersion);
    const auto& r = d.report;
    put(out, static_cast<std::uint64_t>(r.input_triangles));
    put(out, static_cast<std::uint64_t>(r.simplified_triangles));
    put(out, static_cast<std::uint64_t>(r.hacd_clusters));
    put(out, r.hausdorff_mesh_to_pieces);
    put(out, r.hausdorff_pieces_to_mesh);
    put(out, r.mean_mesh_to_pieces);
    put(out, r.volume_ratio);
    put(out, r.max_reduction_error);
    put(out, r.seconds);
    put(out, static_cast<std::uint64_t>(d.set.size()));
    for (const auto& piece : d.set.pieces()) {
      put(out, static_cast<std::uint64_t>(piece.vertex_count()));
      for (const auto& v : piece.vertices()) {
        put(out, v.x());
        put(out, v.y());
        put(out, v.z());
      }
    }
    if (!out) {
      return make_error(ErrorCode::kIoError, fmt::format("cannot write '{}'", tmp.string()));
    }
  }
  std::filesystem::rename(tmp, final_path, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    return make_error(ErrorCode::kIoError,
                      fmt::format("cannot rename into '{}'", final_path.string()));
  }
  return {};
}

Result<Decomposition> DecompositionCache::get_or_compute(const TriangleMesh& mesh,
                                                         const DecompositionParams& params) const {
  const std::string key = decomposition_key(mesh, params);
  if (auto hit = load(key)) return std::move(*hit);
  auto d = decompose(mesh, params);
  if (!d) return d;
  auto ok = store(key, *d);
  if (!ok) return std::unexpected(ok.error());
  return d;
}

Result<Decomposition> decompose_file(const std::string& path, const DecompositionParams& params,
                                     const MeshLoadOptions& load, const DecompositionCache* cache) {
  std::string key;
  if (cache) {
    std::ifstream in(path, std::ios::binary);
    if (!in) return make_error(ErrorCode::kIoError, fmt::format("cannot read '{}'", path));
    std::stringstream ss;
    ss << in.rdbuf();
    const std::string bytes = ss.str();
    Hasher h;
    h.bytes("file", 4);
    h.bytes(bytes.data(), bytes.size());
    h.value(load.scale);
    h.value(load.weld_tolerance);
    hash_params(h, params);
    key = h.hex();
    if (auto hit = cache->load(key)) return std::move(*hit);
  }
  auto mesh = load_mesh(path, load);
  if (!mesh) return std::unexpected(mesh.error());
  auto d = decompose(*mesh, params);
  if (!d) return d;
  if (cache) {
    auto ok = cache->store(key, *d);
    if (!ok) return std::unexpected(ok.error());
  }
  return d;
}

}  // namespace kvp::geometry
