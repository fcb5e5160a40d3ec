#include "geometry/swept.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

namespace kvp::geometry {
namespace {

struct Sample {
  Eigen::VectorXd q;
  std::vector<Pose> poses;
  std::vector<JointAxis> axes;
};

class Evaluator {
 public:
  Evaluator(const std::vector<ConvexSet>& links, const SweepKinematics& kin)
      : links_(links), kin_(kin) {}

  Result<Sample> operator()(const Eigen::VectorXd& q) {
    ++count;
    Sample s;
    s.q = q;
    s.poses = kin_.link_poses(q);
    if (s.poses.size() != links_.size()) {
      return make_error(ErrorCode::kInvalidArgument,
                        fmt::format("forward kinematics returned {} poses for {} links",
                                    s.poses.size(), links_.size()));
    }
    for (const auto& p : s.poses) {
      auto ok = validate_pose(p);
      if (!ok) return make_error(ok.error().code, "forward kinematics: " + ok.error().message);
    }
    if (kin_.joint_axes) {
      s.axes = kin_.joint_axes(q);
      if (s.axes.size() != static_cast<std::size_t>(q.size())) {
        return make_error(
            ErrorCode::kInvalidArgument,
            fmt::format("joint_axes returned {} axes for {} joints", s.axes.size(), q.size()));
      }
    }
    return s;
  }
  std::size_t count = 0;

 private:
  const std::vector<ConvexSet>& links_;
  const SweepKinematics& kin_;
};

std::vector<Eigen::Vector3d> link_vertices(const ConvexSet& link, const Pose& link_pose) {
  std::vector<Eigen::Vector3d> out;
  const Pose p = link_pose * link.pose();
  for (const auto& piece : link.pieces()) {
    for (const auto& v : piece.vertices()) out.push_back(p * v);
  }
  return out;
}

double midpoint_deviation(const std::vector<Eigen::Vector3d>& a,
                          const std::vector<Eigen::Vector3d>& m,
                          const std::vector<Eigen::Vector3d>& b) {
  double e = 0;
  for (std::size_t i = 0; i < a.size(); ++i) e = std::max(e, (m[i] - 0.5 * (a[i] + b[i])).norm());
  return e;
}

double analytic_bound(const std::vector<int>& joints, const Eigen::VectorXd& dq,
                      const std::array<const Sample*, 3>& samples,
                      const std::array<const std::vector<Eigen::Vector3d>*, 3>& verts) {
  const std::size_t n = joints.size();
  std::vector<double> w(n, 0.0), s(n, 0.0), big_r(n, 0.0), rho(n, 0.0);
  for (std::size_t k = 0; k < n; ++k) {
    const int j = joints[k];
    const bool revolute = samples[0]->axes[j].revolute;
    (revolute ? w[k] : s[k]) = std::abs(dq[j]);
    for (int c = 0; c < 3; ++c) {
      const JointAxis& ax = samples[c]->axes[j];
      const Eigen::Vector3d d = ax.direction.normalized();
      Eigen::Vector3d centre = Eigen::Vector3d::Zero();
      for (const auto& x : *verts[c]) centre += x;
      centre /= static_cast<double>(std::max<std::size_t>(1, verts[c]->size()));
      const Eigen::Vector3d p = ax.point + d * d.dot(centre - ax.point);
      for (const auto& x : *verts[c]) {
        const Eigen::Vector3d r = x - p;
        big_r[k] = std::max(big_r[k], r.norm());
        rho[k] = std::max(rho[k], (r - d * d.dot(r)).norm());
      }
    }
  }
  // Suffix sums: sum_{j>=k} w_j rho_j and sum_{j>k} s_j.
  std::vector<double> wrho(n + 1, 0.0), s_after(n + 1, 0.0);
  for (std::size_t k = n; k-- > 0;) {
    wrho[k] = wrho[k + 1] + w[k] * rho[k];
    s_after[k] = s_after[k + 1] + (k + 1 < n ? s[k + 1] : 0.0);
  }
  double acc = 0, w_before = 0;
  for (std::size_t k = 0; k < n; ++k) {
    if (w[k] > 0) acc += w[k] * (2 * w_before * big_r[k] + wrho[k] + s_after[k]);
    if (s[k] > 0) acc += s[k] * w_before;
    w_before += w[k];
  }
  return acc / 8.0;
}

class Sweeper {
 public:
  Sweeper(const std::vector<ConvexSet>& links, const SweepKinematics& kin, const SweepOptions& opt,
          SweptVolume& out)
      : links_(links), kin_(kin), opt_(opt), out_(out), eval_(links, kin) {}

