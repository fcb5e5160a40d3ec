// Geometry benchmarks: pair queries through the project's API and raw FCL on the same pairs,
// a 10-piece link set against a 50-object scene, decomposition of the Katana meshes and of a
// generated 10^4-triangle mesh, and the swept volume of a 5-link arm motion.
#include <benchmark/benchmark.h>
#include <fcl/geometry/shape/convex.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>

#include <filesystem>
#include <memory>
#include <random>

#include "geometry/decompose.h"
#include "geometry/queries.h"
#include "geometry/scene.h"
#include "geometry/shapes.h"
#include "geometry/swept.h"

namespace g = kvp::geometry;

namespace {

Eigen::Quaterniond random_rotation(std::mt19937& rng) {
  std::normal_distribution<double> n(0, 1);
  return Eigen::Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized();
}

// Pose pairs for two pieces of radius 0.1: half of them overlapping, half 1-10 mm apart... in
// practice a spread of distances 0 - 0.1 m, so GJK and MPR see both outcomes.
std::vector<std::pair<g::Pose, g::Pose>> pose_pairs(std::size_t n, double max_gap) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> gap(-0.05, max_gap);
  std::vector<std::pair<g::Pose, g::Pose>> out;
  for (std::size_t i = 0; i < n; ++i) {
    g::Pose a = g::Pose::Identity(), b = g::Pose::Identity();
    a.linear() = random_rotation(rng).toRotationMatrix();
    b.linear() = random_rotation(rng).toRotationMatrix();
    const Eigen::Vector3d dir = random_rotation(rng) * Eigen::Vector3d::UnitX();
    b.translation() = dir * (0.2 + gap(rng));
    out.emplace_back(a, b);
  }
  return out;
}

// The same polytope as an independent FCL shape (what a caller of raw FCL would build).
std::shared_ptr<fcl::Convexd> raw_fcl(const g::ConvexPolyhedron& p) {
  auto verts = std::make_shared<std::vector<Eigen::Vector3d>>(p.vertices());
  auto faces = std::make_shared<std::vector<int>>();
  for (const auto& f : p.faces()) {
    faces->push_back(static_cast<int>(f.size()));
    faces->insert(faces->end(), f.begin(), f.end());
  }
  return std::make_shared<fcl::Convexd>(verts, static_cast<int>(p.faces().size()), faces);
}

const g::ConvexPolyhedron& sphere(std::size_t vertices) {
  static std::map<std::size_t, g::ConvexPolyhedron> cache;
  auto it = cache.find(vertices);
  if (it == cache.end()) it = cache.emplace(vertices, *g::make_sphere_hull(0.1, vertices)).first;
  return it->second;
}

void PairCollideApi(benchmark::State& state) {
  const auto& a = sphere(state.range(0));
  const auto poses = pose_pairs(256, 0.05);
  std::size_t i = 0, hits = 0;
  for (auto _ : state) {
    const auto& [pa, pb] = poses[i++ & 255];
    const bool hit = g::collide(a, pa, a, pb);
    hits += hit;
    benchmark::DoNotOptimize(hit);
  }
  state.counters["hit_rate"] = static_cast<double>(hits) / static_cast<double>(state.iterations());
}

void PairCollideRawFcl(benchmark::State& state) {
  const auto raw = raw_fcl(sphere(state.range(0)));
  const auto poses = pose_pairs(256, 0.05);
  fcl::CollisionRequestd req;
  req.gjk_solver_type = fcl::GST_LIBCCD;
  std::size_t i = 0, hits = 0;
  for (auto _ : state) {
    const auto& [pa, pb] = poses[i++ & 255];
    fcl::CollisionResultd res;
    const bool hit = fcl::collide(raw.get(), pa, raw.get(), pb, req, res) > 0;
    hits += hit;
    benchmark::DoNotOptimize(hit);
  }
  state.counters["hit_rate"] = static_cast<double>(hits) / static_cast<double>(state.iterations());
}

void PairDistanceApi(benchmark::State& state) {
  const auto& a = sphere(state.range(0));
  const auto poses = pose_pairs(256, 0.05);
  std::size_t i = 0;
  for (auto _ : state) {
    const auto& [pa, pb] = poses[i++ & 255];
    benchmark::DoNotOptimize(g::distance(a, pa, a, pb));
  }
}

