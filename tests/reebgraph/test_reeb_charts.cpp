// Item 4 with exact charts: every chart (the preimage of its arc, the surface
// cut along the critical contours) has the topology of its arc type, and the
// chart areas partition the surface area.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <string>

#include "reeb/mesh/errors.h"
#include "reeb/mesh/io.h"
#include "reeb/morse/morse.h"
#include "reeb/reebgraph/reeb_charts.h"
#include "reeb/reebgraph/reeb_graph.h"
#include "reeb/shapes/shapes.h"
#include "reeb_test_util.h"
#include "test_support.h"

using namespace reeb;
using namespace reeb::reebgraph;

namespace {

double face_area(const Mesh& m, FaceHandle fh) {
  auto h = m.halfedge_handle(fh);
  const Vec3 a = m.point(m.from_vertex_handle(h)), b = m.point(m.to_vertex_handle(h)),
             c = m.point(m.to_vertex_handle(m.next_halfedge_handle(h)));
  return 0.5 * ((b - a) % (c - a)).norm();
}

struct Stats {
  int charts = 0, empty = 0, bad = 0;
  double area_rel_err = 0;
};
Stats g_total;

// Expected: a whole sphere (min -> max) has no boundary (chi 2), a disk one
// loop (chi 1), an annulus two (chi 0); all of genus 0. Zero-length arcs
// (unfolded degenerate saddles, both ends at one vertex) have no piece.
Stats check_exact(const Mesh& m, const std::vector<double>& f, const ReebGraph& g, bool polygons = false) {
  const auto ch = compute_reeb_charts(m, f, g);
  REQUIRE(ch.charts.size() == g.arcs.size());
  Stats st;
  double area = 0, chart_area = 0;
  for (auto fh : m.faces()) area += face_area(m, fh);
  for (auto& a : g.arcs) {
    const auto& t = ch.charts[a.id];
    chart_area += t.area;
    ++st.charts;
    if (g.nodes[a.from].vertex == g.nodes[a.to].vertex) {
      CHECK(t.faces == 0);
      ++st.empty;
      continue;
    }
    CHECK(t.faces > 0);
    const bool from_min = g.nodes[a.from].type == NodeType::minimum;
    const bool to_max = g.nodes[a.to].type == NodeType::maximum;
    const int loops = from_min && to_max ? 0 : a.chart == ChartType::disk ? 1 : 2;
    if (t.boundary_loops != loops || t.euler != 2 - loops || t.genus != 0) {
      ++st.bad;
      UNSCOPED_INFO("arc " << a.id << " " << to_string(g.nodes[a.from].type) << "->" << to_string(g.nodes[a.to].type)
                           << ": pieces " << t.faces << " chi " << t.euler << " loops " << t.boundary_loops);
    }
  }
  st.area_rel_err = std::abs(chart_area - area) / area;
  CHECK(st.area_rel_err <= 1e-9);
  CHECK(st.bad == 0);
  if (polygons) {  // piece polygons (clipping) against the piece areas (closed form)
    int bad_poly = 0;
    for (auto fh : m.faces()) {
      const double A = face_area(m, fh);
      for (int j = 0; j < ch.pieces(fh.idx()); ++j) {
        const auto poly = piece_polygon(m, f, ch, fh.idx(), j);
        double w = 0;  // twice the area in the (w1, w2) plane
        for (int i = 0; i < poly.size; ++i) {
          const auto& p = poly.weight[i];
          const auto& q = poly.weight[(i + 1) % poly.size];
          w += p[1] * q[2] - q[1] * p[2];
        }
        if (std::abs(A * std::abs(w) - ch.piece_area[ch.face_offset[fh.idx()] + j]) > 1e-9 * A) ++bad_poly;
      }
    }
    CHECK(bad_poly == 0);
  }
  g_total.charts += st.charts;
  g_total.empty += st.empty;
  g_total.bad += st.bad;
  g_total.area_rel_err = std::max(g_total.area_rel_err, st.area_rel_err);
  return st;
}

Stats check_f(Mesh& m, const std::vector<double>& f, bool polygons = false) {
  const auto g = compute_reeb_graph(m, f);
  return check_exact(m, f, g, polygons);
}

}  // namespace

TEST_CASE("reeb charts: tiny and smooth meshes", "[reebgraph][charts]") {
  Mesh tet = test::tetrahedron();
  check_f(tet, test::random_height(tet, 1), true);
  Mesh cube = test::cube();
  for (unsigned s = 0; s < 10; ++s) check_f(cube, test::random_permutation(cube, s), true);
  Mesh ico = test::icosphere(3);
  for (unsigned s = 0; s < 5; ++s) check_f(ico, test::random_height(ico, s), true);
  // The 64 x 24 torus with random heights: 1-2 of 4 whole-face charts were wrong.
  Mesh t = test::torus(2.0, 0.7, 64, 24);
  for (unsigned s = 0; s < 5; ++s) check_f(t, test::random_height(t, s), true);
  Mesh t2 = test::torus(2.0, 0.7, 10, 6);
  for (unsigned s = 0; s < 6; ++s) check_f(t2, test::random_permutation(t2, s), true);
}