  Result<void> segment(const Eigen::VectorXd& qa, const Eigen::VectorXd& qb) {
    cache_.clear();
    qa_ = qa;
    qb_ = qb;
    for (std::size_t i = 0; i < links_.size(); ++i) {
      auto ok = refine(i, 0.0, 1.0, 0);
      if (!ok) return ok;
    }
    out_.configurations = eval_.count;
    return {};
  }

  Result<void> single(const Eigen::VectorXd& q) {
    auto s = eval_(q);
    if (!s) return std::unexpected(s.error());
    for (std::size_t i = 0; i < links_.size(); ++i) {
      auto ok = emit(i, *s, *s, 0.0);
      if (!ok) return ok;
    }
    out_.configurations = eval_.count;
    return {};
  }

 private:
  Result<const Sample*> at(double t) {
    auto it = cache_.find(t);
    if (it != cache_.end()) return &it->second;
    auto s = eval_(qa_ + t * (qb_ - qa_));
    if (!s) return std::unexpected(s.error());
    return &cache_.emplace(t, std::move(*s)).first->second;
  }

  Result<void> refine(std::size_t link, double ta, double tb, std::size_t depth) {
    auto a = at(ta);
    if (!a) return std::unexpected(a.error());
    auto b = at(tb);
    if (!b) return std::unexpected(b.error());
    const double tm = 0.5 * (ta + tb);
    auto m = at(tm);
    if (!m) return std::unexpected(m.error());
    const auto va = link_vertices(links_[link], (*a)->poses[link]);
    const auto vm = link_vertices(links_[link], (*m)->poses[link]);
    const auto vb = link_vertices(links_[link], (*b)->poses[link]);
    double e = midpoint_deviation(va, vm, vb);
    if (out_.analytic_bound) {
      const Eigen::VectorXd dq = (tb - ta) * (qb_ - qa_);
      e = std::max(e, analytic_bound(kin_.link_joints[link], dq, {*a, *m, *b}, {&va, &vm, &vb}));
    }
    if (e > opt_.tolerance && depth < opt_.max_depth) {
      auto ok = refine(link, ta, tm, depth + 1);
      if (!ok) return ok;
      return refine(link, tm, tb, depth + 1);
    }
    return emit(link, **a, **b, e);
  }

  Result<void> emit(std::size_t link, const Sample& a, const Sample& b, double bound) {
    ++out_.subsegments;
    const ConvexSet& set = links_[link];
    const Pose pa = a.poses[link] * set.pose();
    const Pose pb = b.poses[link] * set.pose();
    for (const auto& piece : set.pieces()) {
      std::vector<Eigen::Vector3d> pts;
      pts.reserve(2 * piece.vertex_count());
      for (const auto& v : piece.vertices()) pts.push_back(pa * v);
      for (const auto& v : piece.vertices()) pts.push_back(pb * v);
      auto hull = ConvexPolyhedron::from_points(pts);
      if (!hull) return std::unexpected(hull.error());
      double piece_bound = bound;
      if (opt_.max_vertices_per_hull > 0) {
        double red = 0;
        auto r = hull->reduced(opt_.max_vertices_per_hull, &red);
        if (!r) return std::unexpected(r.error());
        hull = std::move(r);
        piece_bound += red;
      }
      if (opt_.inflate && piece_bound > 0) {
        auto fat = hull->inflated(piece_bound);
        if (!fat) return std::unexpected(fat.error());
        hull = std::move(fat);
      }
      out_.set.add(std::move(*hull));
      out_.piece_link.push_back(link);
      out_.piece_bound.push_back(piece_bound);
      out_.max_bound = std::max(out_.max_bound, piece_bound);
    }
    return {};
  }