void PairDistanceRawFcl(benchmark::State& state) {
  const auto raw = raw_fcl(sphere(state.range(0)));
  const auto poses = pose_pairs(256, 0.05);
  fcl::DistanceRequestd req;
  req.gjk_solver_type = fcl::GST_LIBCCD;
  std::size_t i = 0;
  for (auto _ : state) {
    const auto& [pa, pb] = poses[i++ & 255];
    fcl::DistanceResultd res;
    benchmark::DoNotOptimize(fcl::distance(raw.get(), pa, raw.get(), pb, req, res));
  }
}

BENCHMARK(PairCollideApi)->Arg(20)->Arg(100);
BENCHMARK(PairCollideRawFcl)->Arg(20)->Arg(100);
BENCHMARK(PairDistanceApi)->Arg(20)->Arg(100);
BENCHMARK(PairDistanceRawFcl)->Arg(20)->Arg(100);

// --- a 10-piece link set against a 50-object scene --------------------------------------------

struct SceneFixture {
  g::Scene scene;
  g::ConvexSet link;
  std::vector<g::Pose> poses;
  SceneFixture() {
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-1.0, 1.0), s(0.03, 0.15);
    for (int i = 0; i < 50; ++i) {
      g::Pose p = g::Pose::Identity();
      p.linear() = random_rotation(rng).toRotationMatrix();
      p.translation() = Eigen::Vector3d(u(rng), u(rng), 0.5 * (u(rng) + 1));
      auto shape =
          (i % 2) ? *g::make_box({s(rng), s(rng), s(rng)}) : *g::make_cylinder(s(rng), s(rng), 16);
      (void)scene.add("obj" + std::to_string(i), *g::ConvexSet::create({shape}, p));
    }
    // A 0.5 m link of 10 pieces (20-vertex hulls, 5 cm radius) along x.
    for (int k = 0; k < 10; ++k) {
      auto piece = *g::make_sphere_hull(0.05, 20);
      link.add(*piece.transformed(g::make_translation(0.05 * k, 0, 0)));
    }
    for (int i = 0; i < 256; ++i) {
      g::Pose p = g::Pose::Identity();
      p.linear() = random_rotation(rng).toRotationMatrix();
      p.translation() = Eigen::Vector3d(u(rng), u(rng), 0.5 * (u(rng) + 1));
      poses.push_back(p);
    }
  }
};

SceneFixture& fixture() {
  static SceneFixture f;
  return f;
}

void SetVsSceneCollides(benchmark::State& state) {
  auto& f = fixture();
  std::size_t i = 0, hits = 0;
  for (auto _ : state) {
    (void)f.link.set_pose(f.poses[i++ & 255]);
    const bool hit = f.scene.collides(f.link);
    hits += hit;
    benchmark::DoNotOptimize(hit);
  }
  state.counters["hit_rate"] = static_cast<double>(hits) / static_cast<double>(state.iterations());
}

void SetVsSceneDistance(benchmark::State& state) {
  auto& f = fixture();
  std::size_t i = 0;
  for (auto _ : state) {
    (void)f.link.set_pose(f.poses[i++ & 255]);
    benchmark::DoNotOptimize(f.scene.distance(f.link).distance);
  }
}

BENCHMARK(SetVsSceneCollides);
BENCHMARK(SetVsSceneDistance);

// --- decomposition ---------------------------------------------------------------------------

void report_counters(benchmark::State& state, const g::QualityReport& r) {
  std::size_t maxv = 0;
  for (auto n : r.vertices_per_piece) maxv = std::max(maxv, n);
  state.counters["pieces"] = static_cast<double>(r.pieces);
  state.counters["max_vertices"] = static_cast<double>(maxv);
  state.counters["hausdorff_mesh_mm"] = r.hausdorff_mesh_to_pieces * 1e3;
  state.counters["hausdorff_pieces_mm"] = r.hausdorff_pieces_to_mesh * 1e3;
  state.counters["volume_ratio"] = r.volume_ratio;
  state.counters["triangles"] = static_cast<double>(r.input_triangles);
}

void DecomposeMesh(benchmark::State& state, const g::TriangleMesh* mesh) {
  g::QualityReport last;
  for (auto _ : state) {
    auto d = g::decompose(*mesh);
    if (!d) {
      state.SkipWithError(d.error().what().c_str());
      return;
    }
    last = d->report;
  }
  report_counters(state, last);
}

void DecomposeFile(benchmark::State& state, const std::string& path) {
  auto mesh = g::load_mesh(path);
  if (!mesh) {
    state.SkipWithError(mesh.error().what().c_str());
    for (auto _ : state) {
    }
    return;
  }
  DecomposeMesh(state, &*mesh);
}

