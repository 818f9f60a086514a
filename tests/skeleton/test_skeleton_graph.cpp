#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

#include "reeb/mesh/attributes.h"
#include "reeb/mesh/curvature.h"
#include "reeb/mesh/errors.h"
#include "reeb/reebgraph/reeb_graph.h"
#include "reeb/skeleton/skeleton.h"
#include "reeb/skeleton/winding_number.h"
#include "reebgraph_available.h"
#include "test_support.h"

using namespace reeb;
using namespace reeb::skeleton;

namespace {

/// Closed surface of revolution about z over [0, 1] with radius r(z), poles at
/// both ends, outward oriented.
template <class R>
Mesh revolution(R radius, int around, int rings) {
  return test::revolution_surface(radius, around, rings);
}

/// A capsule-like body of revolution with a waist of relative depth `depth` at z = 0.5.
Mesh peanut(double depth) {
  return revolution(
      [depth](double z) {
        double body = 0.5 * std::sqrt(std::max(0.0, z * (1 - z)));
        return body * (1 - depth * std::exp(-std::pow((z - 0.5) / 0.07, 2)));
      },
      48, 120);
}

/// Height z as f and f_I (with a tiny tilt so that f is injective on each ring),
/// curvature index as contour field 0, and the Reeb graph.
reebgraph::ReebGraph height_graph(Mesh& m) {
  std::vector<double> f(m.n_vertices());
  auto fi = publish(m, attr::morse_f_initial);
  for (auto v : m.vertices()) {
    Vec3 p = m.point(v);
    f[v.idx()] = p[2] + 1e-7 * p[0] + 1e-9 * p[1];
    fi[v] = p[2];
  }
  compute_curvature(m);
  auto ci_prop = require(m, attr::curvature_index);
  static std::vector<double> ci;
  ci.assign(m.n_vertices(), 0.0);
  for (auto v : m.vertices()) ci[v.idx()] = ci_prop[v];
  reebgraph::ReebParams rp;
  rp.fields = {&ci};
  return reebgraph::compute_reeb_graph(m, f, rp);
}

double signed_volume(const Mesh& m) {
  double vol = 0;
  for (auto f : m.faces()) {
    std::vector<Vec3> p;
    for (auto v : m.fv_range(f)) p.push_back(m.point(v));
    vol += OpenMesh::dot(p[0], OpenMesh::cross(p[1], p[2])) / 6.0;
  }
  return vol;
}

}  // namespace

TEST_CASE("skeleton: a waist on a body of revolution is one constriction", "[skeleton][graph]") {
  REEB_REQUIRE_REEBGRAPH();
  Mesh m = peanut(0.5);
  REQUIRE(signed_volume(m) > 0);
  auto graph = height_graph(m);
  REQUIRE(graph.nodes.size() == 2);
  ControlSkeleton sk = compute_skeleton(m, graph);
  CHECK(sk.count(JointType::root) == 1);
  CHECK(sk.count(JointType::extremity) == 1);
  CHECK(sk.count(JointType::branch) == 0);
  REQUIRE(sk.count(JointType::constriction) == 1);
  const Joint* c = nullptr;
  for (const auto& j : sk.joints)
    if (j.type == JointType::constriction) c = &j;
  CHECK(c->f_initial == Approx(0.5).margin(0.03));
  CHECK(c->position[2] == Approx(0.5).margin(0.03));
  CHECK(std::hypot(c->position[0], c->position[1]) < 0.01);  // on the axis
  CHECK(c->g_hat < 0);
  // Two bones: root -> constriction -> extremity, a tree.
  REQUIRE(sk.bones.size() == 2);
  for (const auto& b : sk.bones) CHECK(b.tree);
  CHECK(sk.joints[c->parent].type == JointType::root);
  // Every vertex is on one bone, split at the waist.
  auto prop = require(m, attr::skeleton_bone);
  for (auto v : m.vertices()) {
    int b = sk.vertex_bone[v.idx()];
    REQUIRE(b >= 0);
    CHECK(prop[v] == b);
    double z = m.point(v)[2];
    if (z < 0.45) CHECK(sk.bones[b].from == sk.joints[c->parent].id);
    if (z > 0.55) CHECK(sk.bones[b].from == c->id);
  }
  // Joints inside the shape; polyline points too, except possibly the
  // degenerate contours of the very first / last ring vertices at the poles.
  TriangleSoup soup = triangle_soup(m);
  for (const auto& j : sk.joints) CHECK(winding_number(soup, j.position) > 0.5);
  int inside = 0, total = 0;
  for (const auto& b : sk.bones)
    for (const auto& p : b.polyline) ++total, inside += winding_number(soup, p) > 0.5;
  CHECK(inside >= 0.99 * total);
}