TEST_CASE("reeb charts: degenerate saddles (random permutations) and genus 0..10", "[reebgraph][charts]") {
  for (int genus = 0; genus <= 2; ++genus) {
    Mesh m = test::genus_plate(genus, 1, 0.1, 7);
    for (unsigned s = 0; s < 4; ++s) check_f(m, test::random_permutation(m, 100 + s), true);
  }
  for (int genus = 0; genus <= 10; ++genus) {
    Mesh m = test::genus_plate(genus, 3, 0.2, 3 + genus);
    INFO("genus " << genus);
    check_f(m, test::random_height(m, genus));
    check_f(m, test::random_permutation(m, genus));
  }
}

TEST_CASE("reeb charts: ties in f (symbolic perturbation by index)", "[reebgraph][charts]") {
  Mesh t = test::torus(2.0, 0.7, 16, 8);
  std::vector<double> f(t.n_vertices());
  for (auto v : t.vertices()) f[v.idx()] = std::round(4 * t.point(v)[0]) / 4;  // many equal values
  const auto st = check_f(t, f, true);
  CHECK(st.charts > 0);
}

TEST_CASE("reeb charts: several components and bad input", "[reebgraph][charts]") {
  Mesh m = test::sphere_and_torus();
  auto f = test::random_height(m, 5);
  const auto g = compute_reeb_graph(m, f);
  check_exact(m, f, g, true);
  std::vector<double> shorter(f.begin(), f.end() - 1);
  CHECK_THROWS_AS(compute_reeb_charts(m, shorter, g), InvalidInputError);
  Mesh other = test::icosphere(2);
  CHECK_THROWS_AS(compute_reeb_charts(other, test::random_height(other, 1), g), InvalidInputError);
  const auto ch = compute_reeb_charts(m, f, g);
  CHECK_THROWS_AS(chart_group_topology(m, g, ch, std::vector<int>(2, 0), 1), InvalidInputError);
  // The union of all charts of a component is the closed component itself.
  std::vector<int> grp(g.arcs.size());
  for (auto& a : g.arcs) grp[a.id] = g.nodes[a.from].component;
  const auto comp = chart_group_topology(m, g, ch, grp, g.components);
  REQUIRE(comp.size() == 2);
  const int n_sphere = int(test::icosphere(1).n_vertices());  // the sphere's vertices come first
  int sphere = -1;
  for (auto& n : g.nodes)
    if (n.vertex < n_sphere) sphere = n.component;
  REQUIRE(sphere >= 0);
  for (int c = 0; c < 2; ++c) {
    CHECK(comp[c].boundary_loops == 0);
    CHECK(comp[c].genus == (c == sphere ? 0 : 1));
  }
}

TEST_CASE("reeb charts: every chart of the CGAL meshes (flood height and the morse module's f)",
          "[reebgraph][charts]") {
  REEB_REQUIRE_SHARED_DATA(data);
  for (const char* name : {"hand", "eight", "elk", "knot1", "double-torus-example", "dino", "cactus", "homer", "spool"}) {
    Mesh m = load_mesh(data + "/cgal/" + name + ".off");
    INFO(name);
    check_f(m, test::flood(m, test::random_height(m, 9)), std::string(name) == "hand");
    const auto morse = morse::compute_morse_function(m);
    const auto st = check_f(m, morse.f);
    WARN(name << " (morse f): " << st.charts << " charts, " << st.empty << " zero-length, " << st.bad
              << " wrong, area error " << st.area_rel_err);
  }
}

TEST_CASE("reeb charts: every chart of the PSB meshes (morse f and a raw height)", "[reebgraph][charts][slow]") {
  REEB_REQUIRE_SHARED_DATA(data);
  int meshes = 0;
  for (auto& entry : std::filesystem::directory_iterator(data + "/psb/off")) {
    Mesh m = load_mesh(entry.path().string());
    INFO(entry.path().string());
    check_f(m, test::random_height(m, 4));
    const auto morse = morse::compute_morse_function(m);
    check_f(m, morse.f);
    ++meshes;
  }
  CHECK(meshes == 38);
}

TEST_CASE("reeb charts: generated genus 0..10 shapes and posed characters (morse f)", "[reebgraph][charts][shapes]") {
  for (int genus = 0; genus <= 10; ++genus) {
    shapes::ShapeParams p;
    p.kind = shapes::Kind::genus;
    p.genus = genus;
    auto s = shapes::generate_shape(p);
    INFO("genus " << genus << ", " << s.mesh.n_vertices() << " vertices");
    const auto morse = morse::compute_morse_function(s.mesh);
    check_f(s.mesh, morse.f);
    check_f(s.mesh, test::flood(s.mesh, test::random_height(s.mesh, 3)));
  }
  for (auto kind : {shapes::Kind::hand, shapes::Kind::humanoid, shapes::Kind::quadruped}) {
    shapes::ShapeParams p;
    p.kind = kind;
    p.random_pose = 7;
    auto s = shapes::generate_shape(p);
    INFO(shapes::kind_name(kind));
    const auto morse = morse::compute_morse_function(s.mesh);
    check_f(s.mesh, morse.f);
  }
}

TEST_CASE("reeb charts: summary", "[reebgraph][charts][!mayfail]") {
  // Printed after the cases above when run together (catch runs in declaration order).
  WARN("exact charts checked: " << g_total.charts << " charts, " << g_total.empty << " zero-length arcs without pieces, "
                                << g_total.bad << " with the wrong topology, max area error " << g_total.area_rel_err);
}
