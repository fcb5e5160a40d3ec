// kvp-geometry: decomposes a mesh file into convex pieces and writes the pieces and the quality
// report. Examples:
//   kvp-geometry decompose link.stl -o link_pieces.glb --report link.json
//   kvp-geometry decompose part.obj --scale 0.001 --max-pieces 8 --vertices 24 --cache ~/.cache/kvp
//   kvp-geometry info link.stl
#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include <cstdio>
#include <fstream>

#include "geometry/decompose.h"
#include "geometry/export.h"
#include "geometry/mesh.h"

namespace g = kvp::geometry;

namespace {

int fail(const g::Error& e) {
  std::fprintf(stderr, "kvp-geometry: %s\n", e.what().c_str());
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"KVP geometry: convex decomposition of meshes"};
  app.require_subcommand(1);

  std::string input, output, report_path, cache_dir, role_name = "movable", mesh_out;
  g::DecompositionParams params;
  g::MeshLoadOptions load;

  auto* dec = app.add_subcommand("decompose", "decompose a mesh file into convex pieces");
  dec->add_option("input", input, "mesh file (STL, OBJ, PLY, COLLADA, glTF, ...)")->required();
  dec->add_option("-o,--output", output, "pieces file (.glb, .gltf or .obj)");
  dec->add_option("--report", report_path, "quality report (JSON) file; '-' for stdout");
  dec->add_option("--mesh-out", mesh_out, "also write the loaded input mesh (.glb/.gltf/.obj)");
  dec->add_option("--max-pieces", params.max_pieces, "maximum number of pieces")
      ->capture_default_str();
  dec->add_option("--concavity", params.concavity, "HACD concavity tolerance, metres")
      ->capture_default_str();
  dec->add_option("--vertices", params.max_vertices_per_piece, "maximum vertices per piece")
      ->capture_default_str();
  dec->add_option("--target-triangles", params.target_triangles,
                  "simplify to this many triangles first (0: no simplification)")
      ->capture_default_str();
  dec->add_option("--simplify-error", params.simplify_error,
                  "largest surface change the simplification may make, metres")
      ->capture_default_str();
  dec->add_option("--samples", params.quality_samples, "surface samples for the Hausdorff report")
      ->capture_default_str();
  dec->add_option("--scale", load.scale, "multiply coordinates (0.001 for millimetres)")
      ->capture_default_str();
  dec->add_option("--cache", cache_dir, "cache directory (results keyed by content + parameters)");
  dec->add_option("--role", role_name, "colour of the pieces: static, movable, robot, swept")
      ->check(CLI::IsMember({"static", "movable", "robot", "swept"}))
      ->capture_default_str();

  auto* info = app.add_subcommand("info", "load a mesh and print its size and defects");
  info->add_option("input", input, "mesh file")->required();
  info->add_option("--scale", load.scale, "multiply coordinates")->capture_default_str();

  CLI11_PARSE(app, argc, argv);

  if (info->parsed()) {
    auto mesh = g::load_mesh(input, load);
    if (!mesh) return fail(mesh.error());
    const auto c = g::check_mesh(*mesh);
    const auto b = mesh->bounds();
    std::printf(
        "%s: %zu vertices, %zu triangles, %zu components, %zu boundary edges, %zu non-manifold "
        "edges, %zu degenerate triangles\n  size %.4f x %.4f x %.4f m, volume %.6g m^3, area "
        "%.6g m^2\n",
        input.c_str(), c.vertices, c.triangles, c.components, c.boundary_edges,
        c.non_manifold_edges, c.degenerate_triangles, b.sizes().x(), b.sizes().y(), b.sizes().z(),
        mesh->volume(), mesh->area());
    return 0;
  }

  std::optional<g::DecompositionCache> cache;
  if (!cache_dir.empty()) cache.emplace(cache_dir);
  auto result = g::decompose_file(input, params, load, cache ? &*cache : nullptr);
  if (!result) return fail(result.error());
  std::fprintf(stderr, "%s: %s\n", input.c_str(), result->report.to_text().c_str());

  if (!output.empty()) {
    auto format = g::export_format_for(output);
    if (!format) return fail(format.error());
    const g::Role role = role_name == "static"  ? g::Role::kStatic
                         : role_name == "robot" ? g::Role::kRobot
                         : role_name == "swept" ? g::Role::kSwept
                                                : g::Role::kMovable;
    std::vector<g::ExportItem> items;
    for (std::size_t i = 0; i < result->set.size(); ++i) {
      items.push_back({fmt::format("piece{}", i), g::ConvexSet({result->set.pieces()[i]}), role});
    }
    auto ok = g::export_sets(items, output, *format);
    if (!ok) return fail(ok.error());
  }
  if (!mesh_out.empty()) {
    auto format = g::export_format_for(mesh_out);
    if (!format) return fail(format.error());
    auto mesh = g::load_mesh(input, load);
    if (!mesh) return fail(mesh.error());
    auto ok = g::export_mesh(*mesh, mesh_out, *format);
    if (!ok) return fail(ok.error());
  }
  if (!report_path.empty()) {
    const std::string json = result->report.to_json() + "\n";
    if (report_path == "-") {
      std::fputs(json.c_str(), stdout);
    } else {
      std::ofstream out(report_path);
      out << json;
      if (!out) return fail({g::ErrorCode::kIoError, "cannot write " + report_path});
    }
  }
  return 0;
}
