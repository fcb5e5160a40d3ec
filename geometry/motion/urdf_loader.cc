#include "geometry/motion/urdf_loader.h"

#include <console_bridge/console.h>
#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <urdf_parser/urdf_parser.h>
#include <algorithm>
#include <fstream>
#include <mutex>
#include <sstream>

#include "geometry/util/strict_yaml.h"

namespace kvp::geometry {
namespace {

// Collects urdfdom's error messages, which it sends to console_bridge instead of returning.
class CapturingHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR) {
      if (!errors_.empty()) errors_ += "; ";
      errors_ += text;
    }
  }
  const std::string& errors() const { return errors_; }

 private:
  std::string errors_;
};

Pose to_pose(const urdf::Pose& p) {
  Pose pose = Pose::Identity();
  pose.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  pose.linear() = Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z)
                      .normalized()
                      .toRotationMatrix();
  return pose;
}

Result<std::string> read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    return make_error(ErrorCode::kIoError, fmt::format("cannot read '{}'", path.string()));
  }
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

Result<std::filesystem::path> resolve_mesh(const std::string& filename,
                                           const std::filesystem::path& base_dir,
                                           const std::string& link) {
  std::string path = filename;
  if (path.starts_with("package://")) {
    return make_error(ErrorCode::kInvalidArgument,
                      fmt::format("link '{}': mesh '{}' uses a package:// URI; give a path "
                                  "relative to the URDF",
                                  link, filename));
  }
  if (path.starts_with("file://")) path = path.substr(7);
  std::filesystem::path resolved(path);
  if (resolved.is_relative()) resolved = base_dir / resolved;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(resolved, ec)) {
    return make_error(ErrorCode::kNotFound,
                      fmt::format("link '{}': mesh file '{}' not found (resolved to '{}')", link,
                                  filename, resolved.string()));
  }
  return std::filesystem::weakly_canonical(resolved, ec);
}

Result<CollisionShape> to_shape(const urdf::Collision& collision, int index,
                                const std::string& link, const std::filesystem::path& base_dir) {
  CollisionShape shape;
  shape.name = collision.name.empty() ? fmt::format("{}/{}", link, index) : collision.name;
  shape.X_LS = to_pose(collision.origin);
  if (!collision.geometry) {
    return make_error(ErrorCode::kInvalidArgument,
                      fmt::format("link '{}': collision '{}' has no geometry", link, shape.name));
  }
  switch (collision.geometry->type) {
    case urdf::Geometry::BOX: {
      const auto& box = static_cast<const urdf::Box&>(*collision.geometry);
      shape.kind = CollisionShape::Kind::kBox;
      shape.size = Eigen::Vector3d(box.dim.x, box.dim.y, box.dim.z);
      break;
    }
    case urdf::Geometry::CYLINDER: {
      const auto& cyl = static_cast<const urdf::Cylinder&>(*collision.geometry);
      shape.kind = CollisionShape::Kind::kCylinder;
      shape.size = Eigen::Vector3d(cyl.radius, cyl.radius, cyl.length);
      break;
    }
    case urdf::Geometry::SPHERE: {
      const auto& sphere = static_cast<const urdf::Sphere&>(*collision.geometry);
      shape.kind = CollisionShape::Kind::kSphere;
      shape.size = Eigen::Vector3d::Constant(sphere.radius);
      break;
    }
    case urdf::Geometry::MESH: {
      const auto& mesh = static_cast<const urdf::Mesh&>(*collision.geometry);
      shape.kind = CollisionShape::Kind::kMesh;
      shape.size = Eigen::Vector3d(mesh.scale.x, mesh.scale.y, mesh.scale.z);
      auto path = resolve_mesh(mesh.filename, base_dir, link);
      if (!path) return std::unexpected(path.error());
      shape.mesh_path = *path;
      break;
    }
  }
  return shape;
}

JointType to_joint_type(int type) {
  switch (type) {
    case urdf::Joint::REVOLUTE:
      return JointType::kRevolute;
    case urdf::Joint::CONTINUOUS:
      return JointType::kContinuous;
    case urdf::Joint::PRISMATIC:
      return JointType::kPrismatic;
    default:
      return JointType::kFixed;
  }
}

