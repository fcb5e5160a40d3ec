#include "geometry/export.h"

#include <assimp/material.h>
#include <assimp/scene.h>
#include <fmt/format.h>
#include <assimp/Exporter.hpp>

#include <algorithm>
#include <filesystem>
#include <memory>

#include "gltf_writer.h"

namespace kvp::geometry {

std::array<float, 4> role_colour(Role role) {
  switch (role) {
    case Role::kStatic:
      return {0.6f, 0.6f, 0.6f, 1.0f};
    case Role::kMovable:
      return {0.2f, 0.4f, 0.9f, 1.0f};
    case Role::kRobot:
      return {0.95f, 0.6f, 0.2f, 1.0f};
    case Role::kSwept:
      return {0.9f, 0.15f, 0.15f, 0.45f};
    case Role::kViewCone:
      return {0.2f, 0.8f, 0.3f, 0.25f};
  }
  return {1, 1, 1, 1};
}

Result<ExportFormat> export_format_for(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  if (ext == ".glb") return ExportFormat::kGlb;
  if (ext == ".gltf") return ExportFormat::kGltf;
  if (ext == ".obj") return ExportFormat::kObj;
  return make_error(ErrorCode::kUnknownFormat,
                    fmt::format("'{}': export writes .glb, .gltf or .obj, not '{}'", path, ext));
}

namespace {

struct Triangles {
  std::vector<Eigen::Vector3d> corners;  // 3 per triangle, world frame
};

void add_set(const ConvexSet& set, Triangles& out) {
  for (const auto& piece : set.pieces()) {
    for (const auto& t : piece.triangles()) {
      for (int k = 0; k < 3; ++k) out.corners.push_back(set.pose() * piece.vertices()[t[k]]);
    }
  }
}

aiMesh* make_mesh(const std::string& name, const Triangles& tris, unsigned material) {
  auto* mesh = new aiMesh();
  mesh->mName = aiString(name);
  mesh->mMaterialIndex = material;
  mesh->mPrimitiveTypes = aiPrimitiveType_TRIANGLE;
  const unsigned n = static_cast<unsigned>(tris.corners.size());
  mesh->mNumVertices = n;
  mesh->mVertices = new aiVector3D[n];
  mesh->mNormals = new aiVector3D[n];
  mesh->mNumFaces = n / 3;
  mesh->mFaces = new aiFace[n / 3];
  for (unsigned f = 0; f < n / 3; ++f) {
    const Eigen::Vector3d& a = tris.corners[3 * f];
    const Eigen::Vector3d& b = tris.corners[3 * f + 1];
    const Eigen::Vector3d& c = tris.corners[3 * f + 2];
    Eigen::Vector3d nrm = (b - a).cross(c - a);
    if (nrm.norm() > 0) nrm.normalize();
    aiFace& face = mesh->mFaces[f];
    face.mNumIndices = 3;
    face.mIndices = new unsigned[3];
    for (unsigned k = 0; k < 3; ++k) {
      const Eigen::Vector3d& p = tris.corners[3 * f + k];
      mesh->mVertices[3 * f + k] = aiVector3D(
          static_cast<ai_real>(p.x()), static_cast<ai_real>(p.y()), static_cast<ai_real>(p.z()));
      mesh->mNormals[3 * f + k] =
          aiVector3D(static_cast<ai_real>(nrm.x()), static_cast<ai_real>(nrm.y()),
                     static_cast<ai_real>(nrm.z()));
      face.mIndices[k] = 3 * f + k;
    }
  }
  return mesh;
}

aiMaterial* make_material(Role role) {
  auto* m = new aiMaterial();
  const auto c = role_colour(role);
  const aiColor4D colour(c[0], c[1], c[2], c[3]);
  const aiString name(std::string(to_string(role)));
  m->AddProperty(&name, AI_MATKEY_NAME);
  m->AddProperty(&colour, 1, AI_MATKEY_COLOR_DIFFUSE);
  m->AddProperty(&colour, 1, AI_MATKEY_BASE_COLOR);
  const float opacity = c[3];
  m->AddProperty(&opacity, 1, AI_MATKEY_OPACITY);
  return m;
}

struct Object {
  std::string name;
  int parent = -1;
  Pose X_PN = Pose::Identity();
  Triangles triangles;  // in the node's frame; may be empty (a frame-only node)
  Role role = Role::kStatic;
};

aiMatrix4x4 to_ai(const Pose& X) {
  const Eigen::Matrix4d m = X.matrix();
  return aiMatrix4x4(static_cast<ai_real>(m(0, 0)), static_cast<ai_real>(m(0, 1)),
                     static_cast<ai_real>(m(0, 2)), static_cast<ai_real>(m(0, 3)),
                     static_cast<ai_real>(m(1, 0)), static_cast<ai_real>(m(1, 1)),
                     static_cast<ai_real>(m(1, 2)), static_cast<ai_real>(m(1, 3)),
                     static_cast<ai_real>(m(2, 0)), static_cast<ai_real>(m(2, 1)),
                     static_cast<ai_real>(m(2, 2)), static_cast<ai_real>(m(2, 3)), 0, 0, 0, 1);
}

Result<void> write(const std::vector<Object>& objects, const std::string& path,
                   ExportFormat format) {
  if (objects.empty()) return make_error(ErrorCode::kInvalidArgument, "nothing to export");
  for (size_t i = 0; i < objects.size(); ++i) {
    const Object& o = objects[i];
    if (o.parent < -1 || o.parent >= static_cast<int>(i)) {
      return make_error(
          ErrorCode::kInvalidArgument,
          fmt::format("node {} '{}': parent {} is not an earlier node", i, o.name, o.parent));
    }
    if (!o.X_PN.matrix().allFinite()) {
      return make_error(ErrorCode::kInvalidArgument,
                        fmt::format("node {} '{}': non-finite pose", i, o.name));
    }
  }
  if (format != ExportFormat::kObj) {
    std::vector<detail::GltfObject> gltf;
    gltf.reserve(objects.size());
    for (const auto& o : objects) {
      gltf.push_back({o.name, o.parent, o.X_PN, o.triangles.corners, o.role});
    }
    return detail::write_gltf(gltf, path, format == ExportFormat::kGlb);
  }
  // OBJ through assimp (which applies the node transforms to the vertices).
  auto scene = std::make_unique<aiScene>();
  constexpr Role kAll[] = {Role::kStatic, Role::kMovable, Role::kRobot, Role::kSwept,
                           Role::kViewCone};
  scene->mNumMaterials = 5;
  scene->mMaterials = new aiMaterial*[5];
  for (unsigned i = 0; i < 5; ++i) scene->mMaterials[i] = make_material(kAll[i]);
  const unsigned n = static_cast<unsigned>(objects.size());
  unsigned meshes = 0;
  for (const auto& o : objects) meshes += o.triangles.corners.empty() ? 0 : 1;
  scene->mNumMeshes = meshes;
  scene->mMeshes = new aiMesh*[std::max(meshes, 1u)];
  scene->mRootNode = new aiNode("kvp");
  std::vector<aiNode*> nodes(n);
  std::vector<std::vector<aiNode*>> children(n + 1);  // [n]: the root's
  unsigned mesh = 0;
  for (unsigned i = 0; i < n; ++i) {
    const Object& o = objects[i];
    auto* node = new aiNode(o.name);
    node->mTransformation = to_ai(o.X_PN);
    if (!o.triangles.corners.empty()) {
      scene->mMeshes[mesh] = make_mesh(o.name, o.triangles, static_cast<unsigned>(o.role));
      node->mNumMeshes = 1;
      node->mMeshes = new unsigned[1]{mesh++};
    }
    nodes[i] = node;
    children[o.parent < 0 ? n : static_cast<unsigned>(o.parent)].push_back(node);
  }
  // Children are attached parent-first so the whole tree belongs to the scene before any return.
  auto attach = [](aiNode* parent, const std::vector<aiNode*>& kids) {
    if (kids.empty()) return;
    parent->mNumChildren = static_cast<unsigned>(kids.size());
    parent->mChildren = new aiNode*[kids.size()];
    for (size_t k = 0; k < kids.size(); ++k) {
      kids[k]->mParent = parent;
      parent->mChildren[k] = kids[k];
    }
  };
  attach(scene->mRootNode, children[n]);
  for (unsigned i = 0; i < n; ++i) attach(nodes[i], children[i]);
  Assimp::Exporter exporter;
  if (exporter.Export(scene.get(), "obj", path) != AI_SUCCESS) {
    return make_error(ErrorCode::kIoError,
                      fmt::format("cannot write '{}': {}", path, exporter.GetErrorString()));
  }
  return {};
}

}  // namespace

Result<void> export_sets(const std::vector<ExportItem>& items, const std::string& path,
                         ExportFormat format) {
  std::vector<Object> objects;
  for (const auto& item : items) {
    Object o;
    add_set(item.set, o.triangles);
    if (o.triangles.corners.empty()) continue;
    o.name = item.name.empty() ? fmt::format("object{}", objects.size()) : item.name;
    o.role = item.role;
    objects.push_back(std::move(o));
  }
  return write(objects, path, format);
}

Result<void> export_nodes(const std::vector<ExportNode>& nodes, const std::string& path,
                          ExportFormat format) {
  std::vector<Object> objects;
  objects.reserve(nodes.size());
  for (const auto& node : nodes) {
    Object o{node.name, node.parent, node.X_PN, {}, node.role};
    add_set(node.set, o.triangles);
    objects.push_back(std::move(o));
  }
  return write(objects, path, format);
}

Result<void> export_scene(const Scene& scene, const std::string& path, ExportFormat format,
                          const std::vector<ExportItem>& extra) {
  std::vector<ExportItem> items;
  for (const auto& name : scene.names()) {
    items.push_back({name, *scene.find(name), *scene.role(name)});
  }
  items.insert(items.end(), extra.begin(), extra.end());
  return export_sets(items, path, format);
}

Result<void> export_mesh(const TriangleMesh& mesh, const std::string& path, ExportFormat format,
                         Role role) {
  Triangles t;
  for (const auto& tri : mesh.triangles) {
    for (auto i : tri) t.corners.push_back(mesh.vertices[i]);
  }
  if (t.corners.empty()) return make_error(ErrorCode::kEmptyMesh, "mesh has no triangles");
  return write({Object{"mesh", -1, Pose::Identity(), std::move(t), role}}, path, format);
}

}  // namespace kvp::geometry
