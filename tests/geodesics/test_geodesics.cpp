#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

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
