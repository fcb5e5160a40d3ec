#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>

#include "geometry/decompose.h"
#include "geometry/mesh.h"
#include "geometry/queries.h"

namespace kvp::geometry {
namespace {

namespace fs = std::filesystem;

fs::path tmp_dir() {
  fs::path d = fs::path(KVP_TEST_TMP) / "mesh";
  fs::create_directories(d);
  return d;
}

fs::path write(const std::string& name, const std::string& text) {
  fs::path p = tmp_dir() / name;
  std::ofstream(p) << text;
  return p;
}

// A unit cube [0,1]^3 as an STL with per-face vertices (36 vertices before welding).
std::string cube_stl() {
  const int f[12][3] = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                        {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  std::string s = "solid cube\n";
  for (auto& t : f) {
    s += " facet normal 0 0 0\n  outer loop\n";
    for (int k = 0; k < 3; ++k) {
      const int v = t[k];
      s += "   vertex " + std::to_string(v & 1) + " " + std::to_string((v >> 1) & 1) + " " +
           std::to_string((v >> 2) & 1) + "\n";
    }
    s += "  endloop\n endfacet\n";
  }
  return s + "endsolid cube\n";
}

std::string cube_obj() {
  std::string s;
  for (int v = 0; v < 8; ++v) {
    s += "v " + std::to_string(v & 1) + " " + std::to_string((v >> 1) & 1) + " " +
         std::to_string((v >> 2) & 1) + "\n";
  }
  s += "f 1 3 2\nf 2 3 4\nf 5 6 7\nf 6 8 7\nf 1 2 5\nf 2 6 5\nf 3 7 4\nf 4 7 8\nf 1 5 3\nf 3 5 "
       "7\nf 2 4 6\nf 4 8 6\n";
  return s;
}

TEST(MeshLoad, StlIsWelded) {
  auto m = load_mesh(write("cube.stl", cube_stl()).string());
  ASSERT_TRUE(m) << m.error().what();
  EXPECT_EQ(m->vertices.size(), 8u);
  EXPECT_EQ(m->triangles.size(), 12u);
  auto c = check_mesh(*m);
  EXPECT_TRUE(c.closed());
  EXPECT_EQ(c.components, 1u);
  EXPECT_NEAR(std::abs(m->volume()), 1.0, 1e-9);
}

TEST(MeshLoad, ObjAndPlyAndScale) {
  auto m = load_mesh(write("cube.obj", cube_obj()).string(), {.scale = 0.001});
  ASSERT_TRUE(m) << m.error().what();
  EXPECT_EQ(m->vertices.size(), 8u);
  EXPECT_NEAR(m->bounds().sizes().x(), 0.001, 1e-12);
  std::string ply =
      "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
      "property float z\nelement face 4\nproperty list uchar int vertex_indices\n"
      "end_header\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
  auto t = load_mesh(write("tet.ply", ply).string());
  ASSERT_TRUE(t) << t.error().what();
  EXPECT_EQ(t->triangles.size(), 4u);
  EXPECT_NEAR(std::abs(t->volume()), 1.0 / 6, 1e-9);
}

TEST(MeshLoad, KatanaCollada) {
  const fs::path dae =
      fs::path(KVP_SOURCE_DIR) /
      "../shared/data/models/katana/katana_description/collada/katana_450_6m90a.dae";
  if (!fs::exists(dae)) GTEST_SKIP() << "no shared Katana model at " << dae;
  // assimp 5.2 cannot read this file's vertex referencing: a clear error, not a crash.
  auto m = load_mesh(dae.string());
  if (m) {
    EXPECT_GT(m->triangles.size(), 1000u);
  } else {
    EXPECT_EQ(m.error().code, ErrorCode::kParseError) << m.error().what();
    EXPECT_NE(m.error().message.find("katana_450_6m90a.dae"), std::string::npos);
  }
}

TEST(MeshErrors, BadFiles) {
  auto missing = load_mesh((tmp_dir() / "nope.stl").string());
  ASSERT_FALSE(missing);
  EXPECT_EQ(missing.error().code, ErrorCode::kIoError);
  auto unknown = load_mesh(write("thing.qqq", "hello").string());
  ASSERT_FALSE(unknown);
  EXPECT_EQ(unknown.error().code, ErrorCode::kUnknownFormat) << unknown.error().what();
  auto garbage = load_mesh(write("garbage.ply", "this is not a ply file\n").string());
  ASSERT_FALSE(garbage);
  EXPECT_TRUE(garbage.error().code == ErrorCode::kUnknownFormat ||
              garbage.error().code == ErrorCode::kParseError)
      << garbage.error().what();
  auto empty = load_mesh(write("empty.obj", "# nothing\nv 0 0 0\n").string());
  ASSERT_FALSE(empty);
  EXPECT_TRUE(empty.error().code == ErrorCode::kEmptyMesh ||
              empty.error().code == ErrorCode::kParseError)
      << empty.error().what();
  auto flat = load_mesh(write("line.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n").string());
  ASSERT_FALSE(flat);
  EXPECT_EQ(flat.error().code, ErrorCode::kEmptyMesh) << flat.error().what();
  EXPECT_EQ(load_mesh(write("cube2.obj", cube_obj()).string(), {.scale = -1}).error().code,
            ErrorCode::kInvalidArgument);
}

TEST(MeshCheck, NonManifoldAndOpen) {
  TriangleMesh fan;  // three triangles on one edge
  fan.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0, -1, 0}};
  fan.triangles = {{0, 1, 2}, {0, 1, 3}, {0, 1, 4}};
  auto c = check_mesh(fan);
  EXPECT_EQ(c.non_manifold_edges, 1u);
  EXPECT_GT(c.boundary_edges, 0u);
  EXPECT_FALSE(c.closed());
  auto d = decompose(fan);
  ASSERT_FALSE(d);
  EXPECT_EQ(d.error().code, ErrorCode::kNonManifold) << d.error().what();
}

TEST(Decompose, ErrorsOnBadInput) {
  EXPECT_EQ(decompose(TriangleMesh{}).error().code, ErrorCode::kEmptyMesh);
  TriangleMesh square;  // flat and open
  square.vertices = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  square.triangles = {{0, 1, 2}, {0, 2, 3}};
  EXPECT_EQ(decompose(square).error().code, ErrorCode::kNonManifold);
  DecompositionParams open_ok;
  open_ok.max_boundary_fraction = 1.0;
  auto flat = decompose(square, open_ok);
  ASSERT_FALSE(flat);
  EXPECT_EQ(flat.error().code, ErrorCode::kDegenerate) << flat.error().what();
  TriangleMesh zero;
  zero.vertices = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
  zero.triangles = {{0, 1, 2}};
  EXPECT_EQ(decompose(zero).error().code, ErrorCode::kDegenerate);
  TriangleMesh bad_index = make_torus_mesh(1, 0.2, 8, 6);
  bad_index.triangles[0][0] = 1000;
  EXPECT_EQ(decompose(bad_index).error().code, ErrorCode::kInvalidArgument);
  DecompositionParams p;
  p.max_pieces = 0;
  EXPECT_EQ(decompose(make_torus_mesh(1, 0.2, 8, 6), p).error().code, ErrorCode::kInvalidArgument);
  p = {};
  p.concavity = std::nan("");
  EXPECT_EQ(decompose(make_torus_mesh(1, 0.2, 8, 6), p).error().code, ErrorCode::kInvalidArgument);
}

TEST(Decompose, LPrism) {
  const auto mesh = make_l_prism_mesh(0.3, 0.3, 0.06, 0.05);
  EXPECT_TRUE(check_mesh(mesh).closed());
  EXPECT_NEAR(mesh.volume(), (0.3 * 0.06 + 0.06 * 0.24) * 0.05, 1e-12);
  auto d = decompose(mesh);
  ASSERT_TRUE(d) << d.error().what();
  const auto& r = d->report;
  EXPECT_GE(r.pieces, 2u);
  EXPECT_LE(r.pieces, 16u);
  EXPECT_LT(r.hausdorff_mesh_to_pieces, 0.003);
  EXPECT_LT(r.hausdorff_pieces_to_mesh, 0.01);
  EXPECT_NEAR(r.volume_ratio, 1.0, 0.25);  // the two bars' hulls overlap at the corner
  // The pieces must leave the inside corner of the L free.
  auto probe =
      *ConvexSet::create({*ConvexPolyhedron::from_points(std::vector<Eigen::Vector3d>{
                             {0.2, 0.2, 0}, {0.22, 0.2, 0}, {0.2, 0.22, 0}, {0.2, 0.2, 0.01}})},
                         Pose::Identity());
  EXPECT_FALSE(collide(d->set, probe));
}

TEST(Decompose, TorusBudgets) {
  const auto mesh = make_torus_mesh(0.1, 0.03, 48, 16);  // 1536 triangles
  DecompositionParams p;
  p.max_pieces = 12;
  p.max_vertices_per_piece = 16;
  auto d = decompose(mesh, p);
  ASSERT_TRUE(d) << d.error().what();
  EXPECT_LE(d->report.pieces, 12u);
  EXPECT_GE(d->report.pieces, 4u);  // a torus is not convex: the hole must stay open
  for (auto n : d->report.vertices_per_piece) EXPECT_LE(n, 16u);
  EXPECT_EQ(d->report.vertices_per_piece.size(), d->report.pieces);
  EXPECT_LT(d->report.hausdorff_mesh_to_pieces, 0.02);
  // The centre of the hole is free.
  auto probe = *ConvexSet::create({*ConvexPolyhedron::from_points(std::vector<Eigen::Vector3d>{
                                      {0, 0, 0}, {0.01, 0, 0}, {0, 0.01, 0}, {0, 0, 0.01}})},
                                  Pose::Identity());
  EXPECT_FALSE(collide(d->set, probe));
  EXPECT_NE(d->report.to_json().find("\"pieces\": "), std::string::npos);
}

TEST(Decompose, CacheRoundTrip) {
  const fs::path dir = tmp_dir() / "cache";
  fs::remove_all(dir);
  DecompositionCache cache(dir);
  const auto mesh = make_l_prism_mesh(0.3, 0.3, 0.06, 0.05);
  auto first = cache.get_or_compute(mesh);
  ASSERT_TRUE(first) << first.error().what();
  EXPECT_FALSE(first->report.from_cache);
  const auto t0 = std::chrono::steady_clock::now();
  auto second = cache.get_or_compute(mesh);
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_TRUE(second);
  EXPECT_TRUE(second->report.from_cache);
  EXPECT_LT(ms, 50.0);
  EXPECT_EQ(second->set.size(), first->set.size());
  EXPECT_NEAR(second->set.volume(), first->set.volume(), 1e-12);
  EXPECT_EQ(second->report.hausdorff_mesh_to_pieces, first->report.hausdorff_mesh_to_pieces);
  DecompositionParams other;
  other.max_pieces = 2;
  EXPECT_NE(decomposition_key(mesh, other), decomposition_key(mesh, {}));
  auto third = cache.get_or_compute(mesh, other);
  ASSERT_TRUE(third);
  EXPECT_FALSE(third->report.from_cache);
  EXPECT_LE(third->set.size(), 2u);
  // A corrupt cache file is ignored, not trusted.
  std::ofstream(dir / (decomposition_key(mesh, {}) + ".kvpdec"), std::ios::trunc) << "junk";
  auto fourth = cache.get_or_compute(mesh);
  ASSERT_TRUE(fourth);
  EXPECT_FALSE(fourth->report.from_cache);
  // Through a file.
  auto file = write("cube_cache.obj", cube_obj());
  auto f1 = decompose_file(file.string(), {}, {}, &cache);
  ASSERT_TRUE(f1) << f1.error().what();
  auto f2 = decompose_file(file.string(), {}, {}, &cache);
  ASSERT_TRUE(f2);
  EXPECT_FALSE(f1->report.from_cache);
  EXPECT_TRUE(f2->report.from_cache);
  EXPECT_NEAR(f2->set.volume(), 1.0, 1e-9);
}

TEST(MeshSimplify, ReachesTarget) {
  const auto mesh = make_torus_mesh(0.1, 0.03, 100, 50);  // 10^4 triangles
  ASSERT_EQ(mesh.triangles.size(), 10000u);
  auto s = simplify(mesh, 1000, 0.005);
  ASSERT_TRUE(s);
  EXPECT_LE(s->triangles.size(), 1100u);
  EXPECT_GT(s->triangles.size(), 200u);
  auto none = simplify(mesh, 1000, 0.0);  // no error allowed: stays (almost) as is
  ASSERT_TRUE(none);
  EXPECT_GT(none->triangles.size(), 5000u);
}

}  // namespace
}  // namespace kvp::geometry

