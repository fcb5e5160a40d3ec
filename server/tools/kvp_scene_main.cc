// kvp-scene: writes the picture of the world a world-state source publishes, for looking at:
// tables under the supports it names, its objects, each robot with its real links at its
// reported base pose and joints (server/core/scene_picture.h). glTF 2.0 (.gltf + .bin, or .glb)
// or OBJ; world frame, metres, z up.
//   kvp-scene --domain-id N [--source simulator] --output scene.gltf [--timeout 10]
//             [--model URDF ...]   (default: the shipped models, katana_robotino and lwr_table)
//             [--plan PLAN.json]   (a kvp-plan-1 document: its steps' arm motions as swept volumes)

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <thread>

#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>

#include "geometry/export.h"
#include "idl/dds/typed.h"
#include "idl/schema/plan_json.h"
#include "kvp/version.h"
#include "server/core/scene_picture.h"
#include "server/shell/world_scene.h"

namespace {

namespace core = kvp::server::core;
namespace g = kvp::geometry;

// The shipped models: beside an installed binary (PREFIX/bin -> PREFIX/share/kvp/models), else
// in the source tree it was built from (as kvp-plan's default robot).
std::vector<std::string> default_models() {
  std::error_code ec;
  std::filesystem::path dir = KVP_MODELS_DIR;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const auto installed = exe.parent_path().parent_path() / "share" / "kvp" / "models";
    if (std::filesystem::exists(installed / "katana_robotino.urdf", ec)) dir = installed;
  }
  return {(dir / "katana_robotino.urdf").string(), (dir / "lwr_table.urdf").string()};
}

core::WorldPicture picture_of(const kvp::msg::WorldState& w, std::vector<std::string>& skipped) {
  core::WorldPicture out;
  for (const auto& o : w.objects) {
    auto set = kvp::server::object_set(o);
    if (!set) {
      skipped.push_back(set.error());
      continue;
    }
    bool held = false;
    for (const auto& kv : o.attributes) {
      held = held || (kv.key == kvp::msg::kHeldByAttribute && !kv.value.empty());
    }
    out.objects.push_back({o.id, std::move(*set), held});
  }
  for (const auto& l : w.locations) {
    out.locations.push_back(
        {l.name, Eigen::Vector3d(l.pose.position.x, l.pose.position.y, l.pose.position.z)});
  }
  for (const auto& r : w.robots) {
    out.robots.push_back({r.id,
                          {r.base_pose.x, r.base_pose.y, r.base_pose.theta},
                          r.joint_names,
                          r.joint_positions});
  }
  return out;
}

// The arm motions of a kvp-plan-1 document (kvp export/plan --format json, kvp-plan).
std::expected<std::vector<core::StepMotion>, std::string> plan_motions_from(
    const std::string& path) {
  std::ifstream in(path);
  if (!in) return std::unexpected(fmt::format("{}: cannot read", path));
  const auto json = nlohmann::json::parse(in, nullptr, false);
  if (json.is_discarded()) return std::unexpected(fmt::format("{}: not JSON", path));
  auto doc = kvp::schema::from_json(json);
  if (!doc) return std::unexpected(fmt::format("{}: {}", path, doc.error()));
  std::vector<core::StepMotion> out;
  for (const auto& n : doc->plan.nodes) {
    const auto& joints = n.motion.joints;
    if (n.kind != kvp::msg::NodeKind::kAction || joints.points.size() < 2) continue;
    core::StepMotion sm;
    // A plan from files has revision 0 on the wire; its steps are shown as r1 (kvp-plan).
    sm.revision = std::max<uint32_t>(doc->plan.revision, 1);
    sm.step = n.step_id;
    sm.robot_id = n.robot_id;
    sm.motion.joint_names = joints.joint_names;
    for (const auto& p : joints.points) sm.motion.arm.push_back({p.time_from_start, p.positions});
    if (!n.motion.base.empty()) {
      const auto& b = n.motion.base.back().pose;
      sm.motion.base_goal = {b.x, b.y, b.theta};
      sm.has_base = true;
    }
    out.push_back(std::move(sm));
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"kvp-scene: export the picture of a world-state source"};
  app.set_version_flag("--version", "kvp-scene " KVP_VERSION);
  uint32_t domain_id = 0;
  std::string source = "simulator", output, dds_config;
  std::vector<std::string> model_paths;
  double timeout = 10;
  app.add_option("--domain-id", domain_id, "DDS domain id")->check(CLI::Range(0, 230));
  app.add_option("--dds-config", dds_config, "Cyclone DDS XML file (default: loopback)");
  app.add_option("--source", source, "world-state source id");
  app.add_option("-o,--output", output, "output file (.gltf, .glb, .obj)")->required();
  app.add_option("--timeout", timeout, "seconds to wait for a world state");
  app.add_option("--model", model_paths,
                 "robot model URDF (repeatable; default: the shipped models)");
  std::string plan_path;
  app.add_option("--plan", plan_path,
                 "kvp-plan-1 JSON (kvp export --format json, kvp-plan --format json): draw its "
                 "steps' arm motions as swept volumes");
  CLI11_PARSE(app, argc, argv);

  auto format = g::export_format_for(output);
  if (!format) {
    spdlog::error("{}: {}", output, format.error().message);
    return 2;
  }
  if (model_paths.empty()) model_paths = default_models();
  auto models = core::ModelSet::load(model_paths);
  if (!models) {
    spdlog::error("{}", models.error());
    return 2;
  }
  std::vector<core::StepMotion> plan_motions;
  if (!plan_path.empty()) {
    auto m = plan_motions_from(plan_path);
    if (!m) {
      spdlog::error("{}", m.error());
      return 2;
    }
    plan_motions = std::move(*m);
  }
  auto participant =
      kvp::dds::Participant::create({domain_id, dds_config.empty() ? "" : "file://" + dds_config});
  if (!participant) {
    spdlog::error("{}", participant.error().message);
    return 2;
  }
  auto reader = kvp::dds::Reader<kvp::msg::WorldState>::create(*participant);
  if (!reader) {
    spdlog::error("{}", reader.error().message);
    return 2;
  }
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout);
  while (std::chrono::steady_clock::now() < end) {
    auto samples = reader->take();
    if (samples) {
      for (const auto& s : *samples) {
        if (!s.info.valid_data || s.data.source_id != source) continue;
        std::vector<std::string> skipped;
        const core::WorldPicture world = picture_of(s.data, skipped);
        core::PictureNodes picture = core::picture_nodes(world, *models);
        core::append_plan_sweeps(picture, plan_motions);
        skipped.insert(skipped.end(), picture.skipped.begin(), picture.skipped.end());
        for (const auto& why : skipped) spdlog::warn("skipped {}", why);
        if (auto ok = g::export_nodes(picture.nodes, output, *format); !ok) {
          spdlog::error("{}: {}", output, ok.error().message);
          return 1;
        }
        const size_t swept = static_cast<size_t>(
            std::count_if(picture.nodes.begin(), picture.nodes.end(),
                          [](const auto& n) { return n.role == g::Role::kSwept; }));
        std::printf(
            "kvp-scene: %zu objects, %zu tables, %zu robots, %zu swept volumes written to %s\n",
            world.objects.size(), picture.tables.size(), picture.robots.size(), swept,
            output.c_str());
        return 0;
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  spdlog::error("no world state from source '{}' within {} s", source, timeout);
  return 1;
}
