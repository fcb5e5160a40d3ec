// Export for looking: sets, scenes and swept volumes written through assimp's exporter as binary
// glTF (.glb), glTF (.gltf + .bin beside it) or OBJ, standard glTF 2.0 without extensions, one
// named node per object, coloured by role: static grey, movable blue, robot orange, swept red
// (translucent, alphaMode BLEND), view cone green (translucent). World frame, metres (glTF's
// unit), z up as in the scene (viewers that assume y up show it lying down).
//
// Two shapes: flat (export_sets/export_scene: every node a child of the root "kvp", vertices in
// the world frame) and a tree (export_nodes: each node a frame with its pose in its parent, its
// vertices in its own frame, e.g. a robot node at X_WB with one child per link at X_BL, so a
// viewer can pick a link and read its frame).
#pragma once

#include <array>
#include <string>
#include <vector>

#include "geometry/convex_set.h"
#include "geometry/mesh.h"
#include "geometry/scene.h"

namespace kvp::geometry {

enum class ExportFormat { kGlb, kGltf, kObj };

struct ExportItem {
  std::string name;
  ConvexSet set;  // at its own pose (copies share geometry)
  Role role = Role::kStatic;
};

// RGBA in [0, 1].
std::array<float, 4> role_colour(Role role);

// From the file extension: .glb, .gltf, .obj; otherwise kUnknownFormat.
Result<ExportFormat> export_format_for(const std::string& path);

// One node of an exported tree. `set` is in the node's frame N (the set's own pose applied
// inside N); an empty set makes a frame-only node (e.g. a tool frame). Not owned elsewhere: the
// node holds copies (ConvexSet copies share geometry).
struct ExportNode {
  std::string name;
  int parent = -1;               ///< index of an earlier node; -1: a child of the root (world)
  Pose X_PN = Pose::Identity();  ///< the node's pose in its parent's frame (m)
  ConvexSet set;                 ///< geometry in N, may be empty
  Role role = Role::kStatic;     ///< material
};

// Errors: kInvalidArgument (no nodes, a parent that is not an earlier node, a non-finite
// pose), kIoError (assimp could not write the file).
Result<void> export_nodes(const std::vector<ExportNode>& nodes, const std::string& path,
                          ExportFormat format);

// Errors: kInvalidArgument (nothing to write), kIoError (assimp could not write the file).
Result<void> export_sets(const std::vector<ExportItem>& items, const std::string& path,
                         ExportFormat format);
// Every scene object with its role, plus `extra` items (e.g. a swept volume, a view cone).
Result<void> export_scene(const Scene& scene, const std::string& path, ExportFormat format,
                          const std::vector<ExportItem>& extra = {});
// A triangle mesh as one grey object (e.g. the input of a decomposition, for comparison).
Result<void> export_mesh(const TriangleMesh& mesh, const std::string& path, ExportFormat format,
                         Role role = Role::kStatic);

}  // namespace kvp::geometry
