#include "reeb/mesh/validate.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "reeb/mesh/components.h"

namespace reeb {

ValidationReport validate_mesh(Mesh& mesh) {
  ValidationReport r;
  const Components comp = label_components(mesh);
  r.components = comp.count;
  r.component_details.resize(static_cast<std::size_t>(comp.count));

  // Vertices, bounding box, manifoldness.
  r.bbox_min = Vec3(std::numeric_limits<double>::infinity());
  r.bbox_max = Vec3(-std::numeric_limits<double>::infinity());
  for (auto v : mesh.vertices()) {
    ++r.vertices;
    r.bbox_min.minimize(mesh.point(v));
    r.bbox_max.maximize(mesh.point(v));
    const int c = comp.vertex_label[v.idx()];
    if (c < 0) {
      ++r.isolated_vertices;
      continue;
    }
    auto& cd = r.component_details[static_cast<std::size_t>(c)];
    ++cd.vertices;
    if (!mesh.is_manifold(v)) {
      ++r.nonmanifold_vertices;
      cd.manifold = false;
    }
  }
  if (r.vertices == 0) {
    r.bbox_min = r.bbox_max = Vec3(0, 0, 0);
  }
  r.bbox_diagonal = (r.bbox_max - r.bbox_min).norm();

  // Faces and zero-area faces.
  for (auto f : mesh.faces()) {
    ++r.faces;
    ++r.component_details[static_cast<std::size_t>(comp.face_label[f.idx()])].faces;
    Vec3 p[3];
    int k = 0;
    for (auto v : mesh.fv_range(f))
      if (k < 3) p[k++] = mesh.point(v);
    const double twice_area = cross(p[1] - p[0], p[2] - p[0]).norm();
    const double longest = std::max({(p[1] - p[0]).sqrnorm(), (p[2] - p[1]).sqrnorm(), (p[0] - p[2]).sqrnorm()});
    if (!(twice_area > 1e-12 * longest)) ++r.degenerate_faces;
  }

  // Edges: every edge of a face-bearing component has a face on one side.
  for (auto e : mesh.edges()) {
    ++r.edges;
    const int c = comp.vertex_label[e.v0().idx()];
    if (c >= 0) ++r.component_details[static_cast<std::size_t>(c)].edges;
  }

  // Boundary loops: follow next() along the boundary half-edges.
  std::vector<char> seen(mesh.n_halfedges(), 0);
  for (auto h : mesh.halfedges()) {
    if (!h.is_boundary() || seen[h.idx()]) continue;
    int length = 0;
    auto cur = h;
    const std::size_t limit = mesh.n_halfedges();
    while (!seen[cur.idx()] && static_cast<std::size_t>(length) <= limit) {
      seen[cur.idx()] = 1;
      ++length;
      cur = cur.next();
    }
    const int c = comp.vertex_label[h.from().idx()];
    if (c < 0) continue;
    auto& cd = r.component_details[static_cast<std::size_t>(c)];
    ++cd.boundary_loops;
    cd.boundary_loop_edges.push_back(length);
  }

  r.closed = r.faces > 0;
  for (auto& cd : r.component_details) {
    cd.euler = static_cast<int>(cd.vertices) - static_cast<int>(cd.edges) + static_cast<int>(cd.faces);
    cd.closed = cd.boundary_loops == 0;
    const int numerator = 2 - cd.euler - cd.boundary_loops;
    if (numerator % 2 != 0) r.odd_genus_numerator = true;
    cd.genus = numerator / 2;
    r.euler += cd.euler;
    r.genus += cd.genus;
    r.boundary_loops += cd.boundary_loops;
    r.closed = r.closed && cd.closed;
    r.manifold = r.manifold && cd.manifold;
  }
  r.manifold = r.manifold && r.nonmanifold_vertices == 0;
  return r;
}

}  // namespace reeb