TEST_CASE("skeleton: perimeter_prominence finds the waist as the shortest contour", "[skeleton][graph]") {
  REEB_REQUIRE_REEBGRAPH();
  Mesh m = peanut(0.5);
  auto graph = height_graph(m);
  SkeletonParams p;
  p.perimeter_prominence = 0.02;
  ControlSkeleton sk = compute_skeleton(m, graph, p);
  REQUIRE(sk.count(JointType::constriction) == 1);
  for (const auto& j : sk.joints)
    if (j.type == JointType::constriction) {
      CHECK(j.f_initial == Approx(0.5).margin(0.03));
      CHECK(j.position[2] == Approx(0.5).margin(0.03));
    }
  bool kept = false;
  for (const auto& s : sk.signals) kept = kept || !s.perimeter.values.empty();
  CHECK(kept);
  // A prominence beyond the waist's depth (relative to its perimeter) finds nothing.
  p.perimeter_prominence = 0.99;
  CHECK(compute_skeleton(m, graph, p).count(JointType::constriction) == 0);
}

TEST_CASE("skeleton: no waist, no constriction; cut-off 0 removes it", "[skeleton][graph]") {
  REEB_REQUIRE_REEBGRAPH();
  Mesh plain = peanut(0.0);
  auto g0 = height_graph(plain);
  CHECK(compute_skeleton(plain, g0).count(JointType::constriction) == 0);
  Mesh m = peanut(0.5);
  auto g = height_graph(m);
  SkeletonParams p;
  p.cutoff = 0;
  CHECK(compute_skeleton(m, g, p).count(JointType::constriction) == 0);
  p = {};
  p.end_margin = 0.6;  // the waist is 0.5 from both ends
  CHECK(compute_skeleton(m, g, p).count(JointType::constriction) == 0);
}

TEST_CASE("skeleton: a shallow waist with positive g_hat is found by min_depth only", "[skeleton][graph]") {
  REEB_REQUIRE_REEBGRAPH();
  // Radius 0.25 and a 3 % dip: the axial concave curvature (~3) stays below the
  // circumferential one (~4), so the curvature index of the waist is positive,
  // like at the elbows and knees of smooth real meshes.
  Mesh m = peanut(0.03);
  auto g = height_graph(m);
  SkeletonParams thesis;
  thesis.min_depth = 0;
  ControlSkeleton t = compute_skeleton(m, g, thesis);
  CHECK(t.count(JointType::constriction) == 0);
  const auto& gh = t.signals[0].g_hat;
  REQUIRE(gh.values.size() > 10);
  CHECK(*std::min_element(gh.values.begin() + 1, gh.values.end() - 1) > 0);
  ControlSkeleton sk = compute_skeleton(m, g);  // default min_depth
  REQUIRE(sk.count(JointType::constriction) == 1);
  for (const auto& j : sk.joints)
    if (j.type == JointType::constriction) {
      CHECK(j.f_initial == Approx(0.5).margin(0.03));
      CHECK(j.g_hat > 0);
    }
  // The plain body has no dip at all.
  Mesh plain = peanut(0.0);
  auto g0 = height_graph(plain);
  CHECK(compute_skeleton(plain, g0).count(JointType::constriction) == 0);
}

