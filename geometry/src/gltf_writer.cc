#include "gltf_writer.h"

#include <fmt/format.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "geometry/export.h"

namespace kvp::geometry::detail {

namespace {

std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (unsigned char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += static_cast<char>(c);
    } else if (c < 0x20) {
      out += fmt::format("\\u{:04x}", c);
    } else {
      out += static_cast<char>(c);
    }
  }
  return out + "\"";
}

void append_floats(std::vector<uint8_t>& bin, const Eigen::Vector3f& v) {
  const size_t at = bin.size();
  bin.resize(at + 12);
  std::memcpy(bin.data() + at, v.data(), 12);
}

constexpr Role kRoles[] = {Role::kStatic, Role::kMovable, Role::kRobot, Role::kSwept,
                           Role::kViewCone};

}  // namespace

Result<void> write_gltf(const std::vector<GltfObject>& objects, const std::string& path,
                        bool binary) {
  std::vector<uint8_t> bin;
  std::string meshes, accessors, views, nodes;
  int mesh_count = 0;
  std::vector<std::vector<int>> children(objects.size() + 1);  // node indices; [0]: root
  for (size_t i = 0; i < objects.size(); ++i) {
    children[objects[i].parent + 1].push_back(static_cast<int>(i) + 1);
  }
  for (size_t i = 0; i < objects.size(); ++i) {
    const GltfObject& o = objects[i];
    std::string node = fmt::format("{{\"name\":{}", quoted(o.name));
    if (o.X_PN.matrix() != Eigen::Matrix4d::Identity()) {
      const Eigen::Matrix4d& m = o.X_PN.matrix();
      std::string values;
      for (int c = 0; c < 4; ++c) {
        for (int r = 0; r < 4; ++r) {
          // Column-major, as glTF wants; the last row is exactly 0 0 0 1 for a rigid pose.
          const double v = r == 3 ? (c == 3 ? 1.0 : 0.0) : m(r, c);
          values += fmt::format("{}{:.17g}", values.empty() ? "" : ",", v);
        }
      }
      node += ",\"matrix\":[" + values + "]";
    }
    const size_t n = o.corners.size() - o.corners.size() % 3;
    if (n > 0) {
      Eigen::Vector3f lo = Eigen::Vector3f::Constant(INFINITY);
      Eigen::Vector3f hi = -lo;
      const size_t positions = bin.size();
      for (size_t k = 0; k < n; ++k) {
        const Eigen::Vector3f p = o.corners[k].cast<float>();
        lo = lo.cwiseMin(p);
        hi = hi.cwiseMax(p);
        append_floats(bin, p);
      }
      const size_t normals = bin.size();
      for (size_t k = 0; k < n; k += 3) {
        Eigen::Vector3d nrm =
            (o.corners[k + 1] - o.corners[k]).cross(o.corners[k + 2] - o.corners[k]);
        // A degenerate triangle keeps a unit normal: glTF requires NORMAL to be unit length.
        nrm = nrm.norm() > 0 ? nrm.normalized() : Eigen::Vector3d::UnitZ();
        for (int c = 0; c < 3; ++c) append_floats(bin, nrm.cast<float>());
      }
      const int view = mesh_count * 2;
      for (int a = 0; a < 2; ++a) {
        if (!views.empty()) views += ",";
        views +=
            fmt::format("{{\"buffer\":0,\"byteOffset\":{},\"byteLength\":{},\"target\":34962}}",
                        a == 0 ? positions : normals, n * 12);
        if (!accessors.empty()) accessors += ",";
        accessors +=
            fmt::format("{{\"bufferView\":{},\"componentType\":5126,\"count\":{},\"type\":\"VEC3\"",
                        view + a, n);
        if (a == 0) {
          accessors += fmt::format(",\"min\":[{:.9g},{:.9g},{:.9g}],\"max\":[{:.9g},{:.9g},{:.9g}]",
                                   lo.x(), lo.y(), lo.z(), hi.x(), hi.y(), hi.z());
        }
        accessors += "}";
      }
      if (!meshes.empty()) meshes += ",";
      meshes += fmt::format(
          "{{\"name\":{},\"primitives\":[{{\"attributes\":{{\"POSITION\":{},\"NORMAL\":{}}},"
          "\"mode\":4,\"material\":{}}}]}}",
          quoted(o.name), view, view + 1, static_cast<int>(o.role));
      node += fmt::format(",\"mesh\":{}", mesh_count++);
    }
    const auto& kids = children[i + 1];
    if (!kids.empty()) node += fmt::format(",\"children\":[{}]", fmt::join(kids, ","));
    nodes += "," + node + "}";
  }
  std::string root = "{\"name\":\"kvp\"";
  if (!children[0].empty()) root += fmt::format(",\"children\":[{}]", fmt::join(children[0], ","));
  root += "}";

  std::string materials;
  for (Role role : kRoles) {
    const auto c = role_colour(role);
    if (!materials.empty()) materials += ",";
    materials += fmt::format(
        "{{\"name\":{},\"pbrMetallicRoughness\":{{\"baseColorFactor\":[{},{},{},{}],"
        "\"metallicFactor\":0,\"roughnessFactor\":0.8}}",
        quoted(std::string(to_string(role))), c[0], c[1], c[2], c[3]);
    if (c[3] < 1.0f) materials += ",\"alphaMode\":\"BLEND\",\"doubleSided\":true";
    materials += "}";
  }

  while (bin.size() % 4 != 0) bin.push_back(0);
  namespace fs = std::filesystem;
  const fs::path out(path);
  std::string buffer = fmt::format("{{\"byteLength\":{}", bin.size());
  fs::path bin_path;
  if (!binary && !bin.empty()) {
    bin_path = fs::path(out).replace_extension(".bin");
    buffer += ",\"uri\":" + quoted(bin_path.filename().string());
  }
  buffer += "}";
  std::string json = fmt::format(
      "{{\"asset\":{{\"version\":\"2.0\",\"generator\":\"kvp geometry/export\"}},\"scene\":0,"
      "\"scenes\":[{{\"nodes\":[0]}}],\"nodes\":[{}{}],\"materials\":[{}]",
      root, nodes, materials);
  if (mesh_count > 0) {
    json += fmt::format(",\"meshes\":[{}],\"accessors\":[{}],\"bufferViews\":[{}],\"buffers\":[{}]",
                        meshes, accessors, views, buffer);
  }
  json += "}";

  std::ofstream file(out, std::ios::binary | std::ios::trunc);
  if (!file) return make_error(ErrorCode::kIoError, fmt::format("cannot write '{}'", path));
  if (binary) {
    while (json.size() % 4 != 0) json += ' ';
    const bool with_bin = mesh_count > 0;
    const uint32_t total =
        static_cast<uint32_t>(12 + 8 + json.size() + (with_bin ? 8 + bin.size() : 0));
    auto u32 = [&](uint32_t v) { file.write(reinterpret_cast<const char*>(&v), 4); };  // LE host
    u32(0x46546C67);                                                                   // "glTF"
    u32(2);
    u32(total);
    u32(static_cast<uint32_t>(json.size()));
    u32(0x4E4F534A);  // "JSON"
    file.write(json.data(), static_cast<std::streamsize>(json.size()));
    if (with_bin) {
      u32(static_cast<uint32_t>(bin.size()));
      u32(0x004E4942);  // "BIN\0"
      file.write(reinterpret_cast<const char*>(bin.data()),
                 static_cast<std::streamsize>(bin.size()));
    }
  } else {
    file << json;
    if (!bin_path.empty()) {
      std::ofstream b(bin_path, std::ios::binary | std::ios::trunc);
      if (!b)
        return make_error(ErrorCode::kIoError, fmt::format("cannot write '{}'", bin_path.string()));
      b.write(reinterpret_cast<const char*>(bin.data()), static_cast<std::streamsize>(bin.size()));
      if (!b)
        return make_error(ErrorCode::kIoError, fmt::format("cannot write '{}'", bin_path.string()));
    }
  }
  if (!file) return make_error(ErrorCode::kIoError, fmt::format("cannot write '{}'", path));
  return {};
}

}  // namespace kvp::geometry::detail
