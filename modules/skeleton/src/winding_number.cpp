#include "reeb/skeleton/winding_number.h"

#include <cmath>

namespace reeb::skeleton {

TriangleSoup triangle_soup(const Mesh& mesh) {
  TriangleSoup s;
  s.a.reserve(mesh.n_faces());
  s.b.reserve(mesh.n_faces());
  s.c.reserve(mesh.n_faces());
  for (auto f : mesh.faces()) {
    if (mesh.status(f).deleted()) continue;
    auto h = mesh.halfedge_handle(f);
    s.a.push_back(mesh.point(mesh.from_vertex_handle(h)));
    s.b.push_back(mesh.point(mesh.to_vertex_handle(h)));
    s.c.push_back(mesh.point(mesh.to_vertex_handle(mesh.next_halfedge_handle(h))));
  }
  return s;
}

double winding_number(const TriangleSoup& t, const Vec3& p) {
  double total = 0;
  for (std::size_t i = 0; i < t.a.size(); ++i) {
    Vec3 a = t.a[i] - p, b = t.b[i] - p, c = t.c[i] - p;
    double la = a.norm(), lb = b.norm(), lc = c.norm();
    double det = OpenMesh::dot(a, OpenMesh::cross(b, c));
    double den = la * lb * lc + OpenMesh::dot(a, b) * lc + OpenMesh::dot(b, c) * la + OpenMesh::dot(c, a) * lb;
    total += 2.0 * std::atan2(det, den);
  }
  return total / (4.0 * M_PI);
}

}  // namespace reeb::skeleton