void register_decompositions() {
  namespace fs = std::filesystem;
  const fs::path dir(KVP_KATANA_MESH_DIR);
  std::vector<fs::path> files;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    if (e.path().extension() == ".stl") files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  for (const auto& f : files) {
    std::string name = f.stem().string();
    if (name.rfind("katana_", 0) == 0) name = name.substr(7);
    benchmark::RegisterBenchmark(("Decompose/" + name).c_str(), DecomposeFile, f.string())
        ->Unit(benchmark::kMillisecond)
        ->Iterations(3);
  }
  static const g::TriangleMesh torus = g::make_torus_mesh(0.1, 0.03, 100, 50);  // 10^4 triangles
  benchmark::RegisterBenchmark("Decompose/generated_torus_10k", DecomposeMesh, &torus)
      ->Unit(benchmark::kMillisecond)
      ->Iterations(3);
}

// --- swept volume of a 5-link arm ------------------------------------------------------------

struct Arm5 {
  // Katana-like: base yaw (z), shoulder/elbow/wrist pitch (y), wrist roll (x); link lengths.
  std::vector<g::ConvexSet> links;
  std::vector<double> lengths{0.2, 0.19, 0.14, 0.1, 0.08};
  std::vector<Eigen::Vector3d> axes{Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitY(),
                                    Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitY(),
                                    Eigen::Vector3d::UnitX()};
  Arm5() {
    for (std::size_t i = 0; i < 5; ++i) {
      const double l = lengths[i];
      // Two pieces per link: a box and a cylinder joint housing.
      auto box = *g::make_box({0.03, 0.03, l / 2});
      auto cyl = *g::make_cylinder(0.035, 0.03, 12);
      g::ConvexSet set({*box.transformed(g::make_translation(0, 0, l / 2)),
                        *cyl.transformed(Eigen::Isometry3d(
                            Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX())))});
      links.push_back(set);
    }
  }
  // Frames: joint i at the origin of link i; link i extends along its local z.
  std::vector<g::Pose> fk(const Eigen::VectorXd& q, std::vector<g::JointAxis>* out_axes) const {
    std::vector<g::Pose> poses;
    g::Pose p = g::Pose::Identity();
    for (int i = 0; i < 5; ++i) {
      if (out_axes) {
        out_axes->push_back({p.translation(), p.linear() * axes[i], true});
      }
      p.rotate(Eigen::AngleAxisd(q[i], axes[i]));
      poses.push_back(p);
      p.translate(Eigen::Vector3d(0, 0, lengths[i]));
    }
    return poses;
  }
  g::SweepKinematics kinematics() const {
    g::SweepKinematics k;
    k.link_poses = [this](const Eigen::VectorXd& q) { return fk(q, nullptr); };
    k.joint_axes = [this](const Eigen::VectorXd& q) {
      std::vector<g::JointAxis> axes_out;
      fk(q, &axes_out);
      return axes_out;
    };
    k.link_joints = {{0}, {0, 1}, {0, 1, 2}, {0, 1, 2, 3}, {0, 1, 2, 3, 4}};
    return k;
  }
  std::vector<Eigen::VectorXd> path() const {
    Eigen::VectorXd a(5), b(5), c(5);
    a << -1.0, 0.3, 0.5, 0.2, 0.0;
    b << 0.5, -0.4, 1.2, -0.6, 1.5;
    c << 1.4, 0.6, 0.2, 0.9, -1.0;
    return {a, b, c};
  }
};

void SweptArm5(benchmark::State& state, bool inflate) {
  const Arm5 arm;
  const auto kin = arm.kinematics();
  const auto path = arm.path();
  g::SweepOptions opt;
  opt.tolerance = 0.005;
  opt.inflate = inflate;
  g::SweptVolume last;
  for (auto _ : state) {
    auto s = g::sweep(arm.links, kin, path, opt);
    if (!s) {
      state.SkipWithError(s.error().what().c_str());
      return;
    }
    last = std::move(*s);
  }
  auto err = g::measure_sweep_error(last, arm.links, kin, path, 2000);
  state.counters["pieces"] = static_cast<double>(last.set.size());
  state.counters["vertices"] = static_cast<double>(last.set.vertex_count());
  state.counters["fk_evals"] = static_cast<double>(last.configurations);
  state.counters["bound_mm"] = last.max_bound * 1e3;
  state.counters["measured_err_mm"] = err ? *err * 1e3 : -1;
}
BENCHMARK_CAPTURE(SweptArm5, tol5mm, false)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(SweptArm5, tol5mm_inflated, true)->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
  register_decompositions();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
