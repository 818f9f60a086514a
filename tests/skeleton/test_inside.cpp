// keep_inside and its spatial index (issue 6 item 2: joints and polylines inside the shape).
#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "reeb/mesh/errors.h"
#include "reeb/mesh/io.h"
#include "reeb/skeleton/evaluate.h"
#include "reeb/skeleton/inside.h"
#include "reeb/skeleton/skeleton.h"
#include "reebgraph_available.h"
#include "test_support.h"

using namespace reeb;
using namespace reeb::skeleton;

namespace {

// A cup: a closed surface of revolution about z whose profile runs from the
// outer bottom centre out to radius R, up the outer wall to height H, across
// the rim and down the inner wall (thickness w) to the inner bottom centre.
// Its contours are rings around the hollow: their barycenters lie on the axis,
// outside the solid.
Mesh cup(double R = 1.0, double H = 2.0, double w = 0.1, int around = 48) {
  std::vector<std::pair<double, double>> profile;  // (r, z), poles excluded
  auto run = [&](double r0, double z0, double r1, double z1, int steps) {
    for (int i = 1; i <= steps; ++i) {
      const double s = static_cast<double>(i) / steps;
      profile.push_back({r0 + s * (r1 - r0), z0 + s * (z1 - z0)});
    }
  };
  run(0, 0, R, 0, 20);
  run(R, 0, R, H, 40);
  run(R, H, R - w, H, 3);
  run(R - w, H, R - w, w, 38);
  run(R - w, w, 0, w, 19);
  profile.pop_back();  // (0, w) is the inner pole
  Mesh m;
  const auto bottom = m.add_vertex(Vec3(0, 0, 0));
  std::vector<std::vector<VertexHandle>> rings;
  for (const auto& [r, z] : profile) {
    rings.emplace_back();
    for (int j = 0; j < around; ++j) {
      const double a = 2 * M_PI * j / around;
      rings.back().push_back(m.add_vertex(Vec3(r * std::cos(a), r * std::sin(a), z)));
    }
  }
  const auto top = m.add_vertex(Vec3(0, 0, w));
  for (int j = 0; j < around; ++j) {
    const int k = (j + 1) % around;
    m.add_face(bottom, rings.front()[k], rings.front()[j]);
    for (std::size_t i = 0; i + 1 < rings.size(); ++i) {
      m.add_face(rings[i][j], rings[i][k], rings[i + 1][k]);
      m.add_face(rings[i][j], rings[i + 1][k], rings[i + 1][j]);
    }
    m.add_face(top, rings.back()[j], rings.back()[k]);
  }
  return m;
}

double signed_volume(const Mesh& m) {
  double v = 0;
  for (auto f : m.faces()) {
    auto h = m.halfedge_handle(f);
    const Vec3 a = m.point(m.from_vertex_handle(h)), b = m.point(m.to_vertex_handle(h)),
               c = m.point(m.to_vertex_handle(m.next_halfedge_handle(h)));
    v += OpenMesh::dot(a, OpenMesh::cross(b, c)) / 6;
  }
  return v;
}

}  // namespace

TEST_CASE("inside: the cup fixture is a closed outward solid with the expected volume", "[skeleton][inside]") {
  const Mesh m = cup();
  for (auto h : m.halfedges()) REQUIRE_FALSE(m.is_boundary(h));
  // Outer cylinder minus the hollow: pi (R^2 H - (R-w)^2 (H-w)), less the polygonal shortfall.
  const double exact = M_PI * (1.0 * 2.0 - 0.81 * 1.9);
  CHECK(signed_volume(m) == Approx(exact).epsilon(0.01));
}

TEST_CASE("inside: parity test, crossings and ray hits on a sphere", "[skeleton][inside]") {
  const Mesh m = test::icosphere(4, 1.0);
  const SurfaceIndex index(m);
  CHECK(index.inside(Vec3(0, 0, 0)));
  CHECK(index.inside(Vec3(0.3, -0.2, 0.5)));
  CHECK_FALSE(index.inside(Vec3(2, 0, 0)));
  CHECK_FALSE(index.inside(Vec3(0.8, 0.8, 0.8)));
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.3, 1.3);
  int checked = 0;
  for (int i = 0; i < 2000; ++i) {
    const Vec3 p(u(rng), u(rng), u(rng));
    const double r = p.norm();
    if (r > 0.98 && r < 1.02) continue;  // the polyhedron lies between radius ~0.995 and 1
    CHECK(index.inside(p) == (r < 1));
    ++checked;
  }
  CHECK(checked > 1500);
  CHECK(index.crossings(Vec3(0, 0, 0), Vec3(3, 0.1, 0.05)).count == 1);
  CHECK(index.crossings(Vec3(-3, 0.1, 0.05), Vec3(3, 0.1, 0.05)).count == 2);
  CHECK(index.crossings(Vec3(0, 0, 0), Vec3(0.5, 0, 0)).count == 0);
  double t1 = 0, t2 = 0;
  REQUIRE(index.first_two_hits(Vec3(3, 0.01, 0.02), Vec3(-1, 0, 0), t1, t2) == 2);
  CHECK(t1 == Approx(2.0).margin(0.01));
  CHECK(t2 == Approx(4.0).margin(0.01));
  CHECK(index.first_two_hits(Vec3(3, 0.01, 0.02), Vec3(-1, 0, 0), t1, t2, 1.5) == 0);  // entry beyond max_first
  CHECK(index.first_two_hits(Vec3(3, 0, 0), Vec3(1, 0, 0), t1, t2) == 0);
  const Mesh empty;
  CHECK_THROWS_AS(SurfaceIndex(empty), InvalidInputError);
}

