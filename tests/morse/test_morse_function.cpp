#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "reeb/mesh/attributes.h"
#include "reeb/mesh/errors.h"
#include "reeb/morse/morse.h"
#include "test_support.h"

using namespace reeb;
using namespace reeb::morse;

namespace {

int euler(const Mesh& m) {
  return static_cast<int>(m.n_vertices()) - static_cast<int>(m.n_edges()) + static_cast<int>(m.n_faces());
}

// Checks the properties that must hold after the flood on a closed mesh with
// `components` components; returns the number of maxima that are not features.
int check_flood(Mesh& m, const MorseResult& r, int components) {
  const int nv = static_cast<int>(m.n_vertices());
  REQUIRE(static_cast<int>(r.components.size()) == components);
  CHECK(r.critical.minima == components);
  CHECK(r.critical.minima - r.critical.saddles + r.critical.maxima == euler(m));
  // f is injective: order is a permutation and f = order / N.
  std::vector<char> seen(nv, 0);
  for (int v = 0; v < nv; ++v) {
    REQUIRE(r.order[v] >= 0);
    REQUIRE(r.order[v] < nv);
    CHECK_FALSE(seen[r.order[v]]);
    seen[r.order[v]] = 1;
    CHECK(r.f[v] == Approx(static_cast<double>(r.order[v]) / nv));
    CHECK(r.f_initial[v] >= 0.0);
    CHECK(r.f_initial[v] <= 1.0);
  }
  // Each component's minimum is the only vertex without a lower neighbour.
  for (const auto& c : r.components) CHECK(r.critical.type[c.minimum] == CriticalType::minimum);
  // Properties.
  auto crit = require(m, attr::morse_critical);
  auto feat = require(m, attr::morse_feature);
  auto fp = require(m, attr::morse_f);
  auto fi = require(m, attr::morse_f_initial);
  auto ord = require(m, attr::morse_order);
  auto mult = require(m, attr::morse_saddle_multiplicity);
  int not_features = 0;
  int nfeat = 0;
  for (auto v : m.vertices()) {
    CHECK(crit[v] == static_cast<int>(r.critical.type[v.idx()]));
    CHECK(fp[v] == r.f[v.idx()]);
    CHECK(fi[v] == r.f_initial[v.idx()]);
    CHECK(ord[v] == r.order[v.idx()]);
    CHECK(mult[v] == r.critical.multiplicity[v.idx()]);
    nfeat += feat[v];
    if (r.critical.type[v.idx()] == CriticalType::maximum && !feat[v]) ++not_features;
  }
  CHECK(nfeat == static_cast<int>(r.features.size()));
  return not_features;
}

}  // namespace

TEST_CASE("morse function: sphere has exactly 2 features, antipodal", "[morse]") {
  Mesh m = test::icosphere(4);
  for (auto method : {geodesics::Method::dijkstra, geodesics::Method::fast_marching}) {
    MorseParams p;
    p.method = method;
    const MorseResult r = compute_morse_function(m, p);
    REQUIRE(r.features.size() == 2);
    const Vec3 a = m.point(r.features[0]), b = m.point(r.features[1]);
    CHECK((a + b).norm() < 0.1);  // antipodal on the unit sphere
    // Polyhedral paths on a coarse icosphere are a little shorter than great circles.
    CHECK(r.diameter == Approx(M_PI).epsilon(0.05));
    CHECK(check_flood(m, r, 1) == 0);
    CHECK(r.critical.maxima == 2);
    CHECK(r.critical.saddles == 1);
  }
}

TEST_CASE("morse function: torus and several components", "[morse]") {
  Mesh m = test::torus(2.0, 0.6, 40, 16);
  test::append(m, test::icosphere(3, 1.0, Vec3(10, 0, 0)));
  test::append(m, test::icosphere(2, 3.0, Vec3(-20, 0, 0)));
  const MorseResult r = compute_morse_function(m);
  CHECK(check_flood(m, r, 3) == 0);
  for (const auto& c : r.components) CHECK(c.features.size() >= 2);
  // The two spheres: 2 features each, at their own scale.
  CHECK(r.components[1].features.size() == 2);
  CHECK(r.components[2].features.size() == 2);
  CHECK(r.components[2].diameter.length == Approx(3 * M_PI).epsilon(0.06));  // coarse icosphere(2)
  CHECK(r.components[1].diameter.length == Approx(M_PI).epsilon(0.06));
  CHECK(r.diameter == r.components[2].diameter.length);
}

