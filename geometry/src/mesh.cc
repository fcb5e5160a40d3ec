#include "geometry/mesh.h"

#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <fmt/format.h>
#include <meshoptimizer.h>
#include <assimp/Importer.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <numeric>
#include <unordered_map>

namespace kvp::geometry {

double TriangleMesh::area() const {
  double a = 0;
  for (const auto& t : triangles) {
    a += 0.5 * (vertices[t[1]] - vertices[t[0]]).cross(vertices[t[2]] - vertices[t[0]]).norm();
  }
  return a;
}

double TriangleMesh::volume() const {
  double v = 0;
  for (const auto& t : triangles) {
    v += vertices[t[0]].dot(vertices[t[1]].cross(vertices[t[2]])) / 6.0;
  }
  return v;
}

Eigen::AlignedBox3d TriangleMesh::bounds() const {
  Eigen::AlignedBox3d b;
  for (const auto& v : vertices) b.extend(v);
  return b;
}

TriangleMesh weld(const TriangleMesh& mesh, double tolerance) {
  const double cell = tolerance > 0 ? tolerance : 1e-12;
  struct Key {
    long long x, y, z;
    bool operator==(const Key&) const = default;
  };
  struct KeyHash {
    std::size_t operator()(const Key& k) const {
      // Unsigned: the products wrap around (signed overflow would be undefined behaviour).
      const auto u = [](long long v) { return static_cast<std::uint64_t>(v); };
      return std::hash<std::uint64_t>()(u(k.x) * 73856093ULL ^ u(k.y) * 19349663ULL ^
                                        u(k.z) * 83492791ULL);
    }
  };
  std::unordered_map<Key, std::uint32_t, KeyHash> cells;
  std::vector<std::uint32_t> remap(mesh.vertices.size());
  TriangleMesh out;
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    const auto& v = mesh.vertices[i];
    Key k{std::llround(v.x() / cell), std::llround(v.y() / cell), std::llround(v.z() / cell)};
    auto [it, inserted] = cells.emplace(k, static_cast<std::uint32_t>(out.vertices.size()));
    if (inserted) out.vertices.push_back(v);
    remap[i] = it->second;
  }
  for (const auto& t : mesh.triangles) {
    std::array<std::uint32_t, 3> r{remap[t[0]], remap[t[1]], remap[t[2]]};
    if (r[0] == r[1] || r[1] == r[2] || r[0] == r[2]) continue;
    const double area2 = (out.vertices[r[1]] - out.vertices[r[0]])
                             .cross(out.vertices[r[2]] - out.vertices[r[0]])
                             .norm();
    if (area2 <= 0) continue;
    out.triangles.push_back(r);
  }
  // Drop unreferenced vertices.
  std::vector<std::int64_t> used(out.vertices.size(), -1);
  TriangleMesh compact;
  for (auto& t : out.triangles) {
    for (auto& i : t) {
      if (used[i] < 0) {
        used[i] = static_cast<std::int64_t>(compact.vertices.size());
        compact.vertices.push_back(out.vertices[i]);
      }
      i = static_cast<std::uint32_t>(used[i]);
    }
  }
  compact.triangles = std::move(out.triangles);
  return compact;
}

