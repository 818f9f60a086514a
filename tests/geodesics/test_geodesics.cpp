#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "reeb/geodesics/geodesics.h"
#include "reeb/mesh/errors.h"
#include "test_support.h"

using namespace reeb;
using namespace reeb::geodesics;

namespace {

// Mean relative error of a distance field against exact distances, over the
// vertices farther than `min_dist` from the source (relative error is
// meaningless at the source itself).
template <class Exact>
double mean_relative_error(const Mesh& m, const std::vector<double>& d, Exact exact, double min_dist) {
  double sum = 0;
  int n = 0;
  for (auto v : m.vertices()) {
    const double e = exact(m.point(v));
    if (e < min_dist) continue;
    sum += std::abs(d[v.idx()] - e) / e;
    ++n;
  }
  return sum / n;
}

GeodesicParams with(Method m) {
  GeodesicParams p;
  p.method = m;
  return p;
}

}  // namespace

TEST_CASE("geodesics: flat grid against Euclidean distances", "[geodesics]") {
  Mesh m = test::grid(101, 101);  // 10201 vertices
  REQUIRE(m.n_vertices() >= 10000);
  const VertexHandle src(50 * 101 + 50);  // centre
  const Vec3 c = m.point(src);
  auto exact = [&](const Vec3& p) { return (p - c).norm(); };
  const auto dj = geodesic_distance(m, {src}, with(Method::dijkstra));
  const auto fm = geodesic_distance(m, {src}, with(Method::fast_marching));
  const double ej = mean_relative_error(m, dj.distance, exact, 0.05);
  const double ef = mean_relative_error(m, fm.distance, exact, 0.05);
  WARN("grid 101x101: mean relative error dijkstra " << ej << ", fast marching " << ef);
  CHECK(ef < 0.01);
  CHECK(ef < ej);
  for (auto v : m.vertices()) {
    CHECK(dj.nearest_source[v.idx()] == 0);
    CHECK(dj.distance[v.idx()] >= exact(m.point(v)) - 1e-12);  // edge paths are never shorter
  }
}

TEST_CASE("geodesics: sphere against great-circle distances", "[geodesics]") {
  Mesh m = test::icosphere(5);  // 10242 vertices
  REQUIRE(m.n_vertices() >= 10000);
  const VertexHandle src(0);
  const Vec3 s = m.point(src).normalized();
  auto exact = [&](const Vec3& p) { return std::acos(std::clamp(p.normalized() | s, -1.0, 1.0)); };
  const auto dj = geodesic_distance(m, {src}, with(Method::dijkstra));
  const auto fm = geodesic_distance(m, {src}, with(Method::fast_marching));
  const double ej = mean_relative_error(m, dj.distance, exact, 0.05);
  const double ef = mean_relative_error(m, fm.distance, exact, 0.05);
  WARN("icosphere(5): mean relative error dijkstra " << ej << ", fast marching " << ef);
  CHECK(ef < 0.01);
  CHECK(ef < ej);
}

TEST_CASE("geodesics: obtuse triangles (sheared grid) stay below 1 % with fast marching", "[geodesics]") {
  Mesh m = test::grid(101, 101);
  for (auto v : m.vertices()) {  // shift every other row by half a cell: every triangle gets a 117 degree angle
    Vec3 p = m.point(v);
    if ((v.idx() / 101) % 2) p[0] += 0.005;
    m.set_point(v, p);
  }
  const VertexHandle src(50 * 101 + 50);
  const Vec3 c = m.point(src);
  auto exact = [&](const Vec3& p) { return (p - c).norm(); };
  const double ef = mean_relative_error(m, geodesic_distance(m, {src}, with(Method::fast_marching)).distance, exact, 0.05);
  const double ej = mean_relative_error(m, geodesic_distance(m, {src}, with(Method::dijkstra)).distance, exact, 0.05);
  WARN("sheared grid: mean relative error dijkstra " << ej << ", fast marching " << ef);
  CHECK(ef < 0.01);
}