// The keys each section of a sidecar allows; a new key is one line here plus its reading
// below, any other key is an error with its line, column and the allowed list.
constexpr std::string_view kSidecarKeys[] = {"joint_limits", "chains", "mobile_base",
                                             "disable_collisions"};
constexpr std::string_view kJointLimitKeys[] = {"max_acceleration", "max_velocity"};
constexpr std::string_view kChainKeys[] = {"base", "tip"};

// Throws util::YamlError on a structural error; returns the semantic ones.
Result<void> read_sidecar(const YAML::Node& root, RobotModelData& data) {
  using util::value;
  if (root.IsNull()) return {};
  util::check_keys(root, kSidecarKeys, "the top level");
  if (const YAML::Node limits = root["joint_limits"]) {
    if (!limits.IsMap()) util::fail(limits, "joint_limits: expected a map of joints");
    for (const auto& entry : limits) {
      const auto name = value<std::string>(entry.first, "joint_limits");
      auto it = std::find_if(data.joints.begin(), data.joints.end(),
                             [&](const Joint& j) { return j.name == name; });
      if (it == data.joints.end()) {
        return make_error(ErrorCode::kNotFound,
                          fmt::format("{}: joint_limits: joint '{}' not in robot '{}'",
                                      util::position(entry.first), name, data.name));
      }
      util::check_keys(entry.second, kJointLimitKeys, "joint_limits." + name);
      if (const YAML::Node acc = entry.second["max_acceleration"]) {
        it->limits.max_acceleration = value<double>(acc, "max_acceleration");
        it->limits.has_acceleration = true;
      }
      if (const YAML::Node vel = entry.second["max_velocity"]) {
        it->limits.max_velocity = value<double>(vel, "max_velocity");
      }
    }
  }
  if (const YAML::Node chains = root["chains"]) {
    if (!chains.IsMap()) util::fail(chains, "chains: expected a map of chains");
    for (const auto& entry : chains) {
      const auto name = value<std::string>(entry.first, "chains");
      util::check_keys(entry.second, kChainKeys, "chains." + name);
      data.chains.push_back(ChainSpec{name, util::required<std::string>(entry.second, "base", name),
                                      util::required<std::string>(entry.second, "tip", name)});
    }
  }
  if (const YAML::Node base = root["mobile_base"]) {
    data.mobile_base_link = value<std::string>(base, "mobile_base");
  }
  if (const YAML::Node pairs = root["disable_collisions"]) {
    if (!pairs.IsSequence()) util::fail(pairs, "disable_collisions: expected a list of pairs");
    for (const auto& pair : pairs) {
      if (!pair.IsSequence() || pair.size() != 2) {
        util::fail(pair, "disable_collisions entries are pairs of link names");
      }
      data.disabled_collisions.emplace_back(value<std::string>(pair[0], "disable_collisions"),
                                            value<std::string>(pair[1], "disable_collisions"));
    }
  }
  return {};
}

Result<void> apply_sidecar(std::string_view text, std::string_view origin, RobotModelData& data) {
  try {
    auto read = read_sidecar(YAML::Load(std::string(text)), data);
    if (!read) {
      return make_error(read.error().code, fmt::format("{}:{}", origin, read.error().message));
    }
  } catch (const util::YamlError& e) {
    return make_error(ErrorCode::kInvalidArgument, util::located(origin, e));
  } catch (const YAML::Exception& e) {
    return make_error(ErrorCode::kInvalidArgument, util::located(origin, e));
  }
  return {};
}

}  // namespace

