#include <catch2/catch.hpp>

#include <cmath>

#include "reeb/geodesics/geodesics.h"
#include "reeb/mesh/attributes.h"
#include "reeb/morse/morse.h"
#include "test_support.h"

using namespace reeb;
using namespace reeb::morse;

namespace {

// icosphere(5) (10 242 vertices, above the 2000-vertex threshold of the
// concurrent steps) scaled to a 1.5 x 1 x 0.75 ellipsoid: the sweep from v0
// stops on the short axis, so the second double sweep runs and wins.
Mesh ellipsoid() {
  Mesh m = test::icosphere(5);
  for (auto v : m.vertices()) {
    const Vec3 p = m.point(v);
    m.set_point(v, Vec3(1.5 * p[0], p[1], 0.75 * p[2]));
  }
  return m;
}

void check_same(Mesh& m) {
  MorseParams seq;
  seq.threads = 1;
  MorseParams par;
  par.threads = 2;
  const MorseResult a = compute_morse_function(m, seq);
  const MorseResult b = compute_morse_function(m, par);
  REQUIRE(a.features == b.features);
  REQUIRE(a.components.size() == b.components.size());
  for (std::size_t c = 0; c < a.components.size(); ++c) {
    CHECK(a.components[c].diameter.v1 == b.components[c].diameter.v1);
    CHECK(a.components[c].diameter.v2 == b.components[c].diameter.v2);
    CHECK(a.components[c].diameter.length == b.components[c].diameter.length);
    CHECK(a.components[c].f1_extrema == b.components[c].f1_extrema);
    CHECK(a.components[c].f2_extrema == b.components[c].f2_extrema);
    CHECK(a.components[c].f1_kept == b.components[c].f1_kept);
    CHECK(a.components[c].f2_kept == b.components[c].f2_kept);
  }
  CHECK(a.f_initial == b.f_initial);  // bit-identical
  CHECK(a.order == b.order);
  CHECK(a.critical.type == b.critical.type);
}

}  // namespace

TEST_CASE("morse function: threads = 1 and 2 give identical results", "[morse]") {
  SECTION("ellipsoid: the second diameter sweep runs and is kept") {
    Mesh m = ellipsoid();
    geodesics::GeodesicSolver s1(m), s2(m);
    const auto d1 = geodesics::approximate_diameters(m, s1, 1);
    const auto d2 = geodesics::approximate_diameters(m, s2, 2);
    REQUIRE(d1.components.size() == 1);
    // The kept diameter joins the ends of the long (x) axis: it came from the second sweep.
    CHECK(std::abs(m.point(VertexHandle(d1.components[0].v1))[0]) > 1.4);
    CHECK(std::abs(m.point(VertexHandle(d1.components[0].v2))[0]) > 1.4);
    CHECK(d1.components[0].v1 == d2.components[0].v1);
    CHECK(d1.components[0].v2 == d2.components[0].v2);
    CHECK(d1.components[0].length == d2.components[0].length);
    CHECK(d1.f1 == d2.f1);
    CHECK(d1.f2 == d2.f2);
    check_same(m);
  }
  SECTION("torus and a sphere: two components, one below the threshold") {
    Mesh m = test::torus(2.0, 0.6, 120, 40);
    test::append(m, test::icosphere(2, 1.0, Vec3(10, 0, 0)));
    check_same(m);
  }
}

TEST_CASE("morse function: classify = false changes nothing but the critical points", "[morse]") {
  Mesh a = test::torus(2.0, 0.6, 120, 40);
  Mesh b = a;
  MorseParams with;
  MorseParams without;
  without.classify = false;
  const MorseResult r = compute_morse_function(a, with);
  const MorseResult s = compute_morse_function(b, without);
  CHECK(r.features == s.features);
  CHECK(r.f_initial == s.f_initial);  // bit-identical
  CHECK(r.f == s.f);
  CHECK(r.order == s.order);
  CHECK(r.critical.type.size() == a.n_vertices());
  CHECK(s.critical.type.empty());
  CHECK(s.critical.multiplicity.empty());
  CHECK(has(a, attr::morse_critical));
  CHECK_FALSE(has(b, attr::morse_critical));
  CHECK_FALSE(has(b, attr::morse_saddle_multiplicity));
  CHECK(has(b, attr::morse_f));
  CHECK(has(b, attr::morse_f_initial));
}
