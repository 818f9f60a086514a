#pragma once
/// \file
/// Topological and geometric validation report of a mesh: counts,
/// components, boundary loops, Euler characteristic and genus per component.

#include <cstddef>
#include <vector>

#include "reeb/mesh/mesh.h"

namespace reeb {

/// One connected component (faces connected through shared vertices).
struct ComponentReport {
  std::size_t vertices = 0;               ///< vertices of the component
  std::size_t faces = 0;                  ///< faces of the component
  std::size_t edges = 0;                  ///< edges of the component
  int boundary_loops = 0;                 ///< closed chains of boundary edges
  std::vector<int> boundary_loop_edges;   ///< number of edges of each boundary loop
  int euler = 0;                          ///< chi = V - E + F
  int genus = 0;                          ///< (2 - chi - b) / 2
  bool closed = false;                    ///< no boundary edge
  bool manifold = true;                   ///< every vertex of the component is manifold
};

/// What validate_mesh found.
struct ValidationReport {
  std::size_t vertices = 0;               ///< all vertices (isolated ones included)
  std::size_t faces = 0;
  std::size_t edges = 0;
  int components = 0;                     ///< components with faces (isolated vertices are not components)
  int boundary_loops = 0;                 ///< sum over components
  int euler = 0;                          ///< sum of the components' chi (isolated vertices excluded)
  int genus = 0;                          ///< sum of the components' genus
  bool closed = false;                    ///< no boundary edge anywhere (and at least one face)
  bool manifold = true;                   ///< no non-manifold vertex (edges of a reeb::Mesh are always manifold)
  bool orientable = true;                 ///< a half-edge mesh is consistently oriented by construction
  std::size_t isolated_vertices = 0;      ///< vertices without faces
  std::size_t nonmanifold_vertices = 0;   ///< vertices where several boundary fans meet
  std::size_t degenerate_faces = 0;       ///< faces with 2 * area <= 1e-12 * (longest edge)^2 (zero area)
  bool odd_genus_numerator = false;       ///< some component has 2 - chi - b odd (only possible when non-manifold)
  Vec3 bbox_min{0, 0, 0}, bbox_max{0, 0, 0};  ///< axis-aligned bounding box of the vertices
  double bbox_diagonal = 0;               ///< |bbox_max - bbox_min|
  std::vector<ComponentReport> component_details;  ///< in the order of attr::face_component
};

/// Computes the validation report of `mesh`: element counts, connected
/// components (through label_components, so attr::vertex_component and
/// attr::face_component are published), boundary loops (walking the boundary
/// half-edges), Euler characteristic chi = V - E + F and genus
/// g = (2 - chi - b) / 2 per component, closed / manifold / orientable
/// flags, zero-area faces and the bounding box. Deleted elements are skipped.
/// O(V + F).
ValidationReport validate_mesh(Mesh& mesh);

}  // namespace reeb
