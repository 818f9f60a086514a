// validate_mesh on tiny meshes with known topology.
// GCC 12 flags OpenMesh's default-constructed VectorT in PropertyT::push_back (a false positive in a system header, inlined here).
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <catch2/catch.hpp>

#include "reeb/mesh/attributes.h"
#include "reeb/mesh/validate.h"
#include "test_support.h"

using namespace reeb;
using namespace reeb::test;


TEST_CASE("validation of closed meshes", "[mesh][validate]") {
  SECTION("tetrahedron") {
    Mesh m = tetrahedron();
    const ValidationReport r = validate_mesh(m);
    CHECK(r.vertices == 4);
    CHECK(r.faces == 4);
    CHECK(r.edges == 6);
    CHECK(r.components == 1);
    CHECK(r.boundary_loops == 0);
    CHECK(r.euler == 2);
    CHECK(r.genus == 0);
    CHECK(r.closed);
    CHECK(r.manifold);
    CHECK(r.orientable);
    CHECK(r.degenerate_faces == 0);
    CHECK(r.bbox_min == Vec3(-1, -1, -1));
    CHECK(r.bbox_max == Vec3(1, 1, 1));
    CHECK(r.bbox_diagonal == Approx(std::sqrt(12.0)));
    // Components are published on the mesh.
    CHECK(has(m, attr::vertex_component));
    CHECK(has(m, attr::face_component));
  }
  SECTION("torus") {
    Mesh m = torus(3, 1, 16, 8);
    const ValidationReport r = validate_mesh(m);
    CHECK(r.euler == 0);
    CHECK(r.genus == 1);
    CHECK(r.closed);
    CHECK(r.edges == 3 * 16 * 8);
  }
  SECTION("three components: sphere, torus, cube") {
    Mesh m = icosphere(2);
    append(m, torus(3, 1, 12, 6), Vec3(10, 0, 0));
    append(m, cube(), Vec3(-10, 0, 0));
    const ValidationReport r = validate_mesh(m);
    CHECK(r.components == 3);
    REQUIRE(r.component_details.size() == 3);
    CHECK(r.component_details[0].genus == 0);
    CHECK(r.component_details[1].genus == 1);
    CHECK(r.component_details[2].genus == 0);
    CHECK(r.component_details[2].vertices == 8);
    CHECK(r.component_details[2].faces == 12);
    CHECK(r.component_details[2].edges == 18);
    CHECK(r.genus == 1);
    CHECK(r.euler == 2 + 0 + 2);
  }
}

TEST_CASE("validation of open meshes, isolated vertices and degenerate faces", "[mesh][validate]") {
  SECTION("grid: one boundary loop") {
    Mesh m = grid(6, 5);
    const ValidationReport r = validate_mesh(m);
    CHECK(r.boundary_loops == 1);
    CHECK(r.component_details[0].boundary_loop_edges == std::vector<int>{2 * (5 + 4)});
    CHECK(r.euler == 1);
    CHECK(r.genus == 0);
    CHECK_FALSE(r.closed);
  }
  SECTION("annulus: two boundary loops, genus 0") {
    Mesh m;
    const int n = 10;
    std::vector<VertexHandle> in, out;
    for (int i = 0; i < n; ++i) {
      const double a = 2 * M_PI * i / n;
      in.push_back(m.add_vertex(Vec3(std::cos(a), std::sin(a), 0)));
      out.push_back(m.add_vertex(Vec3(2 * std::cos(a), 2 * std::sin(a), 0)));
    }
    for (int i = 0; i < n; ++i) {
      const int j = (i + 1) % n;
      m.add_face(in[i], out[i], out[j]);
      m.add_face(in[i], out[j], in[j]);
    }
    const ValidationReport r = validate_mesh(m);
    CHECK(r.boundary_loops == 2);
    CHECK(r.euler == 0);
    CHECK(r.genus == 0);
  }
  SECTION("punctured torus: genus 1 with one boundary") {
    Mesh m = torus(3, 1, 12, 6);
    m.delete_face(FaceHandle(0), false);
    m.garbage_collection();
    const ValidationReport r = validate_mesh(m);
    CHECK(r.boundary_loops == 1);
    CHECK(r.component_details[0].boundary_loop_edges == std::vector<int>{3});
    CHECK(r.genus == 1);
    CHECK(r.euler == -1);
  }
  SECTION("isolated vertex and a zero-area face") {
    Mesh m = grid(3, 3);
    m.add_vertex(Vec3(7, 7, 7));
    // A sliver on the boundary: collinear with the bottom edge's end points.
    // The boundary half-edge 1 -> 0 gets a face with a third, collinear corner.
    const VertexHandle c = m.add_vertex(Vec3(0.25, 0, 0));
    REQUIRE(m.add_face(VertexHandle(1), VertexHandle(0), c).is_valid());
    const ValidationReport r = validate_mesh(m);
    CHECK(r.isolated_vertices == 1);
    CHECK(r.vertices == 11);
    CHECK(r.components == 1);
    CHECK(r.degenerate_faces == 1);
    CHECK(r.bbox_max == Vec3(7, 7, 7));
  }
  SECTION("empty mesh") {
    Mesh m;
    const ValidationReport r = validate_mesh(m);
    CHECK(r.vertices == 0);
    CHECK(r.components == 0);
    CHECK_FALSE(r.closed);
    CHECK(std::isfinite(r.bbox_diagonal));
  }
}