TEST_CASE("geodesics: multi-source, nearest source, radius bound, reuse", "[geodesics]") {
  Mesh m = test::grid(51, 51);
  const int a = 10 * 51 + 10, b = 40 * 51 + 40;
  for (auto method : {Method::dijkstra, Method::fast_marching}) {
    GeodesicSolver solver(m, with(method));
    solver.solve({a});
    const std::vector<double> da = solver.distances();
    solver.solve({b});
    const std::vector<double> db = solver.distances();
    solver.solve({a, b});
    for (auto v : m.vertices()) {
      const int i = v.idx();
      // Label = the nearer source under the method's own metric (first order near the bisector).
      if (std::abs(da[i] - db[i]) > 0.02) CHECK(solver.nearest_sources()[i] == (da[i] < db[i] ? 0 : 1));
      // Fast marching never mixes two fronts in a triangle: slightly above the min near the bisector.
      if (std::abs(da[i] - db[i]) > 0.02) CHECK(solver.distances()[i] == Approx(std::min(da[i], db[i])).epsilon(1e-3));
    }
    // Bounded search: only vertices within the radius, every one of them.
    solver.solve({a}, 0.1);
    int inside = 0;
    for (auto v : m.vertices()) {
      const double d = solver.distances()[v.idx()];
      if (std::isinf(d)) {
        CHECK(solver.nearest_sources()[v.idx()] == -1);
      } else {
        CHECK(d <= 0.1);
        ++inside;
      }
    }
    CHECK(inside == static_cast<int>(solver.reached().size()));
    CHECK(inside > 50);
    CHECK(inside < 200);
    // A second search on the same solver forgets the first.
    solver.solve({b}, 0.05);
    CHECK(std::isinf(solver.distances()[a]));
    CHECK(solver.distances()[b] == 0);
    for (std::size_t i = 1; i < solver.reached().size(); ++i)
      CHECK(solver.distances()[solver.reached()[i]] >= solver.distances()[solver.reached()[i - 1]] - 1e-12);
  }
}

TEST_CASE("geodesics: custom edge metric uses Dijkstra with those lengths", "[geodesics]") {
  Mesh m = test::grid(11, 11);
  GeodesicParams p;
  p.method = Method::fast_marching;
  p.edge_length = [](const Mesh&, HalfedgeHandle) { return 1.0; };  // hop count
  GeodesicSolver solver(m, p);
  CHECK(solver.method() == Method::dijkstra);
  solver.solve({0});
  CHECK(solver.distances()[120] == 10.0);  // opposite corner: 10 diagonal hops
  p.edge_length = [](const Mesh&, HalfedgeHandle) { return -1.0; };
  CHECK_THROWS_AS(GeodesicSolver(m, p), InvalidInputError);
}

TEST_CASE("geodesics: diameter of a sphere and of separate components", "[geodesics]") {
  Mesh m = test::icosphere(4, 2.0);
  GeodesicSolver solver(m);
  const auto d = approximate_diameters(m, solver);
  REQUIRE(d.components.size() == 1);
  CHECK(d.components[0].length == Approx(2 * M_PI).epsilon(0.03));
  CHECK((m.point(VertexHandle(d.components[0].v1)) + m.point(VertexHandle(d.components[0].v2))).norm() < 0.2);
  CHECK(d.f1[d.components[0].v1] == 0);
  CHECK(d.f2[d.components[0].v2] == 0);
}

TEST_CASE("geodesics: the search orders of f1 and f2 are permutations of each component, nearly sorted", "[geodesics]") {
  // Two spheres: two components; threads 1 and 2 give the same orders.
  Mesh m = test::icosphere(4, 2.0);
  Mesh small = test::icosphere(2, 0.5);
  std::vector<VertexHandle> map;
  for (auto v : small.vertices()) map.push_back(m.add_vertex(small.point(v) + Vec3(10, 0, 0)));
  for (auto f : small.faces()) {
    std::vector<VertexHandle> fv;
    for (auto v : small.fv_range(f)) fv.push_back(map[v.idx()]);
    m.add_face(fv);
  }
  GeodesicSolver s1(m), s2(m);
  const auto a = approximate_diameters(m, s1, 1);
  const auto b = approximate_diameters(m, s2, 2);
  REQUIRE(a.components.size() == 2);
  REQUIRE(a.f1_order.size() == 2);
  REQUIRE(a.f2_order.size() == 2);
  for (std::size_t c = 0; c < 2; ++c) {
    CHECK(a.f1_order[c] == b.f1_order[c]);
    CHECK(a.f2_order[c] == b.f2_order[c]);
    for (const auto* order : {&a.f1_order[c], &a.f2_order[c]}) {
      std::vector<int> sorted = *order;
      std::sort(sorted.begin(), sorted.end());
      CHECK(sorted == a.components[c].vertices);
    }
    // The first vertex frozen is the source, and the sequence climbs overall.
    CHECK(a.f1_order[c].front() == a.components[c].v1);
    CHECK(a.f2_order[c].front() == a.components[c].v2);
    std::size_t descents = 0;
    for (std::size_t i = 1; i < a.f1_order[c].size(); ++i)
      if (a.f1[a.f1_order[c][i]] < a.f1[a.f1_order[c][i - 1]]) ++descents;
    CHECK(descents * 20 < a.f1_order[c].size());
  }
}

