#include "reeb/skeleton/evaluate.h"

#include <algorithm>
#include <limits>

#include "reeb/skeleton/winding_number.h"

namespace reeb::skeleton {

JointMatch match_joints(const ControlSkeleton& sk, const std::vector<Vec3>& truth, double radius,
                        const std::vector<Vec3>& also_correct) {
  JointMatch m;
  m.truth = static_cast<int>(truth.size());
  m.joints = static_cast<int>(sk.joints.size());
  m.nearest.assign(truth.size(), -1);
  for (std::size_t t = 0; t < truth.size(); ++t) {
    double best = std::numeric_limits<double>::infinity();
    for (const auto& j : sk.joints) {
      double d = (j.position - truth[t]).norm();
      if (d <= radius && d < best) best = d, m.nearest[t] = j.id;
    }
    if (m.nearest[t] >= 0) ++m.found;
  }
  for (const auto& j : sk.joints) {
    bool ok = false;
    for (const auto& p : truth) ok = ok || (j.position - p).norm() <= radius;
    for (const auto& p : also_correct) ok = ok || (j.position - p).norm() <= radius;
    if (ok) ++m.correct;
  }
  return m;
}

InsideCheck inside_check(const Mesh& mesh, const ControlSkeleton& sk, int max_points) {
  InsideCheck c;
  TriangleSoup soup = triangle_soup(mesh);
  for (const auto& j : sk.joints) {
    ++c.joints;
    if (winding_number(soup, j.position) > 0.5) ++c.joints_inside;
  }
  std::vector<const Vec3*> pts;
  for (const auto& b : sk.bones)
    for (std::size_t i = 1; i + 1 < b.polyline.size(); ++i) pts.push_back(&b.polyline[i]);
  std::size_t stride = std::max<std::size_t>(1, (pts.size() + max_points - 1) / std::max(1, max_points));
  for (std::size_t i = 0; i < pts.size(); i += stride) {
    ++c.points;
    if (winding_number(soup, *pts[i]) > 0.5) ++c.points_inside;
  }
  return c;
}

double bbox_diagonal(const Mesh& mesh) {
  const double inf = std::numeric_limits<double>::infinity();
  Vec3 lo(inf, inf, inf), hi(-inf, -inf, -inf);
  for (auto v : mesh.vertices()) {
    lo.minimize(mesh.point(v));
    hi.maximize(mesh.point(v));
  }
  return mesh.n_vertices() ? (hi - lo).norm() : 0.0;
}

}  // namespace reeb::skeleton
