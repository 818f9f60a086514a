#include <catch2/catch.hpp>

#include "reeb/mesh/attributes.h"
#include "reeb/mesh/components.h"
#include "test_support.h"

using namespace reeb;

TEST_CASE("components: one closed mesh is one component", "[mesh][components]") {
  Mesh m = test::icosphere(2);
  Components c = label_components(m);
  CHECK(c.count == 1);
  auto vl = require(m, attr::vertex_component);
  for (auto v : m.vertices()) CHECK(vl[v] == 0);
}

TEST_CASE("components: disjoint shapes and isolated vertices", "[mesh][components]") {
  Mesh m = test::tetrahedron();
  const int first_sphere_vertex = static_cast<int>(m.n_vertices());
  test::append(m, test::icosphere(1, 1.0, Vec3(5, 0, 0)));
  auto iso = m.add_vertex(Vec3(9, 9, 9));
  Components c = label_components(m);
  CHECK(c.count == 2);
  CHECK(c.vertex_label[0] == 0);
  CHECK(c.vertex_label[first_sphere_vertex] == 1);
  CHECK(c.vertex_label[iso.idx()] == -1);
  for (auto f : m.faces()) CHECK(c.face_label[f.idx()] >= 0);
}