TEST_CASE("geodesics: bad input throws", "[geodesics]") {
  Mesh m = test::tetrahedron();
  CHECK_THROWS_AS(geodesic_distance(m, {VertexHandle(17)}), InvalidInputError);
  GeodesicSolver solver(m);
  CHECK_THROWS_AS(solver.solve({-1}), InvalidInputError);
  CHECK_THROWS_AS(solver.solve({0}, -2.0), InvalidInputError);
  Mesh bad = test::tetrahedron();
  bad.set_point(VertexHandle(0), Vec3(std::numeric_limits<double>::infinity(), 0, 0));
  CHECK_THROWS_AS(GeodesicSolver(bad), InvalidInputError);
}

TEST_CASE("geodesics: the adjacency lists each vertex's ring counter-clockwise with both faces' third vertices",
          "[geodesics]") {
  // The solver derives the third vertices from the ring (faces are
  // triangles); here they are checked against the halfedges themselves, on
  // closed meshes, on an open grid (boundary sides are -1), around a deleted
  // vertex (a hole; the deleted vertex has an empty range) and with a metric.
  Mesh open = test::grid(7, 5);
  Mesh holed = test::icosphere(2);
  holed.request_face_status();
  holed.request_edge_status();
  holed.request_vertex_status();
  holed.delete_vertex(VertexHandle(5));
  Mesh torus = test::torus(2.0, 0.6, 12, 8);
  GeodesicParams metric;
  metric.edge_length = [](const Mesh&, HalfedgeHandle h) { return 1.0 + 0.01 * (h.idx() % 7); };
  for (Mesh* m : {&open, &holed, &torus}) {
    for (const GeodesicParams& p : {GeodesicParams{}, metric}) {
      const GeodesicSolver s(*m, p);
      REQUIRE(s.num_vertices() == static_cast<int>(m->n_vertices()));
      int k = 0;
      for (int v = 0; v < s.num_vertices(); ++v) {
        REQUIRE(s.begin(v) == k);
        const VertexHandle vh(v);
        if (m->status(vh).deleted()) {
          CHECK(s.end(v) == k);
          continue;
        }
        for (auto h : m->voh_ccw_range(vh)) {
          const auto o = m->opposite_halfedge_handle(h);
          CHECK(s.neighbor(k) == m->to_vertex_handle(h).idx());
          CHECK(s.left_vertex(k) == (m->is_boundary(h) ? -1 : m->to_vertex_handle(m->next_halfedge_handle(h)).idx()));
          CHECK(s.right_vertex(k) == (m->is_boundary(o) ? -1 : m->to_vertex_handle(m->next_halfedge_handle(o)).idx()));
          const double l = p.edge_length ? p.edge_length(*m, h) : (m->point(m->to_vertex_handle(h)) - m->point(vh)).norm();
          CHECK(s.edge_length(k) == l);  // bit-identical
          ++k;
        }
        CHECK(s.end(v) == k);
      }
    }
  }
}

TEST_CASE("geodesics: searches pop by distance then by vertex index", "[geodesics]") {
  // Unit edge lengths on a unit grid: distances are hop counts, so most of
  // them tie exactly; the heap must still pop by (distance, index), which
  // fixes the freeze order (reached()) and with it every later tie-break.
  Mesh m = test::grid(12, 9, 11.0, 8.0);
  GeodesicParams hops;
  hops.edge_length = [](const Mesh&, HalfedgeHandle) { return 1.0; };
  GeodesicSolver s(m, hops);
  s.solve({57, 5, 0, 17});
  const auto& r = s.reached();
  const auto& d = s.distances();
  REQUIRE(r.size() == m.n_vertices());
  CHECK(std::vector<int>(r.begin(), r.begin() + 4) == std::vector<int>{0, 5, 17, 57});
  int ties = 0;
  for (std::size_t i = 1; i < r.size(); ++i) {
    CHECK((d[r[i - 1]] < d[r[i]] || (d[r[i - 1]] == d[r[i]] && r[i - 1] < r[i])));
    ties += d[r[i - 1]] == d[r[i]];
  }
  CHECK(ties > static_cast<int>(r.size()) / 2);
  // Fast marching freezes the sources first, in index order, at distance 0.
  GeodesicSolver f(m);
  f.solve({57, 5, 0, 17});
  CHECK(std::vector<int>(f.reached().begin(), f.reached().begin() + 4) == std::vector<int>{0, 5, 17, 57});
}
