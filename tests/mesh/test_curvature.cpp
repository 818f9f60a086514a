#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "reeb/mesh/attributes.h"
#include "reeb/mesh/curvature.h"
#include "reeb/mesh/errors.h"
#include "reeb/mesh/io.h"
#include "test_support.h"

using namespace reeb;

namespace {

double median(std::vector<double> x) {
  std::nth_element(x.begin(), x.begin() + x.size() / 2, x.end());
  return x[x.size() / 2];
}

bool all_finite(const std::vector<double>& x) {
  return std::all_of(x.begin(), x.end(), [](double v) { return std::isfinite(v); });
}

void require_finite(const Curvature& c) {
  CHECK(all_finite(c.mean));
  CHECK(all_finite(c.gaussian));
  CHECK(all_finite(c.mixed_area));
  CHECK(all_finite(c.k1));
  CHECK(all_finite(c.k2));
  CHECK(all_finite(c.index));
  CHECK(all_finite(c.angle_defect));
}

double euler(const Mesh& m) {
  return static_cast<double>(m.n_vertices()) - static_cast<double>(m.n_edges()) + static_cast<double>(m.n_faces());
}

double surface_area(const Mesh& m) {
  double a = 0;
  for (auto f : m.faces()) {
    auto it = m.cfv_begin(f);
    Vec3 p0 = m.point(*it++), p1 = m.point(*it++), p2 = m.point(*it);
    a += 0.5 * OpenMesh::cross(p1 - p0, p2 - p0).norm();
  }
  return a;
}

// Inverts every face of a mesh (inward orientation).
Mesh flipped(const Mesh& m) {
  Mesh r;
  for (auto v : m.vertices()) r.add_vertex(m.point(v));
  for (auto f : m.faces()) {
    std::vector<VertexHandle> vs;
    for (auto v : m.fv_range(f)) vs.push_back(VertexHandle(v.idx()));
    r.add_face(vs[2], vs[1], vs[0]);
  }
  return r;
}

}  // namespace

TEST_CASE("curvature of a radius-2 icosphere matches 1/R and 1/R^2", "[curvature]") {
  Mesh m = test::icosphere(5, 2.0);
  REQUIRE(m.n_vertices() >= 10000);
  Curvature c = curvature(m);
  require_finite(c);
  CHECK(median(c.mean) == Approx(0.5).epsilon(0.02));
  CHECK(median(c.gaussian) == Approx(0.25).epsilon(0.02));
  // Umbilic everywhere: the curvature index is (close to) +1.
  CHECK(median(c.index) > 0.9);
  // Mixed areas partition the surface.
  double total = 0;
  for (double a : c.mixed_area) total += a;
  CHECK(total == Approx(surface_area(m)).epsilon(1e-12));
  // Principal curvatures bracket H.
  for (std::size_t v = 0; v < c.k1.size(); ++v) REQUIRE(c.k1[v] >= c.k2[v]);
}

TEST_CASE("the sign of H follows the outward normal whatever the face orientation", "[curvature]") {
  Mesh m = flipped(test::icosphere(3, 1.0));
  Curvature c = curvature(m);
  CHECK(median(c.mean) == Approx(1.0).epsilon(0.03));
  CurvatureParams literal;
  literal.orient_outward = false;
  Curvature d = curvature(m, literal);
  CHECK(median(d.mean) == Approx(-1.0).epsilon(0.03));
}

TEST_CASE("the projection variant of H agrees on a sphere", "[curvature]") {
  CurvatureParams p;
  p.project_on_normal = true;
  Curvature c = curvature(test::icosphere(4, 2.0), p);
  CHECK(median(c.mean) == Approx(0.5).epsilon(0.02));
}

