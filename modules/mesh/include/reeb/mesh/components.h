#pragma once
/// \file
/// Connected components of a mesh.

#include <vector>

#include "reeb/mesh/mesh.h"

namespace reeb {

/// Connected components of the face-adjacency (through shared vertices).
struct Components {
  int count = 0;                    ///< number of components that have faces
  std::vector<int> vertex_label;    ///< #V: component of each vertex, -1 for isolated vertices
  std::vector<int> face_label;      ///< #F: component of each face
};

/// Labels the connected components of `mesh` (faces connected through shared
/// vertices), numbered in order of their first face. Publishes
/// attr::vertex_component and attr::face_component. O(V + F).
Components label_components(Mesh& mesh);

}  // namespace reeb