namespace kvp::geometry {
namespace {

// The acceptance numbers on the real Katana meshes (read from the shared data folder
// beside the source tree; skipped when it is absent).
TEST(DecomposeKatana, EveryLinkWithinBudgets) {
  namespace fs = std::filesystem;
  const fs::path dir =
      fs::path(KVP_SOURCE_DIR) / "../shared/data/models/katana/katana_description/meshes/katana";
  if (!fs::is_directory(dir)) GTEST_SKIP() << "no shared Katana meshes at " << dir;
  std::size_t n = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().extension() != ".stl") continue;
    ++n;
    auto d = decompose_file(e.path().string(), {});
    ASSERT_TRUE(d) << e.path() << ": " << d.error().what();
    const auto& r = d->report;
    EXPECT_LE(r.pieces, 16u) << e.path();
    for (auto v : r.vertices_per_piece) EXPECT_LE(v, 32u) << e.path();
    EXPECT_LE(r.hausdorff_mesh_to_pieces, 0.030) << e.path();
    EXPECT_LE(r.hausdorff_pieces_to_mesh, 0.030) << e.path();
    EXPECT_GT(r.volume_ratio, 0.8) << e.path();
  }
  EXPECT_GE(n, 10u);
}

}  // namespace
}  // namespace kvp::geometry

