// load_mesh builds the half-edge structure with the kernel calls instead of
// OpenMesh add_face (issue 7). These tests replay add_face on the loaded
// triangles, in face order, and require the very same mesh: every vertex,
// half-edge, edge and face handle, next/prev links included. Anything that
// iterates a mesh (circulators, edge order) then sees what it saw before.

#include <algorithm>
#include <filesystem>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "reeb/mesh/io.h"
#include "test_support.h"

using namespace reeb;
namespace fs = std::filesystem;

namespace {

/// The same triangles added one by one with add_face, in face order, each
/// from its first corner (the to-vertex of the face's half-edge).
Mesh replay_add_face(const Mesh& m) {
  Mesh r;
  for (auto v : m.vertices()) r.add_vertex(m.point(v));
  for (auto f : m.faces()) {
    const HalfedgeHandle h0 = m.halfedge_handle(f);
    const HalfedgeHandle h1 = m.next_halfedge_handle(h0), h2 = m.next_halfedge_handle(h1);
    const FaceHandle g = r.add_face(m.to_vertex_handle(h0), m.to_vertex_handle(h1), m.to_vertex_handle(h2));
    REQUIRE(g.idx() == f.idx());
  }
  return r;
}

/// Number of handle differences between `a` and `b` (0 when identical).
std::size_t differences(const Mesh& a, const Mesh& b) {
  REQUIRE(a.n_vertices() == b.n_vertices());
  REQUIRE(a.n_edges() == b.n_edges());
  REQUIRE(a.n_faces() == b.n_faces());
  std::size_t d = 0;
  for (auto v : a.vertices()) d += a.halfedge_handle(v) != b.halfedge_handle(VertexHandle(v.idx()));
  for (auto h : a.halfedges()) {
    const HalfedgeHandle g(h.idx());
    d += a.to_vertex_handle(h) != b.to_vertex_handle(g);
    d += a.next_halfedge_handle(h) != b.next_halfedge_handle(g);
    d += a.prev_halfedge_handle(h) != b.prev_halfedge_handle(g);
    d += a.face_handle(h) != b.face_handle(g);
  }
  for (auto f : a.faces()) d += a.halfedge_handle(f) != b.halfedge_handle(FaceHandle(f.idx()));
  return d;
}

struct Tris {
  std::vector<Vec3> points;
  std::vector<std::array<int, 3>> faces;
};

Tris triangles_of(const Mesh& m) {
  Tris t;
  for (auto v : m.vertices()) t.points.push_back(m.point(v));
  for (auto f : m.faces()) {
    std::array<int, 3> c{};
    int i = 0;
    for (auto v : m.fv_range(f)) c[i++] = v.idx();
    t.faces.push_back(c);
  }
  return t;
}

std::string to_off(const Tris& t) {
  std::ostringstream o;
  o.precision(17);
  o << "OFF\n" << t.points.size() << ' ' << t.faces.size() << " 0\n";
  for (const auto& p : t.points) o << p[0] << ' ' << p[1] << ' ' << p[2] << '\n';
  for (const auto& f : t.faces) o << "3 " << f[0] << ' ' << f[1] << ' ' << f[2] << '\n';
  return o.str();
}

/// Loads `t` written as OFF, checks it against the add_face replay.
void check_same_as_add_face(const Tris& t, const std::string& name, const LoadParams& params = {}) {
  const std::string path = (fs::path(reeb::test::scratch_dir("io_connectivity")) / (name + ".off")).string();
  reeb::test::write_text(path, to_off(t));
  const Mesh m = load_mesh(path, nullptr, params);
  INFO(name);
  CHECK(differences(m, replay_add_face(m)) == 0);
}

Tris shuffled(Tris t, unsigned seed) {
  std::mt19937 rng(seed);
  std::shuffle(t.faces.begin(), t.faces.end(), rng);
  return t;
}

}  // namespace

TEST_CASE("load_mesh connectivity equals add_face on closed meshes", "[mesh][io]") {
  check_same_as_add_face(triangles_of(reeb::test::tetrahedron()), "tetrahedron");
  check_same_as_add_face(triangles_of(reeb::test::icosphere(3)), "icosphere");
  check_same_as_add_face(triangles_of(reeb::test::torus(2, 0.5, 24, 12)), "torus");
  // Random face order: add_face then grows many separate patches and relinks them.
  for (unsigned seed = 1; seed <= 3; ++seed) {
    check_same_as_add_face(shuffled(triangles_of(reeb::test::icosphere(3)), seed), "icosphere_shuffled");
    check_same_as_add_face(shuffled(triangles_of(reeb::test::torus(2, 0.5, 24, 12)), seed), "torus_shuffled");
  }
}

