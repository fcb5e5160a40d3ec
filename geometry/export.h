// Export for looking: sets, scenes and swept volumes written through assimp's exporter as binary
// glTF (.glb), glTF (.gltf) or OBJ, one node per object, coloured by role: static grey, movable
// blue, robot orange, swept red (translucent), view cone green (translucent). World frame,
// metres (glTF's unit), z up as in the scene (viewers that assume y up show it lying down).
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
