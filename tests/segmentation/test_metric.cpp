#include <catch2/catch.hpp>

#include <cmath>

#include "reeb/geodesics/geodesics.h"
#include "reeb/mesh/attributes.h"
#include "reeb/mesh/curvature.h"
#include "reeb/mesh/errors.h"
#include "reeb/morse/morse.h"
#include "reeb/segmentation/metric.h"
#include "test_support.h"

using namespace reeb;
using namespace reeb::segmentation;

namespace {

double edge_len(const Mesh& m, EdgeHandle e) {
  auto h = m.halfedge_handle(e, 0);
  return (m.point(m.from_vertex_handle(h)) - m.point(m.to_vertex_handle(h))).norm();
}

}  // namespace

TEST_CASE("metric: eq. 8.1 weights by hand", "[segmentation][metric]") {
  Mesh m = test::grid(3, 3, 2.0, 2.0);
  const int nv = static_cast<int>(m.n_vertices());
  double mean_len = 0;
  for (auto e : m.edges()) mean_len += edge_len(m, e);
  mean_len /= m.n_edges();

  SECTION("constant curvature: the Euclidean length over the mean edge length") {
    std::vector<double> k(nv, -0.5);
    auto w = curvature_edge_weights(m, k);
    for (auto e : m.edges()) CHECK(w[e.idx()] == Approx(edge_len(m, e) / mean_len));
  }
  SECTION("the curvature term only where both ends are concave") {
    std::vector<double> k(nv);
    for (auto v : m.vertices()) k[v.idx()] = m.point(v)[0] - 1.0;  // x in {0,1,2} -> -1, 0, 1
    double mean_dk = 0;
    for (auto e : m.edges()) {
      auto h = m.halfedge_handle(e, 0);
      mean_dk += std::abs(k[m.from_vertex_handle(h).idx()] - k[m.to_vertex_handle(h).idx()]);
    }
    mean_dk /= m.n_edges();
    REQUIRE(mean_dk > 0);
    // Make one x = 0 vertex less concave so that a concave-concave edge has a difference.
    auto w0 = curvature_edge_weights(m, k);
    for (auto e : m.edges()) CHECK(w0[e.idx()] == Approx(edge_len(m, e) / mean_len));  // no concave pair differs
    VertexHandle corner;
    for (auto v : m.vertices())
      if (m.point(v)[0] == 0 && m.point(v)[1] == 0) corner = v;
    k[corner.idx()] = -0.2;
    mean_dk = 0;
    for (auto e : m.edges()) {
      auto h = m.halfedge_handle(e, 0);
      mean_dk += std::abs(k[m.from_vertex_handle(h).idx()] - k[m.to_vertex_handle(h).idx()]);
    }
    mean_dk /= m.n_edges();
    CurvatureMetricParams p;
    p.omega0 = 0.05;
    auto w = curvature_edge_weights(m, k, p);
    auto hook = curvature_edge_length(m, k, p);
    int weighted = 0;
    for (auto e : m.edges()) {
      auto h = m.halfedge_handle(e, 0);
      const int a = m.from_vertex_handle(h).idx(), b = m.to_vertex_handle(h).idx();
      double expected = edge_len(m, e) / mean_len;
      if (k[a] < 0 && k[b] < 0) expected += 0.05 * std::abs(k[a] - k[b]) / mean_dk;
      if (k[a] < 0 && k[b] < 0 && k[a] != k[b]) ++weighted;
      CHECK(w[e.idx()] == Approx(expected));
      CHECK(hook(m, h) == Approx(expected));
      CHECK(hook(m, m.halfedge_handle(e, 1)) == Approx(expected));
    }
    CHECK(weighted == 1);  // corner - (0,1): the only concave edge with a difference
  }
  SECTION("bad input throws") {
    CHECK_THROWS_AS(curvature_edge_weights(m, std::vector<double>(2, 0.0)), InvalidInputError);
    std::vector<double> k(nv, 0.0);
    k[0] = std::nan("");
    CHECK_THROWS_AS(curvature_edge_weights(m, k), InvalidInputError);
    CurvatureMetricParams p;
    p.omega0 = -1;
    CHECK_THROWS_AS(curvature_edge_weights(m, std::vector<double>(nv, 0.0), p), InvalidInputError);
  }
}

TEST_CASE("metric: morse f_I through the hook", "[segmentation][metric][morse]") {
  // A scaled Euclidean hook must give the same normalized f_I as plain Dijkstra;
  // the curvature hook a different one on a shape with a concave waist.
  Mesh m = test::icosphere(3);
  for (auto v : m.vertices()) {
    Vec3 p = m.point(v);
    const double z = 2 * p[2];
    const double s = 1 - 0.6 * std::exp(-z * z / 0.3);
    m.set_point(v, Vec3(p[0] * s, p[1] * s, z));
  }
  morse::MorseParams plain;
  plain.method = geodesics::Method::dijkstra;
  Mesh a = m;
  const auto ra = morse::compute_morse_function(a, plain);

  morse::MorseParams scaled = plain;
  scaled.initial_edge_length = [](const Mesh& mesh, HalfedgeHandle h) {
    return 3.0 * (mesh.point(mesh.to_vertex_handle(h)) - mesh.point(mesh.from_vertex_handle(h))).norm();
  };
  Mesh b = m;
  const auto rb = morse::compute_morse_function(b, scaled);
  REQUIRE(ra.features.size() == rb.features.size());
  for (std::size_t v = 0; v < m.n_vertices(); ++v) CHECK(rb.f_initial[v] == Approx(ra.f_initial[v]).margin(1e-9));

  compute_curvature(m);
  auto ci = require(m, attr::curvature_index);
  std::vector<double> k(m.n_vertices());
  int concave = 0;
  for (auto v : m.vertices()) {
    k[v.idx()] = ci[v];
    concave += ci[v] < 0;
  }
  REQUIRE(concave > 20);
  CurvatureMetricParams strong;
  strong.omega0 = 5.0;
  morse::MorseParams curved = plain;
  curved.initial_edge_length = curvature_edge_length(m, k, strong);
  Mesh c = m;
  const auto rc = morse::compute_morse_function(c, curved);
  REQUIRE(rc.features.size() == ra.features.size());
  double diff = 0;
  for (std::size_t v = 0; v < m.n_vertices(); ++v) diff = std::max(diff, std::abs(rc.f_initial[v] - ra.f_initial[v]));
  CHECK(diff > 1e-3);  // crossing the concave waist costs more
}