namespace {
// Checks the analytic curvatures of a torus (tube radius r around a circle of
// radius R) on the vertices of its inner and outer equators. Principal
// curvatures: 1/r around the tube, cos(v)/(R + r cos v) along the ring.
void check_torus_equators(double R, double r, int nu, int nv) {
  Mesh m = test::torus(R, r, nu, nv);
  compute_curvature(m);
  auto ki = require(m, attr::curvature_index);
  auto h = require(m, attr::mean_curvature);
  auto k = require(m, attr::gaussian_curvature);
  auto index_of = [](double a, double b) { return 2 / M_PI * std::atan((a + b) / (a - b)); };
  const double inner_k2 = -1 / (R - r), outer_k2 = 1 / (R + r);
  int inner = 0, outer = 0;
  for (auto v : m.vertices()) {
    const Vec3 p = m.point(v);
    const double rho = std::hypot(p[0], p[1]);
    double a = 1 / r, b;
    if (rho < R - 0.999 * r) {
      ++inner;
      b = inner_k2;
      CHECK(k[v] < 0);
    } else if (rho > R + 0.999 * r) {
      ++outer;
      b = outer_k2;
      CHECK(k[v] > 0);
      CHECK(h[v] > 0);
      CHECK(ki[v] > 0);
    } else {
      continue;
    }
    CHECK(k[v] == Approx(a * b).epsilon(0.06));
    CHECK(h[v] == Approx((a + b) / 2).epsilon(0.06));
    CHECK(ki[v] == Approx(index_of(a, b)).margin(0.03));
  }
  CHECK(inner == nu);
  CHECK(outer == nu);
}
}  // namespace

TEST_CASE("curvature index is negative on the inner ring of a torus and positive on the outer", "[curvature]") {
  // Fat torus (R < 2r): the inner equator is a saddle with H < 0, so kappa_I < 0
  // (analytically (2/pi) atan(-1/3) = -0.205 for R = 1.5, r = 1).
  check_torus_equators(1.5, 1.0, 128, 64);
  Mesh m = test::torus(1.5, 1.0, 128, 64);
  compute_curvature(m);
  auto ki = require(m, attr::curvature_index);
  for (auto v : m.vertices())
    if (std::hypot(m.point(v)[0], m.point(v)[1]) < 0.5001) CHECK(ki[v] < -0.15);
}

TEST_CASE("a thin torus has K < 0 but H > 0 on its inner ring", "[curvature]") {
  // R > 2r: saddle (K < 0) whose mean curvature stays positive, so the index
  // lies in (0, 1/2): analytically (2/pi) atan(1/3) = 0.205 for R = 3, r = 1.
  check_torus_equators(3.0, 1.0, 192, 64);
}

TEST_CASE("Gauss-Bonnet on synthetic meshes", "[curvature]") {
  CHECK(total_angle_defect(test::icosphere(3, 1.5)) == Approx(2 * M_PI * 2).margin(1e-9));
  CHECK(total_angle_defect(test::torus(2, 0.7, 40, 20)) == Approx(0).margin(1e-9));
  CHECK(total_angle_defect(test::cube()) == Approx(4 * M_PI).margin(1e-12));
  CHECK(total_angle_defect(test::tetrahedron()) == Approx(4 * M_PI).margin(1e-12));
  // Open grid: boundary vertices count pi - angle sum; chi = 1.
  Mesh g = test::grid(7, 5);
  CHECK(euler(g) == 1);
  CHECK(total_angle_defect(g) == Approx(2 * M_PI).margin(1e-9));
  // Cube corners: each has defect pi/2.
  std::vector<double> d = angle_defects(test::cube());
  for (double x : d) CHECK(x == Approx(M_PI / 2).margin(1e-12));
}

TEST_CASE("a flat grid has zero curvature inside and finite values on its boundary", "[curvature]") {
  Mesh g = test::grid(9, 9);
  Curvature c = curvature(g);
  require_finite(c);
  for (std::size_t v = 0; v < c.mean.size(); ++v) {
    CHECK(c.mean[v] == Approx(0).margin(1e-9));
    CHECK(c.gaussian[v] == Approx(0).margin(1e-9));
    CHECK(c.index[v] == Approx(0).margin(1e-6));
  }
  CHECK(c.filled_vertices == 32);  // the boundary vertices
}

TEST_CASE("obtuse triangles use the Meyer mixed-area rule", "[curvature]") {
  // A flat fan: centre vertex 0 and a triangle with an obtuse angle at vertex 0.
  Mesh m;
  auto v0 = m.add_vertex(Vec3(0, 0, 0));
  auto v1 = m.add_vertex(Vec3(2, 0, 0));
  auto v2 = m.add_vertex(Vec3(-2, 0.5, 0));
  m.add_face(v0, v1, v2);  // angle at v0 is obtuse
  Curvature c = curvature(m);
  const double area = 0.5 * 2 * 0.5;  // |cross((2,0),(-2,0.5))| / 2
  CHECK(c.mixed_area[0] == Approx(area / 2));
  CHECK(c.mixed_area[1] == Approx(area / 4));
  CHECK(c.mixed_area[2] == Approx(area / 4));
  // A non-obtuse (equilateral) triangle splits in three equal Voronoi areas.
  Mesh e;
  auto a = e.add_vertex(Vec3(0, 0, 0)), b = e.add_vertex(Vec3(1, 0, 0)),
       d = e.add_vertex(Vec3(0.5, std::sqrt(3.0) / 2, 0));
  e.add_face(a, b, d);
  Curvature ce = curvature(e);
  for (double x : ce.mixed_area) CHECK(x == Approx(std::sqrt(3.0) / 12));
}

