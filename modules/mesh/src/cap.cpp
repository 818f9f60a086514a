#include "reeb/mesh/cap.h"

#include <string>

namespace reeb {

namespace {

template <class Handle>
std::vector<int> capped_index_of(const Mesh& capped, const Attribute<Handle, int>& attr, std::size_t n) {
  typename OpenMesh::PropHandle<Handle>::template type<int> ph;
  if (!capped.get_property_handle(ph, attr.name)) {
    // No map: the mesh is its own original (closed when capped, or never capped).
    std::vector<int> identity(n);
    for (std::size_t i = 0; i < n; ++i) identity[i] = static_cast<int>(i);
    return identity;
  }
  std::size_t count = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (capped.property(ph, Handle(static_cast<int>(i))) >= 0) ++count;
  std::vector<int> map(count, -1);
  for (std::size_t i = 0; i < n; ++i) {
    const int o = capped.property(ph, Handle(static_cast<int>(i)));
    if (o < 0) continue;
    if (static_cast<std::size_t>(o) >= count || map[static_cast<std::size_t>(o)] >= 0)
      throw InvalidInputError(std::string("property '") + attr.name + "' is not a map onto the original elements");
    map[static_cast<std::size_t>(o)] = static_cast<int>(i);
  }
  return map;
}

}  // namespace

std::vector<int> capped_index_of_original_vertices(const Mesh& capped) {
  return capped_index_of(capped, attr::original_vertex, capped.n_vertices());
}

std::vector<int> capped_index_of_original_faces(const Mesh& capped) {
  return capped_index_of(capped, attr::original_face, capped.n_faces());
}

CapResult cap_boundaries(Mesh& mesh) {
  CapResult res;
  res.original_vertices = mesh.n_vertices();
  res.original_faces = mesh.n_faces();

  // A closed mesh is left as it is, without index maps (absent maps mean identity): O(F) reads
  // of the face status instead of a pass over every half-edge, and no fresh pages for two
  // identity arrays (they were most of this stage's time on multi-million-triangle meshes).
  // With no deleted face, each face owns 3 distinct half-edges, so 2E == 3F means that every
  // half-edge has a face.
  bool deleted_faces = false;
  for (auto f : mesh.all_faces())
    if (mesh.status(f).deleted()) {
      deleted_faces = true;
      break;
    }
  if (!deleted_faces && 2 * mesh.n_edges() == 3 * mesh.n_faces()) return res;

  // Find the loops first and check that each boundary vertex starts exactly
  // one boundary half-edge: otherwise the fans would meet at a vertex.
  std::vector<char> seen(mesh.n_halfedges(), 0);
  std::vector<int> boundary_uses(mesh.n_vertices(), 0);
  std::vector<std::vector<HalfedgeHandle>> loops;
  for (auto h : mesh.halfedges()) {
    if (!h.is_boundary() || seen[h.idx()]) continue;
    std::vector<HalfedgeHandle> loop;
    auto cur = h;
    while (!seen[cur.idx()]) {
      seen[cur.idx()] = 1;
      loop.push_back(cur);
      if (++boundary_uses[cur.from().idx()] > 1)
        throw InvalidInputError("cap_boundaries: vertex " + std::to_string(cur.from().idx()) +
                                " lies on the boundary more than once (non-manifold); cannot cap");
      cur = cur.next();
    }
    loops.push_back(std::move(loop));
  }
  if (loops.empty()) return res;

  const bool had_maps = has(mesh, attr::original_vertex) && has(mesh, attr::original_face);
  auto ov = publish(mesh, attr::original_vertex);
  auto of = publish(mesh, attr::original_face);
  if (!had_maps) {
    for (auto v : mesh.all_vertices()) ov[v] = v.idx();
    for (auto f : mesh.all_faces()) of[f] = f.idx();
  }

  for (const auto& loop : loops) {
    Vec3 c(0, 0, 0);
    for (auto h : loop) c += mesh.point(mesh.from_vertex_handle(h));
    c /= static_cast<double>(loop.size());
    const VertexHandle center = mesh.add_vertex(c);
    ov[center] = -1;
    ++res.vertices_added;
    for (auto h : loop) {
      // The boundary half-edge a -> b gets the face (a, b, center).
      const FaceHandle f = mesh.add_face(mesh.from_vertex_handle(h), mesh.to_vertex_handle(h), center);
      if (!f.is_valid())
        throw ComputationError("cap_boundaries: could not add a cap face at vertex " +
                               std::to_string(mesh.from_vertex_handle(h).idx()));
      of[f] = -1;
      ++res.faces_added;
    }
    ++res.loops_capped;
    res.loop_edges.push_back(static_cast<int>(loop.size()));
  }
  return res;
}

}  // namespace reeb
