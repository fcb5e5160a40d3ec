// Triangle meshes for domain definition time: loading (assimp: STL, OBJ, PLY, COLLADA, glTF, ...),
// welding, checking and simplification (meshoptimizer). Units: metres after `scale`.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "geometry/error.h"

namespace kvp::geometry {

struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<std::uint32_t, 3>> triangles;

  bool empty() const { return triangles.empty(); }
  double area() const;
  // Signed volume by the divergence theorem (meaningful for closed, outward-oriented meshes).
  double volume() const;
  Eigen::AlignedBox3d bounds() const;
};

struct MeshLoadOptions {
  // Multiplies every coordinate (e.g. 0.001 for a CAD file in millimetres).
  double scale = 1.0;
  // Vertices closer than this (m, after scaling) are merged.
  double weld_tolerance = 1e-6;
};

// Loads every mesh of the file, node transforms applied, normals/colours/UVs dropped, triangles
// only, vertices welded (so STL's per-face vertices become a connected mesh).
// Errors: kIoError (missing/unreadable file), kUnknownFormat (no assimp reader for the extension
// or the content), kParseError (a reader exists but the content is invalid or unsupported),
// kEmptyMesh (no triangles, or only degenerate ones), kNonFinite, kInvalidArgument (bad scale).
Result<TriangleMesh> load_mesh(const std::string& path, const MeshLoadOptions& options = {});

// Merges vertices closer than `tolerance`, drops degenerate (repeated-index or zero-area)
// triangles and unreferenced vertices.
TriangleMesh weld(const TriangleMesh& mesh, double tolerance);

struct MeshCheck {
  std::size_t vertices = 0;
  std::size_t triangles = 0;
  std::size_t edges = 0;                 // distinct edges
  std::size_t degenerate_triangles = 0;  // zero area or repeated index
  std::size_t boundary_edges = 0;        // edges used by one triangle (open mesh)
  std::size_t non_manifold_edges = 0;    // edges used by more than two triangles
  std::size_t components = 0;            // edge-connected components
  bool closed() const { return boundary_edges == 0 && non_manifold_edges == 0; }
};
MeshCheck check_mesh(const TriangleMesh& mesh);

// Quadric-error simplification (meshopt_simplify) toward `target_triangles`, never moving the
// surface by more than `max_error` metres (it stops short of the target instead).
// Errors: kEmptyMesh.
Result<TriangleMesh> simplify(const TriangleMesh& mesh, std::size_t target_triangles,
                              double max_error);

// Generated closed meshes (tests, benchmarks): a torus around z with `major_segments` x
// `minor_segments` x 2 triangles, and an L-shaped prism (the outline of make_l_shape).
TriangleMesh make_torus_mesh(double major_radius, double minor_radius, std::size_t major_segments,
                             std::size_t minor_segments);
TriangleMesh make_l_prism_mesh(double length, double height, double bar_width, double thickness);

}  // namespace kvp::geometry