TEST_CASE("skeleton: joint_merge_radius drops a constriction within that many contour radii of the previous joint", "[skeleton][graph]") {
  REEB_REQUIRE_REEBGRAPH();
  // Two waists 0.2 apart along z: radius 0.092 at z = 0.3 and 0.1 at z = 0.5 (60 % dips of the capsule).
  Mesh m = revolution(
      [](double z) {
        double body = 0.5 * std::sqrt(std::max(0.0, z * (1 - z)));
        return body * (1 - 0.6 * std::exp(-std::pow((z - 0.3) / 0.04, 2)) - 0.6 * std::exp(-std::pow((z - 0.5) / 0.04, 2)));
      },
      48, 160);
  auto g = height_graph(m);
  REQUIRE(g.nodes.size() == 2);
  auto constrictions = [&](double radii) {
    SkeletonParams p;
    p.joint_merge_radius = radii;
    std::vector<double> z;
    for (const auto& j : compute_skeleton(m, g, p).joints)
      if (j.type == JointType::constriction) z.push_back(j.position[2]);
    std::sort(z.begin(), z.end());
    return z;
  };
  auto off = constrictions(-1);
  REQUIRE(off.size() == 2);
  CHECK(off[0] == Approx(0.3).margin(0.03));
  CHECK(off[1] == Approx(0.5).margin(0.03));
  CHECK(constrictions(1.0) == off);  // 2 radii apart, 3 radii above the root's pole: both kept
  // 2.5 radii: the upper waist (0.2 from the lower, 2.5 x 0.1 = 0.25) goes, the lower one (0.3 from the
  // root at the pole, 2.5 x 0.092 = 0.23) stays.
  auto merged = constrictions(2.5);
  REQUIRE(merged.size() == 1);
  CHECK(merged[0] == Approx(off[0]));
  // 6 radii: the lower waist goes (0.3 < 6 x 0.092), then the upper one is compared with the previous kept joint,
  // the root at the pole (0.5 < 6 x 0.1), and goes too.
  CHECK(constrictions(6.0).empty());
  // The same rule in fractions of the bounding-box diagonal (sqrt(0.5^2 + 0.5^2 + 1) = 1.22): 0.1 (0.12) keeps
  // both, 0.2 (0.245) drops the upper waist (0.2 above the lower one) and keeps the lower (0.3 above the pole).
  auto by_distance = [&](double d) {
    SkeletonParams p;
    p.joint_merge_distance = d;
    std::vector<double> z;
    for (const auto& j : compute_skeleton(m, g, p).joints)
      if (j.type == JointType::constriction) z.push_back(j.position[2]);
    std::sort(z.begin(), z.end());
    return z;
  };
  CHECK(by_distance(0.1) == off);
  auto near = by_distance(0.2);
  REQUIRE(near.size() == 1);
  CHECK(near[0] == Approx(off[0]));
}

TEST_CASE("skeleton: signals are kept per arc", "[skeleton][graph]") {
  REEB_REQUIRE_REEBGRAPH();
  Mesh m = peanut(0.5);
  auto g = height_graph(m);
  ControlSkeleton sk = compute_skeleton(m, g);
  REQUIRE(sk.signals.size() == g.arcs.size());
  const ArcSignal& s = sk.signals[0];
  CHECK(s.g.values.size() == s.g_hat.values.size());
  CHECK(s.g.values.size() > 50);
  CHECK(s.minima.size() == 1);
  for (double x : s.g_hat.values) CHECK(std::isfinite(x));
}

TEST_CASE("skeleton: bad input throws", "[skeleton][graph]") {
  REEB_REQUIRE_REEBGRAPH();
  Mesh m = peanut(0.5);
  auto g = height_graph(m);
  Mesh other = test::icosphere(1);
  CHECK_THROWS_AS(compute_skeleton(other, g), InvalidInputError);
  auto g2 = g;
  g2.contour_field_sum.clear();
  CHECK_THROWS_AS(compute_skeleton(m, g2), InvalidInputError);
  SkeletonParams p;
  p.delta = -1;
  CHECK_THROWS_AS(compute_skeleton(m, g, p), InvalidInputError);
  p = {};
  p.joint_merge_radius = std::nan("");
  CHECK_THROWS_AS(compute_skeleton(m, g, p), InvalidInputError);
  p = {};
  p.joint_merge_distance = std::nan("");
  CHECK_THROWS_AS(compute_skeleton(m, g, p), InvalidInputError);
  p = {};
  p.base_merge_radius = std::nan("");
  CHECK_THROWS_AS(compute_skeleton(m, g, p), InvalidInputError);
  p = {};
  p.section_bend = std::nan("");
  CHECK_THROWS_AS(compute_skeleton(m, g, p), InvalidInputError);
  p = {};
  p.section_bend_reach = 0;
  CHECK_THROWS_AS(compute_skeleton(m, g, p), InvalidInputError);
  p = {};
  p.section_open_end = std::nan("");
  CHECK_THROWS_AS(compute_skeleton(m, g, p), InvalidInputError);
  Mesh bare = peanut(0.5);
  auto gb = g;
  CHECK_THROWS_AS(compute_skeleton(bare, gb), MissingAttributeError);
}
