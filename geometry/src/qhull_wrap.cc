#include "qhull_wrap.h"

extern "C" {
#include <libqhull_r/qhull_ra.h>
}

#include <cstdio>
#include <cstdlib>
#include <string>

namespace kvp::geometry::detail {

Result<RawHull> qhull3(std::span<const Eigen::Vector3d> points) {
  std::vector<coordT> coords(points.size() * 3);
  for (std::size_t i = 0; i < points.size(); ++i) {
    coords[3 * i] = points[i].x();
    coords[3 * i + 1] = points[i].y();
    coords[3 * i + 2] = points[i].z();
  }
  char* err_buf = nullptr;
  std::size_t err_len = 0;
  FILE* err = open_memstream(&err_buf, &err_len);
  qhT qh_qh;
  qhT* qh = &qh_qh;
  qh_zero(qh, err);
  char flags[] = "qhull Pp";
  const int code = qh_new_qhull(qh, 3, static_cast<int>(points.size()), coords.data(), False, flags,
                                nullptr, err);
  Result<RawHull> out;
  if (code == 0) {
    RawHull hull;
    std::vector<int> seen(points.size(), 0);
    facetT* facet;
    FORALLfacets {
      HullFacet f;
      f.normal = Eigen::Vector3d(facet->normal[0], facet->normal[1], facet->normal[2]);
      f.offset = -facet->offset;
      vertexT* vertex;
      vertexT** vertexp;
      FOREACHvertex_(facet->vertices) {
        const int id = qh_pointid(qh, vertex->point);
        f.vertices.push_back(id);
        if (!seen[id]) {
          seen[id] = 1;
          hull.vertex_ids.push_back(id);
        }
      }
      hull.facets.push_back(std::move(f));
    }
    out = std::move(hull);
  }
  qh_freeqhull(qh, !qh_ALL);
  int curlong = 0, totlong = 0;
  qh_memfreeshort(qh, &curlong, &totlong);
  std::fclose(err);
  std::string message(err_buf ? err_buf : "");
  std::free(err_buf);
  if (code != 0) {
    const auto first_line = message.substr(0, message.find('\n'));
    if (code == qh_ERRsingular || message.find("flat") != std::string::npos ||
        message.find("singular") != std::string::npos ||
        message.find("coplanar") != std::string::npos) {
      return make_error(ErrorCode::kDegenerate,
                        "points span no volume (coplanar, collinear or coincident): " + first_line);
    }
    return make_error(ErrorCode::kInternal, "qhull failed: " + first_line);
  }
  return out;
}

}  // namespace kvp::geometry::detail