TEST_CASE("inside: on a cup the thesis' barycenters leave the solid and keep_inside puts them back", "[skeleton][inside]") {
  REEB_REQUIRE_REEBGRAPH();
  Mesh m = cup();
  PipelineParams thesis;
  thesis.keep_inside = false;
  ControlSkeleton raw = extract_skeleton(m, thesis);
  const InsideCheck before = inside_check(m, raw, 400);
  INFO("thesis barycenters: joints " << before.joints_inside << "/" << before.joints << ", points "
                                     << before.points_inside << "/" << before.points);
  REQUIRE(before.point_fraction() < 0.9);  // the fixture does exercise the repair

  ControlSkeleton sk = raw;
  const InsideRepair r = keep_inside(m, sk);
  const InsideCheck after = inside_check(m, sk, 400);
  INFO("moved " << r.joints_moved << " joints, " << r.points_moved << " points, unresolved " << r.unresolved);
  CHECK(after.joint_fraction() == 1.0);
  CHECK(after.point_fraction() >= 0.99);
  CHECK(r.unresolved == 0);
  // Moved points sit inside the wall: between the inner and the outer radius (or the bottom).
  for (const auto& b : sk.bones)
    for (const Vec3& p : b.polyline) {
      const double rad = std::hypot(p[0], p[1]);
      CHECK((rad > 0.88 || p[2] < 0.11));
    }
  // Joints, bones, polyline sizes and the vertex map are unchanged: only positions move.
  REQUIRE(sk.joints.size() == raw.joints.size());
  REQUIRE(sk.bones.size() == raw.bones.size());
  for (std::size_t b = 0; b < sk.bones.size(); ++b) {
    REQUIRE(sk.bones[b].polyline.size() == raw.bones[b].polyline.size());
    CHECK(sk.bones[b].polyline.front() == sk.joints[sk.bones[b].from].position);
  }
  CHECK(sk.vertex_bone == raw.vertex_bone);
  // An index from gathered faces (what the pipeline builds on its curvature thread) repairs alike.
  ControlSkeleton gathered = raw;
  const SurfaceIndex index(SurfaceIndex::gather(m));
  const InsideRepair rg = keep_inside(index, gathered);
  CHECK(rg.joints_moved == r.joints_moved);
  CHECK(rg.points_moved == r.points_moved);
  for (std::size_t b = 0; b < sk.bones.size(); ++b) CHECK(gathered.bones[b].polyline == sk.bones[b].polyline);
  // The pipeline does the same by default (with this many vertices it builds the index on its
  // second thread, pipeline.cpp kOverlapMinVertices).
  REQUIRE(m.n_vertices() >= 2000);
  ControlSkeleton def = extract_skeleton(m);
  REQUIRE(def.joints.size() == sk.joints.size());
  for (std::size_t j = 0; j < def.joints.size(); ++j) CHECK(def.joints[j].position == sk.joints[j].position);
}

TEST_CASE("inside: a skeleton already inside is left exactly as the thesis builds it", "[skeleton][inside]") {
  REEB_REQUIRE_REEBGRAPH();
  Mesh m = test::icosphere(4, 1.0);
  for (auto v : m.vertices()) m.set_point(v, OpenMesh::Vec3d(2.0, 1.0, 0.7) * m.point(v));  // an ellipsoid
  PipelineParams thesis;
  thesis.keep_inside = false;
  const ControlSkeleton raw = extract_skeleton(m, thesis);
  const InsideCheck before = inside_check(m, raw, 400);
  REQUIRE(before.joint_fraction() == 1.0);
  REQUIRE(before.point_fraction() == 1.0);
  ControlSkeleton sk = raw;
  const InsideRepair r = keep_inside(m, sk);
  CHECK(r.joints_moved + r.points_moved + r.unresolved == 0);
  for (std::size_t b = 0; b < sk.bones.size(); ++b) CHECK(sk.bones[b].polyline == raw.bones[b].polyline);
  for (std::size_t j = 0; j < sk.joints.size(); ++j) CHECK(sk.joints[j].position == raw.joints[j].position);
}

TEST_CASE("inside: points on the surface count as outside and are moved in", "[skeleton][inside]") {
  const Mesh m = test::cube();
  const SurfaceIndex index(m);
  Vec3 lo(1e9, 1e9, 1e9), hi(-1e9, -1e9, -1e9);
  for (auto v : m.vertices()) lo.minimize(m.point(v)), hi.maximize(m.point(v));
  const Vec3 c = 0.5 * (lo + hi);
  CHECK(index.side(c) == 1);
  CHECK(index.side(Vec3(c[0], c[1], hi[2])) == 0);  // on the top face
  CHECK(index.side(Vec3(c[0], c[1], hi[2] + 1)) == -1);
}

