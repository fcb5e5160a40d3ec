#pragma once
// A glTF 2.0 file read back for tests (header-only; nlohmann-json + Eigen): .gltf with its
// buffers beside it, or .glb. Checks what a viewer relies on while reading (asset version 2.0,
// no extension used or required, node indices in range and a tree, accessors inside their
// buffer views, POSITION min/max equal to the data) and throws std::runtime_error naming the
// first violation. Then gives each node's name, parent, world matrix and world-frame vertices.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace kvp::test {

struct GltfNode {
  std::string name;
  int parent = -1;  // node index, -1 for a scene root
  Eigen::Matrix4d world = Eigen::Matrix4d::Identity();
  int mesh = -1;
  int material = -1;                      // of the first primitive
  std::vector<Eigen::Vector3d> vertices;  // world frame
  Eigen::AlignedBox3d bounds;             // of `vertices`
};

struct GltfDoc {
  nlohmann::json json;
  std::vector<GltfNode> nodes;
  std::vector<std::string> material_names;

  // Index of the first node named `name`, -1 if none.
  int find(const std::string& name) const {
    for (size_t i = 0; i < nodes.size(); ++i) {
      if (nodes[i].name == name) return static_cast<int>(i);
    }
    return -1;
  }

  static GltfDoc read(const std::string& path) {
    namespace fs = std::filesystem;
    auto bytes = [](const fs::path& p) {
      std::ifstream in(p, std::ios::binary);
      if (!in) throw std::runtime_error("cannot read " + p.string());
      return std::vector<uint8_t>(std::istreambuf_iterator<char>(in), {});
    };
    const std::vector<uint8_t> file = bytes(path);
    GltfDoc doc;
    std::vector<uint8_t> glb_bin;
    if (file.size() >= 12 && std::memcmp(file.data(), "glTF", 4) == 0) {
      auto u32 = [&](size_t at) {
        if (at + 4 > file.size()) throw std::runtime_error("glb: truncated");
        uint32_t v;
        std::memcpy(&v, file.data() + at, 4);
        return v;
      };
      if (u32(4) != 2) throw std::runtime_error("glb: version is not 2");
      if (u32(8) != file.size()) throw std::runtime_error("glb: length field != file size");
      const uint32_t json_len = u32(12);
      if (u32(16) != 0x4E4F534A) throw std::runtime_error("glb: first chunk is not JSON");
      if (json_len % 4 != 0) throw std::runtime_error("glb: JSON chunk not 4-byte aligned");
      doc.json = nlohmann::json::parse(file.begin() + 20, file.begin() + 20 + json_len);
      const size_t bin_at = 20 + json_len;
      if (bin_at < file.size()) {
        const uint32_t bin_len = u32(bin_at);
        if (u32(bin_at + 4) != 0x004E4942) throw std::runtime_error("glb: second chunk is not BIN");
        if (bin_at + 8 + bin_len != file.size()) throw std::runtime_error("glb: BIN chunk length");
        glb_bin.assign(file.begin() + bin_at + 8, file.end());
      }
    } else {
      doc.json = nlohmann::json::parse(file.begin(), file.end());
    }
    const auto& j = doc.json;
    if (j.at("asset").at("version") != "2.0") throw std::runtime_error("asset.version != 2.0");
    if (j.contains("extensionsUsed") || j.contains("extensionsRequired")) {
      throw std::runtime_error("the file uses extensions: " +
                               j.value("extensionsUsed", nlohmann::json::array()).dump());
    }
    std::vector<std::vector<uint8_t>> buffers;
    for (const auto& b : j.value("buffers", nlohmann::json::array())) {
      std::vector<uint8_t> data;
      if (b.contains("uri")) {
        data = bytes(fs::path(path).parent_path() / b.at("uri").get<std::string>());
      } else {
        data = glb_bin;
      }
      if (data.size() < b.at("byteLength").get<size_t>()) {
        throw std::runtime_error("buffer shorter than its byteLength");
      }
      buffers.push_back(std::move(data));
    }
    for (const auto& m : j.value("materials", nlohmann::json::array())) {
      doc.material_names.push_back(m.value("name", ""));
    }
    // Reads a VEC3 float accessor.
    auto vec3 = [&](int index) {
      const auto& a = j.at("accessors").at(index);
      if (a.at("componentType") != 5126 || a.at("type") != "VEC3") {
        throw std::runtime_error("accessor is not float VEC3");
      }
      const auto& v = j.at("bufferViews").at(a.at("bufferView").get<int>());
      const size_t count = a.at("count"),
                   offset = v.value("byteOffset", 0) + a.value("byteOffset", 0);
      const auto& buffer = buffers.at(v.at("buffer").get<int>());
      if (offset + count * 12 > v.value("byteOffset", 0) + v.at("byteLength").get<size_t>() ||
          offset + count * 12 > buffer.size()) {
        throw std::runtime_error("accessor outside its buffer view");
      }
      std::vector<Eigen::Vector3d> out(count);
      for (size_t k = 0; k < count; ++k) {
        float f[3];
        std::memcpy(f, buffer.data() + offset + 12 * k, 12);
        out[k] = Eigen::Vector3d(f[0], f[1], f[2]);
      }
      return out;
    };
    const auto& nodes = j.at("nodes");
    doc.nodes.resize(nodes.size());
    for (size_t i = 0; i < nodes.size(); ++i) {
      doc.nodes[i].name = nodes[i].value("name", "");
      for (const auto& c : nodes[i].value("children", nlohmann::json::array())) {
        const int k = c.get<int>();
        if (k < 0 || k >= static_cast<int>(nodes.size())) throw std::runtime_error("bad child");
        if (doc.nodes[k].parent != -1) throw std::runtime_error("node with two parents");
        doc.nodes[k].parent = static_cast<int>(i);
      }
    }
    // Parents first: walk from the scene roots.
    std::vector<int> stack;
    for (const auto& r : j.at("scenes").at(j.value("scene", 0)).at("nodes")) stack.push_back(r);
    std::vector<char> seen(nodes.size(), 0);
    while (!stack.empty()) {
      const int i = stack.back();
      stack.pop_back();
      if (seen[i]) throw std::runtime_error("node graph is not a tree");
      seen[i] = 1;
      const auto& n = nodes[i];
      Eigen::Matrix4d local = Eigen::Matrix4d::Identity();
      if (n.contains("matrix")) {
        for (int k = 0; k < 16; ++k) local(k % 4, k / 4) = n["matrix"][k].get<double>();
      }
      GltfNode& out = doc.nodes[i];
      out.world =
          (out.parent >= 0 ? doc.nodes[out.parent].world : Eigen::Matrix4d::Identity()) * local;
      if (n.contains("mesh")) {
        out.mesh = n["mesh"];
        for (const auto& p : j.at("meshes").at(out.mesh).at("primitives")) {
          out.material = p.value("material", -1);
          const int acc = p.at("attributes").at("POSITION");
          const auto local_v = vec3(acc);
          Eigen::AlignedBox3d box;
          for (const auto& v : local_v) box.extend(v);
          const auto& a = j.at("accessors").at(acc);
          for (int c = 0; c < 3; ++c) {
            // min/max are float32 values written out; the data are the same floats.
            if (std::abs(a.at("min")[c].get<double>() - box.min()[c]) > 1e-6 ||
                std::abs(a.at("max")[c].get<double>() - box.max()[c]) > 1e-6) {
              throw std::runtime_error("POSITION min/max differ from the data of " + out.name);
            }
          }
          for (const auto& v : local_v) {
            const Eigen::Vector3d w = (out.world * v.homogeneous()).head<3>();
            out.vertices.push_back(w);
            out.bounds.extend(w);
          }
        }
      }
      for (const auto& c : n.value("children", nlohmann::json::array())) stack.push_back(c);
    }
    return doc;
  }
};

}  // namespace kvp::test
