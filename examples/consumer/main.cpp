// Links reeb::mesh from an installed reeb and labels the components of two
// disjoint tetrahedra.
#include <iostream>

#include "reeb/mesh/components.h"
#include "reeb/mesh/mesh.h"

int main() {
  reeb::Mesh mesh;
  for (int k = 0; k < 2; ++k) {
    reeb::VertexHandle v[4];
    for (int i = 0; i < 4; ++i)
      v[i] = mesh.add_vertex(reeb::Vec3(3.0 * k + (i == 1), i == 2, i == 3));
    mesh.add_face(v[0], v[2], v[1]);
    mesh.add_face(v[0], v[1], v[3]);
    mesh.add_face(v[0], v[3], v[2]);
    mesh.add_face(v[1], v[2], v[3]);
  }
  const reeb::Components c = reeb::label_components(mesh);
  std::cout << "components: " << c.count << '\n';
  return c.count == 2 ? 0 : 1;
}