Result<RobotModel> parse_robot_model(std::string_view urdf_xml,
                                     const std::filesystem::path& base_dir,
                                     std::string_view sidecar_yaml,
                                     std::string_view sidecar_origin) {
  urdf::ModelInterfaceSharedPtr urdf_model;
  std::string parse_errors;
  {
    static std::mutex console_mutex;
    std::lock_guard lock(console_mutex);
    CapturingHandler handler;
    console_bridge::useOutputHandler(&handler);
    urdf_model = urdf::parseURDF(std::string(urdf_xml));
    console_bridge::restorePreviousOutputHandler();
    parse_errors = handler.errors();
  }
  if (!urdf_model) {
    return make_error(ErrorCode::kInvalidArgument,
                      fmt::format("URDF parse failed: {}",
                                  parse_errors.empty() ? "malformed document" : parse_errors));
  }

  RobotModelData data;
  data.name = urdf_model->getName();
  std::vector<urdf::LinkSharedPtr> links;
  urdf_model->getLinks(links);
  std::map<std::string, int> link_index;
  for (const auto& link : links) {
    Link out;
    out.name = link->name;
    for (size_t i = 0; i < link->collision_array.size(); ++i) {
      auto shape = to_shape(*link->collision_array[i], static_cast<int>(i), link->name, base_dir);
      if (!shape) return std::unexpected(shape.error());
      out.collision.push_back(std::move(*shape));
    }
    if (link->collision_array.empty() && link->collision) {
      auto shape = to_shape(*link->collision, 0, link->name, base_dir);
      if (!shape) return std::unexpected(shape.error());
      out.collision.push_back(std::move(*shape));
    }
    link_index[out.name] = static_cast<int>(data.links.size());
    data.links.push_back(std::move(out));
  }
  // urdfdom keeps joints in a map by name; walking the tree from the root gives a stable,
  // parent-first joint order for the configuration vector.
  std::vector<urdf::LinkConstSharedPtr> stack{urdf_model->getRoot()};
  while (!stack.empty()) {
    const auto link = stack.back();
    stack.pop_back();
    for (auto it = link->child_joints.rbegin(); it != link->child_joints.rend(); ++it) {
      const urdf::Joint& uj = **it;
      Joint joint;
      joint.name = uj.name;
      joint.type = to_joint_type(uj.type);
      if (uj.type == urdf::Joint::FLOATING || uj.type == urdf::Joint::PLANAR) {
        return make_error(ErrorCode::kInvalidArgument,
                          fmt::format("joint '{}': floating and planar joints are not supported; "
                                      "give a mobile base as X_WB instead",
                                      uj.name));
      }
      const auto parent = link_index.find(uj.parent_link_name);
      const auto child = link_index.find(uj.child_link_name);
      if (parent == link_index.end() || child == link_index.end()) {
        return make_error(
            ErrorCode::kNotFound,
            fmt::format("joint '{}': link '{}' not found", uj.name,
                        parent == link_index.end() ? uj.parent_link_name : uj.child_link_name));
      }
      joint.parent_link = parent->second;
      joint.child_link = child->second;
      joint.X_PJ = to_pose(uj.parent_to_joint_origin_transform);
      const Eigen::Vector3d axis(uj.axis.x, uj.axis.y, uj.axis.z);
      if (joint.type != JointType::kFixed) {
        if (!(axis.norm() > 1e-9)) {
          return make_error(ErrorCode::kInvalidArgument,
                            fmt::format("joint '{}': zero axis", uj.name));
        }
        joint.axis = axis.normalized();
      }
      if (uj.limits) {
        joint.limits.lower = uj.limits->lower;
        joint.limits.upper = uj.limits->upper;
        joint.limits.max_velocity = uj.limits->velocity;
      } else if (joint.type != JointType::kFixed) {
        return make_error(ErrorCode::kInvalidArgument,
                          fmt::format("joint '{}': no <limit> element", uj.name));
      }
      data.joints.push_back(std::move(joint));
      for (const auto& l : link->child_links) {
        if (l->name == uj.child_link_name) stack.push_back(l);
      }
    }
  }
  if (!sidecar_yaml.empty()) {
    if (auto ok = apply_sidecar(sidecar_yaml, sidecar_origin, data); !ok) {
      return std::unexpected(ok.error());
    }
  }
  return RobotModel::create(std::move(data));
}

Result<RobotModel> load_robot_model(const std::filesystem::path& urdf_path) {
  auto xml = read_file(urdf_path);
  if (!xml) return std::unexpected(xml.error());
  std::filesystem::path sidecar_path = urdf_path;
  sidecar_path.replace_extension(".kvp.yaml");
  std::string sidecar;
  std::error_code ec;
  if (std::filesystem::exists(sidecar_path, ec)) {
    auto text = read_file(sidecar_path);
    if (!text) return std::unexpected(text.error());
    sidecar = std::move(*text);
  }
  return parse_robot_model(*xml, urdf_path.parent_path(), sidecar, sidecar_path.string());
}

}  // namespace kvp::geometry