Result<TriangleMesh> load_mesh(const std::string& path, const MeshLoadOptions& options) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) {
    return make_error(ErrorCode::kIoError, fmt::format("no such file: '{}'", path));
  }
  if (!std::isfinite(options.scale) || options.scale <= 0) {
    return make_error(ErrorCode::kInvalidArgument,
                      fmt::format("mesh scale must be finite and > 0, got {}", options.scale));
  }
  Assimp::Importer importer;
  const std::string ext = fs::path(path).extension().string();
  if (ext.empty() || !importer.IsExtensionSupported(ext)) {
    return make_error(ErrorCode::kUnknownFormat,
                      fmt::format("'{}': no mesh reader for extension '{}'", path, ext));
  }
  importer.SetPropertyInteger(
      AI_CONFIG_PP_RVC_FLAGS,
      aiComponent_NORMALS | aiComponent_TANGENTS_AND_BITANGENTS | aiComponent_COLORS |
          aiComponent_TEXCOORDS | aiComponent_BONEWEIGHTS | aiComponent_ANIMATIONS |
          aiComponent_TEXTURES | aiComponent_LIGHTS | aiComponent_CAMERAS | aiComponent_MATERIALS);
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE,
                              aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  const unsigned flags = aiProcess_RemoveComponent | aiProcess_Triangulate |
                         aiProcess_JoinIdenticalVertices | aiProcess_PreTransformVertices |
                         aiProcess_SortByPType;
  const aiScene* scene = importer.ReadFile(path, flags);
  if (!scene) {
    const std::string why = importer.GetErrorString();
    const bool format =
        why.find("reader") != std::string::npos || why.find("magic") != std::string::npos;
    const bool io = why.find("open") != std::string::npos && why.find("file") != std::string::npos;
    return make_error(
        format ? ErrorCode::kUnknownFormat : (io ? ErrorCode::kIoError : ErrorCode::kParseError),
        fmt::format("'{}': {}", path, why));
  }
  TriangleMesh raw;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* mesh = scene->mMeshes[m];
    const auto base = static_cast<std::uint32_t>(raw.vertices.size());
    for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
      const aiVector3D& p = mesh->mVertices[v];
      Eigen::Vector3d q(p.x, p.y, p.z);
      q *= options.scale;
      if (!q.allFinite()) {
        return make_error(ErrorCode::kNonFinite,
                          fmt::format("'{}': vertex with NaN or infinite coordinates", path));
      }
      raw.vertices.push_back(q);
    }
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      const aiFace& face = mesh->mFaces[f];
      if (face.mNumIndices != 3) continue;
      raw.triangles.push_back(
          {base + face.mIndices[0], base + face.mIndices[1], base + face.mIndices[2]});
    }
  }
  if (raw.triangles.empty()) {
    return make_error(ErrorCode::kEmptyMesh, fmt::format("'{}' has no triangles", path));
  }
  TriangleMesh welded = weld(raw, options.weld_tolerance);
  if (welded.triangles.empty()) {
    return make_error(ErrorCode::kEmptyMesh,
                      fmt::format("'{}': every triangle is degenerate (zero area)", path));
  }
  return welded;
}

MeshCheck check_mesh(const TriangleMesh& mesh) {
  MeshCheck c;
  c.vertices = mesh.vertices.size();
  c.triangles = mesh.triangles.size();
  std::unordered_map<std::uint64_t, int> edges;
  edges.reserve(mesh.triangles.size() * 3);
  std::vector<std::uint32_t> parent(mesh.vertices.size());
  std::iota(parent.begin(), parent.end(), 0u);
  auto find = [&](std::uint32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  std::vector<char> used(mesh.vertices.size(), 0);
  for (const auto& t : mesh.triangles) {
    const bool repeated = t[0] == t[1] || t[1] == t[2] || t[0] == t[2];
    if (repeated || (mesh.vertices[t[1]] - mesh.vertices[t[0]])
                            .cross(mesh.vertices[t[2]] - mesh.vertices[t[0]])
                            .norm() <= 0) {
      ++c.degenerate_triangles;
      if (repeated) continue;
    }
    for (int k = 0; k < 3; ++k) {
      std::uint32_t a = t[k], b = t[(k + 1) % 3];
      used[a] = 1;
      parent[find(a)] = find(b);
      if (a > b) std::swap(a, b);
      ++edges[(static_cast<std::uint64_t>(a) << 32) | b];
    }
  }
  c.edges = edges.size();
  for (const auto& [e, n] : edges) {
    if (n == 1) ++c.boundary_edges;
    if (n > 2) ++c.non_manifold_edges;
  }
  for (std::uint32_t v = 0; v < mesh.vertices.size(); ++v) {
    if (used[v] && find(v) == v) ++c.components;
  }
  return c;
}

Result<TriangleMesh> simplify(const TriangleMesh& mesh, std::size_t target_triangles,
                              double max_error) {
  if (mesh.empty()) return make_error(ErrorCode::kEmptyMesh, "cannot simplify an empty mesh");
  if (target_triangles == 0 || mesh.triangles.size() <= target_triangles) return mesh;
  const auto box = mesh.bounds();
  const double extent = box.diagonal().norm();
  if (!(extent > 0)) return make_error(ErrorCode::kEmptyMesh, "mesh has zero extent");
  // meshoptimizer works in float; centre first to keep precision.
  const Eigen::Vector3d c = box.center();
  std::vector<float> pos(mesh.vertices.size() * 3);
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    for (int k = 0; k < 3; ++k) pos[3 * i + k] = static_cast<float>(mesh.vertices[i][k] - c[k]);
  }
  std::vector<unsigned> idx(mesh.triangles.size() * 3);
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
    for (int k = 0; k < 3; ++k) idx[3 * i + k] = mesh.triangles[i][k];
  }
  std::vector<unsigned> out(idx.size());
  float result_error = 0;
  // meshoptimizer's error is relative to the mesh extent.
  const float rel = static_cast<float>(std::max(max_error, 0.0) / extent);
  const std::size_t n =
      meshopt_simplify(out.data(), idx.data(), idx.size(), pos.data(), mesh.vertices.size(),
                       sizeof(float) * 3, target_triangles * 3, rel, 0, &result_error);
  TriangleMesh s;
  s.vertices = mesh.vertices;
  for (std::size_t i = 0; i + 2 < n; i += 3)
    s.triangles.push_back({out[i], out[i + 1], out[i + 2]});
  return weld(s, 0.0);  // drops now-unreferenced vertices
}

