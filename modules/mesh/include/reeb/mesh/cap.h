#pragma once
/// \file
/// Closing the boundary loops of a mesh for the analyses that need a closed
/// surface, keeping the map back to the original elements.

#include <cstddef>
#include <string>
#include <vector>

#include "reeb/mesh/attributes.h"
#include "reeb/mesh/errors.h"
#include "reeb/mesh/mesh.h"

namespace reeb {

/// What cap_boundaries did.
struct CapResult {
  int loops_capped = 0;                 ///< boundary loops closed
  std::vector<int> loop_edges;          ///< edges of each capped loop
  std::size_t vertices_added = 0;       ///< one centroid vertex per loop
  std::size_t faces_added = 0;          ///< one face per boundary edge
  std::size_t original_vertices = 0;    ///< vertices of the mesh as it was given
  std::size_t original_faces = 0;       ///< faces of the mesh as it was given
};

/// Closes every boundary loop of `mesh` with a fan of triangles around a new
/// vertex at the centroid (mean of the loop's vertices). Publishes
/// attr::original_vertex and attr::original_face: the index of each element in
/// the mesh as it was given, -1 for cap elements (when the mesh already carries
/// these properties, e.g. it was capped before, they are kept for the existing
/// elements). A closed mesh is left unchanged and gets NO properties: an absent
/// map means the identity (every element is its own original), which is what
/// capped_index_of_original_* and restrict_to_original_* return then. Consumers
/// must treat a missing attr::original_vertex / original_face that way.
/// Throws InvalidInputError when a vertex lies on the boundary more than once
/// (non-manifold: the fans cannot be added). O(V + F) for an open mesh; a
/// closed one costs one read of the face status flags (2E == 3F with no
/// deleted face) and allocates nothing.
CapResult cap_boundaries(Mesh& mesh);

/// For each element of the original mesh, the index of its element in the
/// capped mesh (reads attr::original_vertex / original_face; when absent, the
/// mesh is its own original and the identity is returned). Size: number of
/// original elements. Throws InvalidInputError when the property is not a map
/// onto 0..n-1.
std::vector<int> capped_index_of_original_vertices(const Mesh& capped);
std::vector<int> capped_index_of_original_faces(const Mesh& capped);

/// Restricts a per-vertex array of the capped mesh (#V of `capped`) to the
/// original vertices (result[i] = values[capped vertex of original vertex i]).
/// Throws InvalidInputError when `values` has the wrong size. O(V).
template <class T>
std::vector<T> restrict_to_original_vertices(const Mesh& capped, const std::vector<T>& values) {
  if (values.size() != capped.n_vertices())
    throw InvalidInputError("restrict_to_original_vertices: " + std::to_string(values.size()) +
                            " values for a mesh with " + std::to_string(capped.n_vertices()) + " vertices");
  const std::vector<int> map = capped_index_of_original_vertices(capped);
  std::vector<T> out;
  out.reserve(map.size());
  for (int v : map) out.push_back(values[static_cast<std::size_t>(v)]);
  return out;
}

/// Same for a per-face array (#F of `capped`).
template <class T>
std::vector<T> restrict_to_original_faces(const Mesh& capped, const std::vector<T>& values) {
  if (values.size() != capped.n_faces())
    throw InvalidInputError("restrict_to_original_faces: " + std::to_string(values.size()) +
                            " values for a mesh with " + std::to_string(capped.n_faces()) + " faces");
  const std::vector<int> map = capped_index_of_original_faces(capped);
  std::vector<T> out;
  out.reserve(map.size());
  for (int f : map) out.push_back(values[static_cast<std::size_t>(f)]);
  return out;
}

}  // namespace reeb
