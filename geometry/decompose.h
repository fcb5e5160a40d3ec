// Convex decomposition of a mesh: simplify (meshoptimizer), decompose (Bullet's HACD, Mamou),
// hull each piece (qhull), reduce each hull to a vertex budget; a quality report; an on-disk
// cache keyed by a hash of mesh content and parameters.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "geometry/convex_set.h"
#include "geometry/mesh.h"

namespace kvp::geometry {

struct DecompositionParams {
  std::size_t max_pieces = 16;              // hard upper bound on the number of pieces
  double concavity = 0.01;                  // HACD concavity tolerance, metres
  std::size_t max_vertices_per_piece = 32;  // hard upper bound per piece (>= 4)
  std::size_t target_triangles = 1000;      // simplification target before HACD (0: none)
  double simplify_error = 0.002;            // simplification may move the surface this much, m
  // Meshes with more boundary edges (open) or non-manifold edges (shared by > 2 triangles) than
  // these fractions of all edges are rejected with kNonManifold; fewer are accepted (CAD meshes
  // often have a few) and counted in the report.
  double max_boundary_fraction = 0.05;
  double max_non_manifold_fraction = 0.02;
  std::size_t quality_samples = 1000;  // surface samples per direction for the report
  std::uint64_t seed = 1;              // sampling seed (reports are reproducible)
};

struct QualityReport {
  std::size_t pieces = 0;
  std::vector<std::size_t> vertices_per_piece;
  std::size_t input_triangles = 0;       // after loading and welding
  std::size_t simplified_triangles = 0;  // what HACD saw
  std::size_t hacd_clusters = 0;         // before merging down to max_pieces
  std::size_t boundary_edges = 0;        // of the input mesh
  std::size_t non_manifold_edges = 0;    // of the input mesh
  // Sampled one-sided Hausdorff distances (m): mesh surface -> union of pieces, and piece
  // surfaces -> mesh volume (0 for points inside a closed mesh).
  double hausdorff_mesh_to_pieces = 0.0;
  double hausdorff_pieces_to_mesh = 0.0;
  double mean_mesh_to_pieces = 0.0;
  double volume_ratio = 0.0;         // sum of piece volumes / mesh volume (overlaps counted twice)
  double max_reduction_error = 0.0;  // largest vertex dropped by the vertex budget, m
  double seconds = 0.0;              // decomposition time (not the report, not a cache load)
  bool from_cache = false;

  std::string to_json() const;
  std::string to_text() const;
};

struct Decomposition {
  ConvexSet set;  // pieces in the mesh's frame, identity pose
  QualityReport report;
};

// Errors: kEmptyMesh, kNonManifold (unless allowed), kDegenerate (no piece with volume),
// kInvalidArgument (bad params), kDecompositionFailed.
Result<Decomposition> decompose(const TriangleMesh& mesh, const DecompositionParams& params = {});

// Fills the Hausdorff, mean and volume fields of `report` for `set` against `mesh`.
void evaluate_quality(const TriangleMesh& mesh, const ConvexSet& set, std::size_t samples,
                      std::uint64_t seed, QualityReport& report);

// Content hash (hex, 32 digits) of a mesh and the parameters that change the result.
std::string decomposition_key(const TriangleMesh& mesh, const DecompositionParams& params);

// Decompositions stored as files <dir>/<key>.kvpdec. Safe for concurrent use by several
// processes (writes go to a temporary file that is renamed into place).
class DecompositionCache {
 public:
  explicit DecompositionCache(std::filesystem::path dir) : dir_(std::move(dir)) {}
  const std::filesystem::path& dir() const { return dir_; }

  // The cached result, or the computed one (then stored). report.from_cache tells which.
  Result<Decomposition> get_or_compute(const TriangleMesh& mesh,
                                       const DecompositionParams& params = {}) const;
  std::optional<Decomposition> load(const std::string& key) const;
  Result<void> store(const std::string& key, const Decomposition& d) const;

 private:
  std::filesystem::path dir_;
};

// load_mesh + decompose, through the cache when `cache` is given.
Result<Decomposition> decompose_file(const std::string& path, const DecompositionParams& params,
                                     const MeshLoadOptions& load = {},
                                     const DecompositionCache* cache = nullptr);

}  // namespace kvp::geometry