namespace kvp::geometry {
namespace {

TEST(Decompose, OddButValidMeshes) {
  TriangleMesh tet;
  tet.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  tet.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  auto d = decompose(tet);
  ASSERT_TRUE(d) << d.error().what();
  EXPECT_EQ(d->report.pieces, 1u);
  EXPECT_NEAR(d->set.volume(), 1.0 / 6, 1e-12);
  // Inside-out: turned outward, still one piece.
  for (auto& t : tet.triangles) std::swap(t[0], t[1]);
  d = decompose(tet);
  ASSERT_TRUE(d) << d.error().what();
  EXPECT_EQ(d->report.pieces, 1u);
  // Two separate components stay two pieces; forced to one, the hull bridges the gap.
  TriangleMesh two = make_l_prism_mesh(0.3, 0.3, 0.06, 0.05);
  TriangleMesh other = make_l_prism_mesh(0.3, 0.3, 0.06, 0.05);
  const auto base = static_cast<std::uint32_t>(two.vertices.size());
  for (auto v : other.vertices) two.vertices.push_back(v + Eigen::Vector3d(1, 0, 0));
  for (auto t : other.triangles) two.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
  d = decompose(two);
  ASSERT_TRUE(d) << d.error().what();
  EXPECT_GE(d->report.pieces, 4u);
  DecompositionParams one;
  one.max_pieces = 1;
  d = decompose(two, one);
  ASSERT_TRUE(d) << d.error().what();
  EXPECT_EQ(d->report.pieces, 1u);
  EXPECT_GT(d->report.hausdorff_pieces_to_mesh, 0.1);  // the report shows the bridged gap
  // Too small for a hull: a clear error.
  TriangleMesh tiny = tet;
  for (auto& v : tiny.vertices) v *= 1e-5;
  auto small = decompose(tiny);
  ASSERT_FALSE(small);
  EXPECT_EQ(small.error().code, ErrorCode::kDegenerate);
  EXPECT_NE(small.error().message.find("1e-12"), std::string::npos);
}

}  // namespace
}  // namespace kvp::geometry