TriangleMesh make_torus_mesh(double major_radius, double minor_radius, std::size_t nu,
                             std::size_t nv) {
  TriangleMesh m;
  for (std::size_t i = 0; i < nu; ++i) {
    const double u = 2 * M_PI * static_cast<double>(i) / static_cast<double>(nu);
    for (std::size_t j = 0; j < nv; ++j) {
      const double v = 2 * M_PI * static_cast<double>(j) / static_cast<double>(nv);
      const double rr = major_radius + minor_radius * std::cos(v);
      m.vertices.emplace_back(rr * std::cos(u), rr * std::sin(u), minor_radius * std::sin(v));
    }
  }
  auto id = [&](std::size_t i, std::size_t j) {
    return static_cast<std::uint32_t>((i % nu) * nv + (j % nv));
  };
  for (std::size_t i = 0; i < nu; ++i) {
    for (std::size_t j = 0; j < nv; ++j) {
      m.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      m.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  }
  return m;
}

TriangleMesh make_l_prism_mesh(double l, double h, double w, double thickness) {
  // Outline counter-clockwise in xy, extruded along z.
  const std::vector<Eigen::Vector2d> outline{{0, 0}, {l, 0}, {l, w}, {w, w}, {w, h}, {0, h}};
  const double t = thickness / 2;
  TriangleMesh m;
  const auto n = static_cast<std::uint32_t>(outline.size());
  for (const auto& p : outline) m.vertices.emplace_back(p.x(), p.y(), -t);
  for (const auto& p : outline) m.vertices.emplace_back(p.x(), p.y(), t);
  // Caps: the L splits into the quads (0,1,2,3) and (0,3,4,5).
  const std::vector<std::array<std::uint32_t, 3>> cap{{0, 1, 2}, {0, 2, 3}, {0, 3, 4}, {0, 4, 5}};
  for (const auto& c : cap) {
    m.triangles.push_back({c[0], c[2], c[1]});              // bottom, facing -z
    m.triangles.push_back({c[0] + n, c[1] + n, c[2] + n});  // top, facing +z
  }
  for (std::uint32_t i = 0; i < n; ++i) {
    const std::uint32_t j = (i + 1) % n;
    m.triangles.push_back({i, j, j + n});
    m.triangles.push_back({i, j + n, i + n});
  }
  return m;
}

}  // namespace kvp::geometry
