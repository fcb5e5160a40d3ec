// kvp-scene: writes the scene a world-state source publishes as glTF/OBJ, for looking at.
//   kvp-scene --domain-id N [--source simulator] --output scene.glb [--timeout 10]

#include <chrono>
#include <cstdio>
#include <thread>

#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>

#include "geometry/export.h"
#include "idl/dds/typed.h"
#include "kvp/version.h"
#include "server/shell/world_scene.h"

int main(int argc, char** argv) {
  CLI::App app{"kvp-scene: export the scene of a world-state source"};
  app.set_version_flag("--version", "kvp-scene " KVP_VERSION);
  uint32_t domain_id = 0;
  std::string source = "simulator", output, dds_config;
  double timeout = 10;
  app.add_option("--domain-id", domain_id, "DDS domain id")->check(CLI::Range(0, 230));
  app.add_option("--dds-config", dds_config, "Cyclone DDS XML file (default: loopback)");
  app.add_option("--source", source, "world-state source id");
  app.add_option("-o,--output", output, "output file (.glb, .gltf, .obj)")->required();
  app.add_option("--timeout", timeout, "seconds to wait for a world state");
  CLI11_PARSE(app, argc, argv);

  auto format = kvp::geometry::export_format_for(output);
  if (!format) {
    spdlog::error("{}: {}", output, format.error().message);
    return 2;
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
        auto world = kvp::server::scene_from_world(s.data);
        for (const auto& why : world.skipped) spdlog::warn("skipped {}", why);
        if (auto ok = kvp::geometry::export_scene(world.scene, output, *format); !ok) {
          spdlog::error("{}: {}", output, ok.error().message);
          return 1;
        }
        std::printf("kvp-scene: %zu objects written to %s\n", world.scene.size(), output.c_str());
        return 0;
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  spdlog::error("no world state from source '{}' within {} s", source, timeout);
  return 1;
}
