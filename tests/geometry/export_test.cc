#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>

#include "gltf_doc.h"

#include "geometry/export.h"
#include "geometry/mesh.h"
#include "geometry/shapes.h"
#include "geometry/view.h"

namespace kvp::geometry {
namespace {

namespace fs = std::filesystem;

TEST(Export, SceneRoundTripsThroughAssimp) {
  const fs::path dir = fs::path(KVP_TEST_TMP) / "export";
  fs::create_directories(dir);
  Scene scene;
  ASSERT_TRUE(scene.add(
      "table", *ConvexSet::create({*make_box({0.5, 0.5, 0.02})}, make_translation(0, 0, -0.02))));
  ASSERT_TRUE(scene.add(
      "cup", *ConvexSet::create({*make_cylinder(0.04, 0.05)}, make_translation(0, 0, 0.05)),
      Role::kMovable));
  auto cone = *make_view_cone(CameraModel{}, make_translation(0, 0, 1));
  std::vector<ExportItem> extra{{"view", cone, Role::kViewCone},
                                {"torus", *make_torus(0.3, 0.05), Role::kSwept}};
  for (const char* name : {"scene.glb", "scene.obj", "scene.gltf"}) {
    const std::string path = (dir / name).string();
    auto fmt = export_format_for(path);
    ASSERT_TRUE(fmt);
    auto ok = export_scene(scene, path, *fmt, extra);
    ASSERT_TRUE(ok) << ok.error().what();
    ASSERT_TRUE(fs::exists(path));
    EXPECT_GT(fs::file_size(path), 500u);
    // Read back: the view cone (far 5 m, fov 1 rad, aspect 4/3) is the widest object.
    auto back = load_mesh(path);
    ASSERT_TRUE(back) << back.error().what();
    EXPECT_NEAR(back->bounds().max().x(), 5 * std::tan(0.5) * 4 / 3, 1e-3) << name;
    EXPECT_NEAR(back->bounds().min().z(), -0.05, 1e-4) << name;  // the torus tube
  }
  std::ifstream glb(dir / "scene.glb", std::ios::binary);
  char magic[4];
  glb.read(magic, 4);
  EXPECT_EQ(std::string(magic, 4), "glTF");
  EXPECT_EQ(role_colour(Role::kSwept)[0], 0.9f);
}

// A random tree of frames with boxes, written as .gltf and .glb and read back by an independent
// reader: the same nodes (names, parents), each node's world matrix the composition of the poses
// given, its vertices where the set puts them, no extension, valid accessors.
TEST(ExportNodes, RandomTreesRoundTripAsPlainGltf) {
  const fs::path dir = fs::path(KVP_TEST_TMP) / "export_nodes";
  fs::create_directories(dir);
  for (uint64_t seed = 1; seed <= 12; ++seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    std::uniform_int_distribution<int> roles(0, 4);
    std::vector<ExportNode> nodes;
    std::vector<Pose> world;  // expected X_WN
    const int n = 1 + static_cast<int>(rng() % 25);
    for (int i = 0; i < n; ++i) {
      ExportNode node;
      // Names a JSON writer must escape, and repeated names (glTF allows them).
      node.name = i % 7 == 3 ? fmt::format("o\\\"{}\"\t", i) : fmt::format("n{}", i % 11);
      node.parent = i == 0 ? -1 : static_cast<int>(rng() % (i + 1)) - 1;
      node.X_PN = make_translation(u(rng), u(rng), u(rng)) *
                  Eigen::Quaterniond(Eigen::Vector4d(u(rng), u(rng), u(rng), u(rng)).normalized());
      if (rng() % 4 != 0) {
        auto box = *make_box({0.05 + 0.2 * std::abs(u(rng)), 0.05 + 0.2 * std::abs(u(rng)), 0.1});
        node.set = *ConvexSet::create({box}, make_translation(u(rng) / 4, 0, 0));
      }
      node.role = static_cast<Role>(roles(rng));
      world.push_back(node.parent < 0 ? node.X_PN : world[node.parent] * node.X_PN);
      nodes.push_back(std::move(node));
    }
    // OBJ (through assimp) has no nodes to keep: the vertices must land in the world frame.
    Aabb all;
    for (int i = 0; i < n; ++i) {
      for (const auto& piece : nodes[i].set.pieces()) {
        for (const auto& v : piece.vertices()) all.extend(world[i] * nodes[i].set.pose() * v);
      }
    }
    if (!all.isEmpty()) {
      const std::string obj = (dir / "tree.obj").string();
      ASSERT_TRUE(export_nodes(nodes, obj, ExportFormat::kObj));
      auto back = load_mesh(obj);
      ASSERT_TRUE(back) << back.error().what();
      EXPECT_LT((back->bounds().min() - all.min()).cwiseAbs().maxCoeff(), 1e-5) << seed;
      EXPECT_LT((back->bounds().max() - all.max()).cwiseAbs().maxCoeff(), 1e-5) << seed;
    }
    for (const char* name : {"tree.gltf", "tree.glb"}) {
      const std::string path = (dir / name).string();
      ASSERT_TRUE(export_nodes(nodes, path, *export_format_for(path))) << seed;
      const auto doc = kvp::test::GltfDoc::read(path);
      ASSERT_EQ(doc.nodes.size(), nodes.size() + 1) << seed;  // + the root "kvp"
      EXPECT_EQ(doc.nodes[0].name, "kvp");
      for (int i = 0; i < n; ++i) {
        const auto& got = doc.nodes[i + 1];
        EXPECT_EQ(got.name, nodes[i].name) << seed;
        EXPECT_EQ(got.parent, nodes[i].parent + 1) << seed << " node " << i;
        EXPECT_LT((got.world - world[i].matrix()).cwiseAbs().maxCoeff(), 1e-12) << seed;
        EXPECT_EQ(got.mesh >= 0, !nodes[i].set.empty());
        if (nodes[i].set.empty()) continue;
        EXPECT_EQ(doc.material_names.at(got.material), to_string(nodes[i].role));
        Aabb expected;
        for (const auto& v : nodes[i].set.pieces()[0].vertices()) {
          expected.extend(world[i] * nodes[i].set.pose() * v);
        }
        EXPECT_LT((got.bounds.min() - expected.min()).cwiseAbs().maxCoeff(), 1e-6) << seed;
        EXPECT_LT((got.bounds.max() - expected.max()).cwiseAbs().maxCoeff(), 1e-6) << seed;
      }
    }
  }
}

TEST(ExportNodes, TranslucentRolesBlendAndTheFlatExportStaysReadable) {
  const fs::path dir = fs::path(KVP_TEST_TMP) / "export_nodes";
  fs::create_directories(dir);
  const std::string path = (dir / "flat.gltf").string();
  ASSERT_TRUE(export_sets({{"box", ConvexSet({*make_box({1, 1, 1})}), Role::kSwept}}, path,
                          ExportFormat::kGltf));
  const auto doc = kvp::test::GltfDoc::read(path);
  for (const auto& m : doc.json["materials"]) {
    const bool translucent = m["name"] == "swept" || m["name"] == "view_cone";
    EXPECT_EQ(m.value("alphaMode", "OPAQUE"), translucent ? "BLEND" : "OPAQUE") << m.dump();
    EXPECT_EQ(m["pbrMetallicRoughness"]["baseColorFactor"][3].get<double>() < 1.0, translucent);
  }
  ASSERT_EQ(doc.find("box"), 1);
  EXPECT_NEAR(doc.nodes[1].bounds.max().x(), 1.0, 1e-7);
}

TEST(ExportNodes, ParentsMustComeFirstAndPosesBeFinite) {
  auto box = *make_box({1, 1, 1});
  std::vector<ExportNode> later{{"a", 1, Pose::Identity(), ConvexSet({box}), Role::kStatic},
                                {"b", -1, Pose::Identity(), {}, Role::kStatic}};
  auto e1 = export_nodes(later, "/tmp/kvp_never.gltf", ExportFormat::kGltf);
  ASSERT_FALSE(e1);
  EXPECT_EQ(e1.error().code, ErrorCode::kInvalidArgument);
  EXPECT_NE(e1.error().message.find("'a'"), std::string::npos) << e1.error().message;
  Pose nan = Pose::Identity();
  nan.translation().x() = std::nan("");
  auto e2 =
      export_nodes({{"c", -1, nan, {}, Role::kStatic}}, "/tmp/kvp_never.gltf", ExportFormat::kGltf);
  ASSERT_FALSE(e2);
  EXPECT_NE(e2.error().message.find("non-finite"), std::string::npos);
  EXPECT_FALSE(fs::exists("/tmp/kvp_never.gltf"));
  EXPECT_EQ(export_nodes({}, "/tmp/kvp_never.gltf", ExportFormat::kGltf).error().code,
            ErrorCode::kInvalidArgument);
}

TEST(ExportErrors, BadInput) {
  EXPECT_EQ(export_format_for("x.stlx").error().code, ErrorCode::kUnknownFormat);
  EXPECT_EQ(export_sets({}, "/tmp/none.glb", ExportFormat::kGlb).error().code,
            ErrorCode::kInvalidArgument);
  auto box = *make_box({1, 1, 1});
  auto bad = export_sets({{"b", ConvexSet({box}), Role::kStatic}}, "/nonexistent-dir/x.glb",
                         ExportFormat::kGlb);
  ASSERT_FALSE(bad);
  EXPECT_EQ(bad.error().code, ErrorCode::kIoError);
}

}  // namespace
}  // namespace kvp::geometry