TEST_CASE("morse function: a component's flood order does not depend on other components", "[morse]") {
  // One component: the flood ranks (f_I, index) from the f_I search's freeze
  // order and pops a bitmap of ranks; with a second component it uses the
  // heap. Within a component both must pop in the same order.
  Mesh alone = test::torus(2.0, 0.6, 60, 24);
  Mesh with = alone;
  test::append(with, test::icosphere(3, 1.0, Vec3(10, 0, 0)));
  const MorseResult a = compute_morse_function(alone);
  const MorseResult b = compute_morse_function(with);
  REQUIRE(a.components.size() == 1);
  REQUIRE(b.components.size() == 2);
  const int n = static_cast<int>(alone.n_vertices());
  REQUIRE(a.features.size() == b.components[0].features.size());
  for (int v = 0; v < n; ++v) REQUIRE(a.f_initial[v] == b.f_initial[v]);
  std::vector<int> by_a(n), by_b;
  for (int v = 0; v < n; ++v) by_a[a.order[v]] = v;
  std::vector<std::pair<int, int>> ranked;
  for (int v = 0; v < n; ++v) ranked.emplace_back(b.order[v], v);
  std::sort(ranked.begin(), ranked.end());
  for (const auto& p : ranked) by_b.push_back(p.second);
  CHECK(by_a == by_b);
}

TEST_CASE("morse function: tau = 0 is the literal method and keeps every extremum", "[morse]") {
  Mesh m = test::icosphere(3);
  MorseParams p;
  p.persistence = 0;
  const MorseResult r = compute_morse_function(m, p);
  for (const auto& c : r.components) {
    CHECK(c.f1_kept == c.f1_extrema);
    CHECK(c.f2_kept == c.f2_extrema);
  }
  CHECK(check_flood(m, r, 1) >= 0);
}

TEST_CASE("morse function: extrema persistence on a two-bump function", "[morse]") {
  // Height on a grid with two bumps of heights 1 and 0.3: the lower bump dies at the saddle (~0).
  Mesh m = test::grid(41, 21, 2.0, 1.0);
  std::vector<double> f(m.n_vertices());
  std::vector<int> all;
  for (auto v : m.vertices()) {
    const Vec3 p = m.point(v);
    f[v.idx()] = std::exp(-((p[0] - 0.5) * (p[0] - 0.5) + (p[1] - 0.5) * (p[1] - 0.5)) / 0.02) +
                 0.3 * std::exp(-((p[0] - 1.5) * (p[0] - 1.5) + (p[1] - 0.5) * (p[1] - 0.5)) / 0.02);
    all.push_back(v.idx());
  }
  geodesics::GeodesicSolver adj(m);
  const auto ext = extrema_persistence(adj, f, all);
  int inf_max = 0, finite_max = 0;
  for (const auto& e : ext) {
    if (!e.maximum) continue;
    if (std::isinf(e.persistence)) {
      ++inf_max;
      CHECK(m.point(VertexHandle(e.vertex))[0] == Approx(0.5));
    } else {
      ++finite_max;
      CHECK(m.point(VertexHandle(e.vertex))[0] == Approx(1.5));
      CHECK(e.persistence == Approx(0.3).epsilon(0.02));
    }
  }
  CHECK(inf_max == 1);
  CHECK(finite_max == 1);
}

TEST_CASE("morse function: bad input throws", "[morse]") {
  Mesh empty;
  CHECK_THROWS_AS(compute_morse_function(empty), InvalidInputError);
  Mesh m = test::icosphere(1);
  MorseParams p;
  p.epsilon = 0;
  CHECK_THROWS_AS(compute_morse_function(m, p), InvalidInputError);
  p.epsilon = 0.05;
  p.persistence = -1;
  CHECK_THROWS_AS(compute_morse_function(m, p), InvalidInputError);
  Mesh bad = test::icosphere(1);
  bad.set_point(VertexHandle(3), Vec3(std::nan(""), 0, 0));
  CHECK_THROWS_AS(compute_morse_function(bad), InvalidInputError);
}