TEST_CASE("inside: reebtool skeleton moves joints inside unless --thesis-barycenters", "[skeleton][inside][cli]") {
  REEB_REQUIRE_REEBGRAPH();
  const std::string dir = test::scratch_dir("skeleton_inside");
  save_mesh(cup(), dir + "/cup.off");
  auto a = test::run_reebtool("skeleton '" + dir + "/cup.off' -o '" + dir + "/inside.json'");
  INFO(a.err);
  REQUIRE(a.exit_code == 0);
  auto b = test::run_reebtool("skeleton '" + dir + "/cup.off' --thesis-barycenters -o '" + dir + "/thesis.json'");
  REQUIRE(b.exit_code == 0);
  auto joints = [](const std::string& path) {
    std::ifstream in(path);
    const auto j = nlohmann::json::parse(in);
    std::vector<Vec3> out;
    for (const auto& joint : j.at("joints")) {
      const auto& p = joint.at("position");
      out.emplace_back(p[0].get<double>(), p[1].get<double>(), p[2].get<double>());
    }
    return out;
  };
  const auto inside = joints(dir + "/inside.json"), thesis = joints(dir + "/thesis.json");
  REQUIRE(inside.size() == thesis.size());
  const Mesh cup_mesh = cup();  // the index reads the mesh's points: keep the mesh alive
  const SurfaceIndex index(cup_mesh);
  int thesis_outside = 0;
  for (std::size_t k = 0; k < inside.size(); ++k) {
    CHECK(index.inside(inside[k]));
    thesis_outside += !index.inside(thesis[k]);
  }
  CHECK(thesis_outside > 0);
}

namespace {

// Appends the box lo..hi (a scaled copy of test::cube()) to `m`, its faces
// reversed (facing inward) when `inverted`.
void add_box(Mesh& m, const Vec3& lo, const Vec3& hi, bool inverted) {
  const Mesh unit = test::cube();
  std::vector<VertexHandle> vs;
  for (auto v : unit.vertices()) {
    const Vec3 p = unit.point(v);
    vs.push_back(m.add_vertex(Vec3(lo[0] + p[0] * (hi[0] - lo[0]), lo[1] + p[1] * (hi[1] - lo[1]),
                                   lo[2] + p[2] * (hi[2] - lo[2]))));
  }
  for (auto f : unit.faces()) {
    std::vector<VertexHandle> c;
    for (auto v : unit.fv_range(f)) c.push_back(vs[v.idx()]);
    if (inverted) std::swap(c[1], c[2]);
    m.add_face(c);
  }
}

}  // namespace

TEST_CASE("inside: the winding number, not the parity, decides (overlaps and inverted folds)", "[skeleton][inside]") {
  // A big box, a second box that overlaps it (winding number 2 in the overlap,
  // even parity), and an inverted box apart from both (winding number -1, odd
  // parity), as where noise folds a surface through itself.
  Mesh m;
  add_box(m, Vec3(0, 0, 0), Vec3(2, 2, 2), false);
  add_box(m, Vec3(1.5, 0.5, 0.5), Vec3(2.5, 1.5, 1.5), false);
  add_box(m, Vec3(3, 0, 0), Vec3(3.5, 0.5, 0.5), true);
  const SurfaceIndex index(m);
  CHECK(index.winding(Vec3(1.0, 1.0, 1.0)) == 1);
  CHECK(index.winding(Vec3(1.75, 1.0, 1.0)) == 2);  // the overlap
  CHECK(index.inside(Vec3(1.75, 1.0, 1.0)));
  CHECK(index.winding(Vec3(2.25, 1.0, 1.0)) == 1);
  CHECK(index.winding(Vec3(3.25, 0.25, 0.25)) == -1);  // the inverted box
  CHECK_FALSE(index.inside(Vec3(3.25, 0.25, 0.25)));
  CHECK(index.winding(Vec3(5, 5, 5)) == 0);

  // keep_inside moves a joint out of the inverted box into solid (winding > 0)
  // and leaves the one in the overlap where it is.
  ControlSkeleton sk;
  sk.joints.resize(2);
  sk.joints[0].position = Vec3(3.25, 0.25, 0.25);
  sk.joints[1].id = 1;
  sk.joints[1].position = Vec3(1.75, 1.0, 1.0);
  const InsideRepair r = keep_inside(m, sk);
  CHECK(r.joints_moved == 1);
  CHECK(r.unresolved == 0);
  CHECK(index.winding(sk.joints[0].position) > 0);
  CHECK(sk.joints[1].position == Vec3(1.75, 1.0, 1.0));

  // Reversing every face changes nothing: the orientation is read from the volume.
  Mesh flipped;
  add_box(flipped, Vec3(0, 0, 0), Vec3(2, 2, 2), true);
  const SurfaceIndex flipped_index(flipped);
  CHECK(flipped_index.winding(Vec3(1, 1, 1)) == 1);
  CHECK(flipped_index.winding(Vec3(3, 1, 1)) == 0);
}
