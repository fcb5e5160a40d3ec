#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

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
