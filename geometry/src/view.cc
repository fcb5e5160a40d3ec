#include "geometry/view.h"

#include <fmt/format.h>

#include <cmath>
#include <numbers>
#include <set>

#include "geometry/queries.h"
#include "geometry/shapes.h"

namespace kvp::geometry {
namespace {

Result<void> check_camera(const CameraModel& c) {
  if (!std::isfinite(c.fov_y) || !std::isfinite(c.aspect) || !std::isfinite(c.near_distance) ||
      !std::isfinite(c.far_distance)) {
    return make_error(ErrorCode::kNonFinite, "camera model has NaN or infinite parameters");
  }
  if (!(c.fov_y > 0 && c.fov_y < std::numbers::pi) || !(c.aspect > 0) || !(c.near_distance > 0) ||
      !(c.far_distance > c.near_distance)) {
    return make_error(ErrorCode::kInvalidArgument,
                      fmt::format("camera needs 0 < fov_y < pi, aspect > 0, 0 < near < far; got "
                                  "fov_y {}, aspect {}, near {}, far {}",
                                  c.fov_y, c.aspect, c.near_distance, c.far_distance));
  }
  return {};
}

}  // namespace

Result<ConvexPolyhedron> make_frustum(const CameraModel& c) {
  auto ok = check_camera(c);
  if (!ok) return std::unexpected(ok.error());
  const double t = std::tan(c.fov_y / 2);
  std::vector<Eigen::Vector3d> pts;
  for (double z : {c.near_distance, c.far_distance}) {
    const double h = z * t, w = z * t * c.aspect;
    pts.emplace_back(-w, -h, z);
    pts.emplace_back(w, -h, z);
    pts.emplace_back(w, h, z);
    pts.emplace_back(-w, h, z);
  }
  return ConvexPolyhedron::from_points(pts);
}

Result<ConvexSet> make_view_cone(const CameraModel& camera, const Pose& camera_pose) {
  auto f = make_frustum(camera);
  if (!f) return std::unexpected(f.error());
  return ConvexSet::create({*f}, camera_pose);
}

namespace {

Result<VisibilityResult> visibility_impl(const Scene& scene, const ConvexSet& target,
                                         const Exclusions& exclude, const CameraModel& camera,
                                         const Pose& camera_pose, const VisibilityOptions& opt) {
  auto frustum = make_frustum(camera);
  if (!frustum) return std::unexpected(frustum.error());
  auto pose_ok = validate_pose(camera_pose);
  if (!pose_ok) return std::unexpected(pose_ok.error());
  if (!(opt.ray_radius > 0) || !(opt.surface_margin >= 0) ||
      !(opt.min_visible_fraction >= 0 && opt.min_visible_fraction <= 1)) {
    return make_error(ErrorCode::kInvalidArgument,
                      "visibility needs ray_radius > 0, surface_margin >= 0 and a fraction in "
                      "[0, 1]");
  }
  VisibilityResult r;
  r.inside_cone = inside(target, *frustum, camera_pose);
  // Sample points: vertices and face centroids, each moved surface_margin toward its piece's
  // centroid (so that a support the target rests on does not graze the line of sight), world.
  std::vector<Eigen::Vector3d> samples;
  for (const auto& piece : target.pieces()) {
    const Eigen::Vector3d centre = piece.centroid();
    auto add = [&](const Eigen::Vector3d& p) {
      const Eigen::Vector3d in = centre - p;
      const double step = std::min(opt.surface_margin, 0.5 * in.norm());
      samples.push_back(target.pose() *
                        (in.norm() > 0 ? Eigen::Vector3d(p + in.normalized() * step) : p));
    };
    for (const auto& v : piece.vertices()) add(v);
    for (const auto& f : piece.faces()) {
      Eigen::Vector3d c = Eigen::Vector3d::Zero();
      for (int i : f) c += piece.vertices()[i];
      add(c / static_cast<double>(f.size()));
    }
  }
  const Eigen::Vector3d eye = camera_pose.translation();
  std::set<std::string> occluders;
  for (const auto& s : samples) {
    const Eigen::Vector3d d = s - eye;
    const double len = d.norm() - opt.surface_margin;
    ++r.samples;
    if (len <= 2 * opt.ray_radius) {  // the sample touches the camera: nothing in between
      ++r.visible_samples;
      continue;
    }
    auto prism = make_box({opt.ray_radius, opt.ray_radius, len / 2});
    if (!prism) return std::unexpected(prism.error());
    Pose p = Pose::Identity();
    p.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), d).toRotationMatrix();
    p.translation() = eye + d.normalized() * (len / 2);
    const auto hit = scene.colliding(*ConvexSet::create({*prism}, p), exclude);
    if (hit.empty()) {
      ++r.visible_samples;
    } else {
      occluders.insert(hit.begin(), hit.end());
    }
  }
  r.occluders.assign(occluders.begin(), occluders.end());
  r.visible_fraction =
      r.samples ? static_cast<double>(r.visible_samples) / static_cast<double>(r.samples) : 0.0;
  r.visible =
      r.inside_cone && r.samples > 0 && r.visible_fraction >= opt.min_visible_fraction - 1e-12;
  return r;
}

}  // namespace

Result<VisibilityResult> visibility(const Scene& scene, std::string_view target,
                                    const CameraModel& camera, const Pose& camera_pose,
                                    const VisibilityOptions& options) {
  const ConvexSet* set = scene.find(target);
  if (!set) {
    return make_error(ErrorCode::kNotFound, fmt::format("no scene object named '{}'", target));
  }
  Exclusions ex = options.exclude;
  ex.emplace_back(target);
  return visibility_impl(scene, *set, ex, camera, camera_pose, options);
}

Result<VisibilityResult> visibility(const Scene& scene, const ConvexSet& target,
                                    const CameraModel& camera, const Pose& camera_pose,
                                    const VisibilityOptions& options) {
  return visibility_impl(scene, target, options.exclude, camera, camera_pose, options);
}

}  // namespace kvp::geometry