  const std::vector<ConvexSet>& links_;
  const SweepKinematics& kin_;
  const SweepOptions& opt_;
  SweptVolume& out_;
  Evaluator eval_;
  std::map<double, Sample> cache_;
  Eigen::VectorXd qa_, qb_;
};

Result<void> check_inputs(const std::vector<ConvexSet>& links, const SweepKinematics& kin,
                          const std::vector<Eigen::VectorXd>& path) {
  if (links.empty()) return make_error(ErrorCode::kInvalidArgument, "sweep needs links");
  if (path.empty()) return make_error(ErrorCode::kInvalidArgument, "sweep needs a path");
  if (!kin.link_poses) {
    return make_error(ErrorCode::kInvalidArgument, "sweep needs a link_poses function");
  }
  for (std::size_t i = 0; i < links.size(); ++i) {
    if (links[i].empty()) {
      return make_error(ErrorCode::kInvalidArgument, fmt::format("link {} has no pieces", i));
    }
  }
  const auto dof = path.front().size();
  for (std::size_t i = 0; i < path.size(); ++i) {
    if (path[i].size() != dof) {
      return make_error(
          ErrorCode::kInvalidArgument,
          fmt::format("waypoint {} has {} joints, waypoint 0 has {}", i, path[i].size(), dof));
    }
    if (!path[i].allFinite()) {
      return make_error(ErrorCode::kNonFinite, fmt::format("waypoint {} is not finite", i));
    }
  }
  if (kin.joint_axes) {
    if (kin.link_joints.size() != links.size()) {
      return make_error(ErrorCode::kInvalidArgument,
                        fmt::format("link_joints has {} entries for {} links",
                                    kin.link_joints.size(), links.size()));
    }
    for (const auto& js : kin.link_joints) {
      for (int j : js) {
        if (j < 0 || j >= dof) {
          return make_error(ErrorCode::kInvalidArgument,
                            fmt::format("link_joints index {} out of range [0, {})", j, dof));
        }
      }
    }
  }
  return {};
}

}  // namespace

Result<SweptVolume> sweep(const std::vector<ConvexSet>& links, const SweepKinematics& kinematics,
                          const std::vector<Eigen::VectorXd>& path, const SweepOptions& options) {
  if (!std::isfinite(options.tolerance) || options.tolerance <= 0) {
    return make_error(
        ErrorCode::kInvalidArgument,
        fmt::format("sweep tolerance must be finite and > 0, got {}", options.tolerance));
  }
  if (options.max_vertices_per_hull != 0 && options.max_vertices_per_hull < 4) {
    return make_error(ErrorCode::kInvalidArgument, "max_vertices_per_hull must be 0 or >= 4");
  }
  auto ok = check_inputs(links, kinematics, path);
  if (!ok) return std::unexpected(ok.error());
  SweptVolume out;
  out.analytic_bound = static_cast<bool>(kinematics.joint_axes);
  out.inflated = options.inflate;
  Sweeper sweeper(links, kinematics, options, out);
  if (path.size() == 1) {
    auto r = sweeper.single(path.front());
    if (!r) return std::unexpected(r.error());
    return out;
  }
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    auto r = sweeper.segment(path[i], path[i + 1]);
    if (!r) return std::unexpected(r.error());
  }
  return out;
}

Result<double> measure_sweep_error(const SweptVolume& swept, const std::vector<ConvexSet>& links,
                                   const SweepKinematics& kinematics,
                                   const std::vector<Eigen::VectorXd>& path,
                                   std::size_t samples_per_segment) {
  auto ok = check_inputs(links, kinematics, path);
  if (!ok) return std::unexpected(ok.error());
  const auto& pieces = swept.set.pieces();
  std::vector<Aabb> boxes;
  for (const auto& p : pieces) boxes.push_back(p.aabb());
  const std::size_t n = std::max<std::size_t>(1, samples_per_segment);
  double worst = 0;
  auto check = [&](const Eigen::VectorXd& q) -> Result<void> {
    const auto poses = kinematics.link_poses(q);
    if (poses.size() != links.size()) {
      return make_error(ErrorCode::kInvalidArgument, "forward kinematics: wrong pose count");
    }
    for (std::size_t l = 0; l < links.size(); ++l) {
      for (const auto& v : link_vertices(links[l], poses[l])) {
        double d = std::numeric_limits<double>::infinity();
        for (std::size_t i = 0; i < pieces.size() && d > 0; ++i) {
          if (boxes[i].exteriorDistance(v) >= d) continue;
          d = std::min(d, pieces[i].distance(v));
        }
        worst = std::max(worst, d);
      }
    }
    return {};
  };
  if (path.size() == 1) {
    auto r = check(path.front());
    if (!r) return std::unexpected(r.error());
    return worst;
  }
  for (std::size_t s = 0; s + 1 < path.size(); ++s) {
    for (std::size_t k = 0; k <= n; ++k) {
      const double t = static_cast<double>(k) / static_cast<double>(n);
      auto r = check(path[s] + t * (path[s + 1] - path[s]));
      if (!r) return std::unexpected(r.error());
    }
  }
  return worst;
}

}  // namespace kvp::geometry
