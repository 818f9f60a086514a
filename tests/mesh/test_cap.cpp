// cap_boundaries and the maps back to the original mesh.
#include <catch2/catch.hpp>

#include "reeb/mesh/attributes.h"
#include "reeb/mesh/cap.h"
#include "reeb/mesh/validate.h"
#include "test_support.h"

using namespace reeb;
using namespace reeb::test;

TEST_CASE("capping a grid gives a closed sphere", "[mesh][cap]") {
  Mesh m = grid(5, 4);
  const std::size_t nv = m.n_vertices(), nf = m.n_faces();
  const CapResult c = cap_boundaries(m);
  CHECK(c.loops_capped == 1);
  CHECK(c.loop_edges == std::vector<int>{14});
  CHECK(c.vertices_added == 1);
  CHECK(c.faces_added == 14);
  CHECK(c.original_vertices == nv);
  CHECK(c.original_faces == nf);
  CHECK(m.n_vertices() == nv + 1);
  CHECK(m.n_faces() == nf + 14);
  const ValidationReport r = validate_mesh(m);
  CHECK(r.closed);
  CHECK(r.genus == 0);
  CHECK(r.euler == 2);
  CHECK(r.manifold);
  // The centroid of the boundary of [0,1]^2 sampled 5 x 4 is inside the square.
  const Vec3 centre = m.point(VertexHandle(static_cast<int>(nv)));
  CHECK(centre[0] == Approx(0.5));
  CHECK(centre[1] == Approx(0.5));

  auto ov = require(m, attr::original_vertex);
  auto of = require(m, attr::original_face);
  for (auto v : m.vertices()) CHECK(ov[v] == (static_cast<std::size_t>(v.idx()) < nv ? v.idx() : -1));
  int cap_faces = 0;
  for (auto f : m.faces()) cap_faces += of[f] < 0;
  CHECK(cap_faces == 14);

  // Restrict per-element arrays back to the original mesh.
  std::vector<double> per_vertex(m.n_vertices());
  for (auto v : m.vertices()) per_vertex[v.idx()] = 10.0 * v.idx();
  const auto back = restrict_to_original_vertices(m, per_vertex);
  REQUIRE(back.size() == nv);
  for (std::size_t i = 0; i < nv; ++i) CHECK(back[i] == 10.0 * i);
  std::vector<int> per_face(m.n_faces(), 7);
  CHECK(restrict_to_original_faces(m, per_face).size() == nf);
  CHECK_THROWS_AS(restrict_to_original_faces(m, std::vector<int>(3)), InvalidInputError);
}

TEST_CASE("capping several holes, a closed mesh, and capping twice", "[mesh][cap]") {
  SECTION("torus with two holes stays genus 1") {
    Mesh m = torus(3, 1, 16, 8);
    m.delete_face(FaceHandle(0), false);
    m.delete_face(FaceHandle(40), false);
    m.garbage_collection();
    CHECK(validate_mesh(m).boundary_loops == 2);
    const CapResult c = cap_boundaries(m);
    CHECK(c.loops_capped == 2);
    const ValidationReport r = validate_mesh(m);
    CHECK(r.closed);
    CHECK(r.genus == 1);
  }
  SECTION("closed mesh: nothing added, no maps (absent = identity)") {
    Mesh m = tetrahedron();
    const CapResult c = cap_boundaries(m);
    CHECK(c.loops_capped == 0);
    CHECK(c.original_vertices == 4);
    CHECK(c.original_faces == 4);
    CHECK(m.n_vertices() == 4);
    CHECK(m.n_faces() == 4);
    CHECK_FALSE(has(m, attr::original_vertex));
    CHECK_FALSE(has(m, attr::original_face));
    CHECK(capped_index_of_original_vertices(m) == std::vector<int>{0, 1, 2, 3});
    CHECK(capped_index_of_original_faces(m) == std::vector<int>{0, 1, 2, 3});
    CHECK(restrict_to_original_vertices(m, std::vector<int>{5, 6, 7, 8}) == std::vector<int>{5, 6, 7, 8});
  }
  SECTION("a closed mesh with a deleted face (no garbage collection) is still capped") {
    // 2E == 3F holds but the deleted face left a hole: the face status must be read.
    Mesh m = icosphere(1);
    const std::size_t nv = m.n_vertices();
    m.delete_face(FaceHandle(3), false);
    REQUIRE(2 * m.n_edges() == 3 * m.n_faces());
    const CapResult c = cap_boundaries(m);
    CHECK(c.loops_capped == 1);
    CHECK(c.loop_edges == std::vector<int>{3});
    CHECK(has(m, attr::original_vertex));
    CHECK(capped_index_of_original_vertices(m).size() == nv);
  }
  SECTION("capping twice keeps the first map") {
    Mesh m = grid(4, 4);
    cap_boundaries(m);
    const CapResult again = cap_boundaries(m);
    CHECK(again.loops_capped == 0);
    CHECK(capped_index_of_original_vertices(m).size() == 16);
  }
  SECTION("a map that is not onto the original elements is reported") {
    Mesh m = grid(4, 4);
    cap_boundaries(m);
    auto ov = require(m, attr::original_vertex);
    ov[VertexHandle(1)] = 0;  // two vertices claim original vertex 0
    CHECK_THROWS_AS(capped_index_of_original_vertices(m), InvalidInputError);
  }
  SECTION("a vertex on the boundary twice is rejected before any change") {
    // Two triangles sharing one vertex: OpenMesh holds it, capping cannot.
    Mesh m;
    VertexHandle v[5] = {m.add_vertex(Vec3(0, 0, 0)), m.add_vertex(Vec3(1, 0, 0)), m.add_vertex(Vec3(1, 1, 0)),
                         m.add_vertex(Vec3(-1, 0, 0)), m.add_vertex(Vec3(-1, -1, 0))};
    m.add_face(v[0], v[1], v[2]);
    m.add_face(v[0], v[3], v[4]);
    CHECK_FALSE(validate_mesh(m).manifold);
    CHECK_THROWS_AS(cap_boundaries(m), InvalidInputError);
    CHECK(m.n_vertices() == 5);
    CHECK(m.n_faces() == 2);
  }
}