TEST_CASE("degenerate meshes never give NaN", "[curvature]") {
  SECTION("zero-area faces and repeated points in a closed mesh") {
    // An octahedron whose top apex sits on the middle of an equator edge (a
    // zero-area face) and whose bottom apex coincides with an equator vertex
    // (two faces with a repeated point).
    Mesh m;
    std::vector<VertexHandle> v = {m.add_vertex(Vec3(1, 0, 0)),  m.add_vertex(Vec3(0, 1, 0)),
                                   m.add_vertex(Vec3(-1, 0, 0)), m.add_vertex(Vec3(0, -1, 0)),
                                   m.add_vertex(Vec3(0.5, 0.5, 0)), m.add_vertex(Vec3(1, 0, 0))};
    for (int i = 0; i < 4; ++i) {
      m.add_face(v[i], v[(i + 1) % 4], v[4]);
      m.add_face(v[(i + 1) % 4], v[i], v[5]);
    }
    REQUIRE(m.n_faces() == 8);
    Curvature c = curvature(m);
    require_finite(c);
    CHECK(total_angle_defect(m) == Approx(4 * M_PI).margin(1e-12));
    compute_curvature(m);
    auto ki = require(m, attr::curvature_index);
    for (auto vh : m.vertices()) CHECK(std::isfinite(ki[vh]));
  }
  SECTION("all points coincide") {
    Mesh m = test::tetrahedron();
    for (auto vh : m.vertices()) m.set_point(vh, Vec3(0.3, 0.3, 0.3));
    Curvature c = curvature(m);
    require_finite(c);
    CHECK(total_angle_defect(m) == Approx(4 * M_PI).margin(1e-12));
  }
  SECTION("needle triangles") {
    Mesh m = test::icosphere(2, 1.0);
    // Squash the sphere into a needle-thin spindle along x.
    for (auto vh : m.vertices()) {
      Vec3 p = m.point(vh);
      m.set_point(vh, Vec3(p[0], 1e-9 * p[1], 1e-12 * p[2]));
    }
    Curvature c = curvature(m);
    require_finite(c);
    CHECK(total_angle_defect(m) == Approx(4 * M_PI).margin(1e-9));
  }
  SECTION("collinear faces of an open strip") {
    Mesh m;
    std::vector<VertexHandle> v;
    for (int i = 0; i < 6; ++i) v.push_back(m.add_vertex(Vec3(i, 0, 0)));
    m.add_face(v[0], v[1], v[2]);
    m.add_face(v[2], v[1], v[3]);
    m.add_face(v[2], v[3], v[4]);
    m.add_face(v[4], v[3], v[5]);
    Curvature c = curvature(m);
    require_finite(c);
  }
  SECTION("isolated vertices") {
    Mesh m = test::tetrahedron();
    m.add_vertex(Vec3(5, 5, 5));
    Curvature c = curvature(m);
    require_finite(c);
    CHECK(c.mean[4] == 0);
    CHECK(c.angle_defect[4] == 0);
  }
}

TEST_CASE("smoothing keeps a sphere's curvature and reduces noise", "[curvature]") {
  Mesh m = test::icosphere(4, 1.0);
  // Deterministic radial noise.
  unsigned s = 12345;
  for (auto vh : m.vertices()) {
    s = s * 1103515245u + 12345u;
    const double n = ((s >> 8) % 1000) / 1000.0 - 0.5;
    m.set_point(vh, m.point(vh) * (1 + 0.004 * n));
  }
  auto spread = [](const std::vector<double>& x) {
    double mu = 0, var = 0;
    for (double v : x) mu += v;
    mu /= x.size();
    for (double v : x) var += (v - mu) * (v - mu);
    return std::sqrt(var / x.size());
  };
  Curvature raw = curvature(m);
  CurvatureParams p;
  p.smoothing_passes = 5;
  Curvature smooth = curvature(m, p);
  CHECK(spread(smooth.mean) < 0.5 * spread(raw.mean));
  CHECK(median(smooth.mean) == Approx(1.0).epsilon(0.03));
}

