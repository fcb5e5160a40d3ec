// glTF 2.0 writer for export.cc: .gltf (JSON + the .bin beside it) and .glb (one file), written
// by hand rather than through assimp's exporter, which (5.2.5) always lists the FB_ngon_encoding
// and KHR_materials_volume extensions and stores node matrices as floats. The output uses no
// extension: every glTF 2.0 viewer (three.js, Blender, the Khronos validator) reads it as is.
//
// Layout: one buffer; per mesh, a bufferView + accessor for POSITION (with min/max, as the spec
// requires) and one for NORMAL, non-indexed triangles (flat shading); one material per role,
// translucent roles with alphaMode BLEND and doubleSided; node "kvp" is the scene's root and
// every object node a descendant of it, with `matrix` when its pose is not the identity.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "geometry/error.h"
#include "geometry/pose.h"
#include "geometry/scene.h"

namespace kvp::geometry::detail {

struct GltfObject {
  std::string name;
  int parent = -1;  // earlier object, -1: the root node "kvp"
  Pose X_PN = Pose::Identity();
  std::vector<Eigen::Vector3d> corners;  // 3 per triangle, in the node's frame; may be empty
  Role role = Role::kStatic;
};

// Precondition: parents are earlier objects (export.cc checks). Errors: kIoError.
Result<void> write_gltf(const std::vector<GltfObject>& objects, const std::string& path,
                        bool binary);

}  // namespace kvp::geometry::detail