TEST_CASE("load_mesh connectivity equals add_face with boundaries", "[mesh][io]") {
  check_same_as_add_face(triangles_of(reeb::test::grid(9, 7)), "grid");
  for (unsigned seed = 1; seed <= 3; ++seed)
    check_same_as_add_face(shuffled(triangles_of(reeb::test::grid(9, 7)), seed), "grid_shuffled");
  // Holes: drop faces of a shuffled sphere that share no vertex (many boundary loops).
  Tris holes = shuffled(triangles_of(reeb::test::icosphere(3)), 11);
  Tris kept{holes.points, {}};
  std::vector<char> near_hole(holes.points.size(), 0);
  for (std::size_t f = 0; f < holes.faces.size(); ++f) {
    const auto& t = holes.faces[f];
    if (f % 3 == 0 && !near_hole[t[0]] && !near_hole[t[1]] && !near_hole[t[2]]) {
      for (int v : t) near_hole[v] = 1;
      continue;
    }
    kept.faces.push_back(t);
  }
  REQUIRE(kept.faces.size() < holes.faces.size() - 20);
  check_same_as_add_face(kept, "sphere_holes");
  // Two components, the second with an isolated vertex kept (repair off).
  Tris two = triangles_of(reeb::test::cube());
  const int base = static_cast<int>(two.points.size());
  Tris tet = triangles_of(reeb::test::tetrahedron());
  two.points.push_back(Vec3(9, 9, 9));  // unreferenced
  for (const auto& p : tet.points) two.points.push_back(p + Vec3(5, 0, 0));
  for (const auto& f : tet.faces) two.faces.push_back({f[0] + base + 1, f[1] + base + 1, f[2] + base + 1});
  LoadParams keep;
  keep.repair = false;
  check_same_as_add_face(two, "two_components_isolated", keep);
  check_same_as_add_face(two, "two_components");
}

TEST_CASE("load_mesh connectivity equals add_face after repairs", "[mesh][io]") {
  // Flipped faces are re-oriented before the build.
  Tris flipped = triangles_of(reeb::test::torus(2, 0.5, 16, 8));
  for (std::size_t f = 0; f < flipped.faces.size(); f += 5) std::swap(flipped.faces[f][1], flipped.faces[f][2]);
  check_same_as_add_face(flipped, "torus_flipped");
  // A bow-tie split into one vertex per fan.
  Tris bowtie{{Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(-1, 0, 0), Vec3(-1, -1, 0)}, {{0, 1, 2}, {0, 3, 4}}};
  LoadParams split;
  split.split_nonmanifold_vertices = true;
  check_same_as_add_face(bowtie, "bowtie_split", split);
}

TEST_CASE("load_mesh connectivity equals add_face on real meshes", "[mesh][io][data]") {
  REEB_REQUIRE_SHARED_DATA(data);
  for (const std::string rel : {"cgal/hand.off", "cgal/homer.off", "cgal/eight.off", "psb/off/1.off",
                                "psb/off/341.off", "anim/horse-gallop/0001.obj", "cgal/elk.off"}) {
    const std::string path = data + "/" + rel;
    if (!fs::exists(path)) {
      WARN("absent: " << path);
      continue;
    }
    INFO(rel);
    const Mesh m = load_mesh(path);
    CHECK(differences(m, replay_add_face(m)) == 0);
  }
}

TEST_CASE("load_mesh on large meshes (vertex-fan check beside the assembly) equals the small-mesh path",
          "[mesh][io]") {
  // >= 16384 faces: load_mesh checks the vertex fans on a helper thread while
  // it assembles the mesh, and assembles again when bow-ties were split.
  Tris two = triangles_of(reeb::test::torus(2, 0.5, 64, 64));  // 8192 faces
  const int base = static_cast<int>(two.points.size());
  Tris second = triangles_of(reeb::test::torus(2, 0.5, 64, 64));
  for (const auto& p : second.points) two.points.push_back(p + Vec3(4, 0, 0));
  for (auto f : second.faces) {
    for (int& v : f) v = v == 0 ? 0 : v + base;  // the second torus's vertex 0 is the first's: a bow-tie
    two.faces.push_back(f);
  }
  REQUIRE(two.faces.size() >= 16384);
  check_same_as_add_face(triangles_of(reeb::test::torus(2, 0.5, 128, 72)), "large_torus");  // 18432 faces
  const std::string path = (fs::path(reeb::test::scratch_dir("io_connectivity")) / "large_bowtie.off").string();
  reeb::test::write_text(path, to_off(two));
  CHECK_THROWS_WITH(load_mesh(path), Catch::Contains("non-manifold vertex 0"));
  LoadParams split;
  split.split_nonmanifold_vertices = true;
  LoadReport rep;
  const Mesh m = load_mesh(path, &rep, split);
  CHECK(rep.split_vertices == 1);
  CHECK(rep.removed_vertices == 1);  // the second torus's own vertex 0
  REQUIRE(rep.repairs.size() == 2);
  CHECK(rep.repairs[0].rfind("split 1 non-manifold vertex", 0) == 0);
  CHECK(rep.repairs[1] == "removed 1 unreferenced vertex");
  CHECK(m.n_vertices() == two.points.size());
  CHECK(m.n_faces() == two.faces.size());
  CHECK(differences(m, replay_add_face(m)) == 0);
  // The split mesh is two closed tori: every vertex has one fan.
  for (auto v : m.vertices()) CHECK_FALSE(m.is_boundary(v));
}