TEST_CASE("curvature rejects bad input", "[curvature]") {
  Mesh m = test::tetrahedron();
  CurvatureParams p;
  p.smoothing_passes = -1;
  CHECK_THROWS_AS(curvature(m, p), InvalidInputError);
  p = {};
  p.smoothing_weight = 0;
  CHECK_THROWS_AS(curvature(m, p), InvalidInputError);
  Mesh bad = test::tetrahedron();
  bad.set_point(VertexHandle(2), Vec3(std::nan(""), 0, 0));
  CHECK_THROWS_AS(compute_curvature(bad), InvalidInputError);
  CHECK_FALSE(has(bad, attr::mean_curvature));
}

TEST_CASE("compute_curvature publishes every property", "[curvature]") {
  Mesh m = test::icosphere(2, 1.0);
  compute_curvature(m);
  CHECK(has(m, attr::mean_curvature));
  CHECK(has(m, attr::gaussian_curvature));
  CHECK(has(m, attr::mixed_area));
  CHECK(has(m, attr::k1));
  CHECK(has(m, attr::k2));
  CHECK(has(m, attr::curvature_index));
}

TEST_CASE("Gauss-Bonnet holds to 1e-9 on every closed mesh of the shared data", "[curvature][data]") {
  REEB_REQUIRE_SHARED_DATA(data);
  namespace fs = std::filesystem;
  std::vector<std::string> files;
  for (const char* sub : {"/cgal", "/psb/off"})
    if (fs::is_directory(data + sub))
      for (const auto& e : fs::directory_iterator(data + sub))
        if (e.path().extension() == ".off") files.push_back(e.path().string());
  std::sort(files.begin(), files.end());
  REQUIRE(files.size() >= 40);
  int closed = 0;
  for (const auto& file : files) {
    INFO(file);
    Mesh m = load_mesh(file);
    bool is_closed = true;
    for (auto v : m.vertices())
      if (m.is_boundary(v)) {
        is_closed = false;
        break;
      }
    if (!is_closed) continue;
    ++closed;
    const double chi = euler(m);
    CHECK(total_angle_defect(m) == Approx(2 * M_PI * chi).margin(1e-9));
    Curvature c = curvature(m);
    CHECK(all_finite(c.mean));
    CHECK(all_finite(c.gaussian));
    CHECK(all_finite(c.index));
    CHECK(std::all_of(c.index.begin(), c.index.end(), [](double x) { return x >= -1 && x <= 1; }));
    // Integrated K (sum of K * A over the interior, no filled vertices on a
    // closed mesh with positive areas) is the same total.
    if (c.filled_vertices == 0) {
      double integral = 0;
      for (std::size_t v = 0; v < c.gaussian.size(); ++v) integral += c.gaussian[v] * c.mixed_area[v];
      CHECK(integral == Approx(2 * M_PI * chi).margin(1e-7));
    }
  }
  CHECK(closed >= 40);
}

TEST_CASE("CurvatureJob run on another thread publishes exactly what compute_curvature does", "[curvature]") {
  // An open grid (boundary vertices are filled from their neighbours: the job
  // reads the mesh's edges too) and a closed sphere.
  for (Mesh ref : {test::grid(9, 7), test::icosphere(3, 1.5)}) {
    Mesh m = ref;
    compute_curvature(ref);
    CurvatureJob job(m);
    std::thread worker([&] { job.run(); });
    // Meanwhile this thread adds and writes a vertex property (as the Morse stage does).
    auto extra = publish(m, attr::morse_f);
    for (auto v : m.vertices()) extra[v] = v.idx();
    worker.join();
    job.publish(m);
    for (const auto* a : {&attr::mean_curvature, &attr::gaussian_curvature, &attr::mixed_area, &attr::k1, &attr::k2,
                          &attr::curvature_index}) {
      auto pa = require(ref, *a);
      auto pb = require(m, *a);
      for (auto v : m.vertices()) REQUIRE(pa[v] == pb[v]);
    }
    Mesh other = ref;
    CHECK_THROWS_AS(job.publish(other), InvalidInputError);
  }
  CHECK_THROWS_AS(CurvatureJob(test::cube(), CurvatureParams{-1}), InvalidInputError);
}
