#include <catch2/catch.hpp>

#include <cmath>

#include "reeb/mesh/attributes.h"
#include "reeb/mesh/curvature.h"
#include "reeb/mesh/errors.h"
#include "reeb/morse/morse.h"
#include "reeb/skeleton/cross_section.h"
#include "reeb/skeleton/skeleton.h"
#include "reebgraph_available.h"
#include "test_support.h"

using namespace reeb;
using namespace reeb::skeleton;

namespace {

/// A capsule of radius 0.08 along z over [0, 1] with a waist of relative depth `waist` at z = 0.3, bent by
/// `bend_deg` at z = 0.65 like a knee: rings above the joint rotate about the x axis through (0, 0, 0.65), the
/// rotation blended in smoothly over +-0.05 (linear blend skinning), so the inside of the bend is squeezed and
/// the girth of perpendicular sections stays about the same there.
Mesh bent_tube(double bend_deg, double waist, int around = 48, int rings = 240, double R = 0.08, double joint = 0.65) {
  const double h = 0.05, theta = bend_deg * M_PI / 180;
  auto radius = [&](double s) {
    double r = R;
    if (s < R) r = std::sqrt(std::max(0.0, R * R - (R - s) * (R - s)));
    if (s > 1 - R) r = std::sqrt(std::max(0.0, R * R - (s - 1 + R) * (s - 1 + R)));
    return r * (1 - waist * std::exp(-std::pow((s - 0.3) / 0.04, 2)));
  };
  auto place = [&](double x, double y, double s) {
    double t = std::clamp((s - (joint - h)) / (2 * h), 0.0, 1.0);
    double a = theta * t * t * (3 - 2 * t);
    double z = s - joint;
    return Vec3(x, y * std::cos(a) - z * std::sin(a), joint + y * std::sin(a) + z * std::cos(a));
  };
  return test::revolution_surface(radius, around, rings, place);
}

std::vector<int> all_faces(const Mesh& m) {
  std::vector<int> f;
  for (auto fh : m.faces()) f.push_back(fh.idx());
  return f;
}

}  // namespace

TEST_CASE("cross-section: a plane through a cylinder's axis point gives its circumference", "[skeleton][section]") {
  Mesh m = bent_tube(0, 0);
  SectionScratch s;
  const auto faces = all_faces(m);
  // Square cut: the ring polygon's perimeter (48 chords of a circle of radius 0.08).
  const double ring = 48 * 2 * 0.08 * std::sin(M_PI / 48);
  CHECK(section_perimeter(m, faces, Vec3(0, 0, 0.5), Vec3(0, 0, 1), s) == Approx(ring).epsilon(1e-3));
  const double disc = 0.5 * 48 * 0.08 * 0.08 * std::sin(2 * M_PI / 48);  // the ring polygon's area
  CHECK(section_loop(m, faces, Vec3(0, 0, 0.5), Vec3(0, 0, 1), s).area == Approx(disc).epsilon(1e-3));
  // Off-centre but inside: the same loop.
  CHECK(section_loop(m, faces, Vec3(0.05, 0, 0.5), Vec3(0, 0, 1), s).area == Approx(disc).epsilon(1e-3));
  // An oblique plane (45 degrees) is an ellipse: longer, as the f_I contours are at a bend.
  const double oblique = section_perimeter(m, faces, Vec3(0, 0, 0.5), Vec3(0, 1, 1), s);
  CHECK(oblique > 1.2 * ring);
  CHECK(oblique < 1.25 * ring);  // ellipse of semi-axes r and r sqrt(2): 1.2158 x the circle
  // A point outside the tube is surrounded by no loop.
  CHECK(std::isnan(section_perimeter(m, faces, Vec3(0.5, 0, 0.5), Vec3(0, 0, 1), s)));
  // Faces that do not close the loop: none.
  std::vector<int> half;
  for (auto fh : m.faces())
    if (m.calc_face_centroid(fh)[0] > 0) half.push_back(fh.idx());
  CHECK(std::isnan(section_perimeter(m, half, Vec3(0, 0, 0.5), Vec3(0, 0, 1), s)));
  CHECK(std::isnan(section_perimeter(m, faces, Vec3(0, 0, 0.5), Vec3(0, 0, 0), s)));
}

// The seventh session saw these fail (1 extra constriction on the straight tube without a waist, 2 at 30 and 60
// degrees, 2 instead of 1 with the waist): every extra one lay at a tip, f_I 0.95, where the axis bends to the tip
// vertex and the last planes cut the cap obliquely (the girth rose again from 0.15 to 0.30). arc_sections now drops
// the sections within their own radius of an extremum end (eighth session).
TEST_CASE("cross-section: a bent tube with one waist has one section constriction at every bend 0-60 degrees",
          "[skeleton][section]") {
  REEB_REQUIRE_REEBGRAPH();
  for (double bend : {0.0, 15.0, 30.0, 45.0, 60.0}) {
    INFO("bend " << bend << " degrees");
    Mesh m = bent_tube(bend, 0.3);
    PipelineParams p;
    p.skeleton.section_prominence = 0.03;
    ControlSkeleton sk = extract_skeleton(m, p);
    REQUIRE(sk.count(JointType::constriction) == 1);
    for (const auto& j : sk.joints)
      if (j.type == JointType::constriction) {
        CHECK(std::abs(j.position[2] - 0.3) < 0.05);  // at the waist, not at the bend (z 0.65)
        CHECK(std::hypot(j.position[0], j.position[1]) < 0.03);
      }
    bool kept = false;
    for (const auto& s : sk.signals) kept = kept || !s.section.values.empty();
    CHECK(kept);
  }
}

TEST_CASE("cross-section: without a waist a bent tube has no section constriction", "[skeleton][section]") {
  REEB_REQUIRE_REEBGRAPH();
  for (double bend : {0.0, 30.0, 60.0}) {
    INFO("bend " << bend << " degrees");
    Mesh m = bent_tube(bend, 0.0);
    PipelineParams p;
    p.skeleton.section_prominence = 0.03;
    CHECK(extract_skeleton(m, p).count(JointType::constriction) == 0);
  }
}

TEST_CASE("cross-section: toward a tip the girth of a straight capsule only falls (the cap's sections are dropped)",
          "[skeleton][section]") {
  REEB_REQUIRE_REEBGRAPH();
  Mesh m = bent_tube(0, 0);
  compute_curvature(m);
  morse::compute_morse_function(m);
  const auto fprop = require(m, attr::morse_f_initial);
  std::vector<double> fi(m.n_vertices());
  for (auto v : m.vertices()) fi[v.idx()] = fprop[v];
  const reebgraph::ReebGraph g = reebgraph::compute_reeb_graph(m);
  LowPassFilter filter;
  SectionScratch s;
  int tips = 0;
  for (const auto& arc : g.arcs) {
    if (g.nodes[arc.to].type != reebgraph::NodeType::maximum || arc.vertices.size() < 100) continue;
    ++tips;
    const SectionSignal sig = arc_sections(m, g, arc.id, fi, {}, filter, s);
    REQUIRE(sig.girth.values.size() > 100);
    CHECK(sig.cap_dropped > 0);
    // Over the last third of the arc (the cap and the tube before it) the raw girth never rises by more than 1 %.
    // Before the drop it rose from 0.15 to 0.30 over the last 0.02 of f_I.
    const auto& v = sig.girth.values;
    for (std::size_t i = 2 * v.size() / 3; i + 1 < v.size(); ++i) {
      INFO("arc " << arc.id << " sample " << i << " of " << v.size());
      CHECK(v[i + 1] <= v[i] * 1.01);
    }
    const double mid = v[v.size() / 2];
    CHECK(mid == Approx(2 * std::sqrt(0.5 * 48 * 0.08 * 0.08 * std::sin(2 * M_PI / 48) * M_PI)).epsilon(0.02));
  }
  CHECK(tips == 2);
}

TEST_CASE("cross-section: bad input throws", "[skeleton][section]") {
  REEB_REQUIRE_REEBGRAPH();
  Mesh m = bent_tube(0, 0, 16, 40);
  reebgraph::ReebGraph g;
  LowPassFilter filter;
  SectionScratch s;
  CHECK_THROWS_AS(arc_sections(m, g, 0, {}, {}, filter, s), InvalidInputError);
}


namespace {

/// A capsule along z over [0, 1] whose radius tapers linearly from 0.1 to 0.05 (like a finger) with, when `dip` > 0,
/// a joint at z = 0.3 (off the middle, where the root's two arcs meet): the radius `dip` (relative) below the taper there, over +-0.05. With dip <= 0.035 the radius
/// still falls monotonically (the taper's slope exceeds the dip's rise), so the girth has no local minimum there:
/// the joint is only a pause of the taper (ninth session: the PSB hands' fingers and the CGAL hand's thumb).
Mesh tapered_finger(double dip, int around = 48, int rings = 240) {
  auto radius = [&](double s) {
    double r = (0.1 - 0.05 * s) * (1 - dip * std::exp(-std::pow((s - 0.3) / 0.05, 2)));
    const double c0 = 0.1, c1 = 0.05;  // cap lengths at both ends
    if (s < c0) r *= std::sqrt(std::max(0.0, 1 - std::pow(1 - s / c0, 2)));
    if (s > 1 - c1) r *= std::sqrt(std::max(0.0, 1 - std::pow((s - 1 + c1) / c1, 2)));
    return r;
  };
  return test::revolution_surface(radius, around, rings);
}

}  // namespace

TEST_CASE("cross-section: a tapering finger's joint without a girth minimum is found by section_taper only",
          "[skeleton][section]") {
  REEB_REQUIRE_REEBGRAPH();
  {
    // The radius profile itself has no interior local minimum (the test's premise).
    double prev = INFINITY;
    bool monotone = true;
    for (double s = 0.12; s < 0.94; s += 0.002) {
      const double r = (0.1 - 0.05 * s) * (1 - 0.03 * std::exp(-std::pow((s - 0.3) / 0.05, 2)));
      monotone = monotone && r < prev;
      prev = r;
    }
    REQUIRE(monotone);
  }
  PipelineParams p;
  p.skeleton.section_prominence = 0.02;
  {
    Mesh m = tapered_finger(0.03);
    CHECK(extract_skeleton(m, p).count(JointType::constriction) == 0);  // the prominence rule alone misses it
  }
  p.skeleton.section_taper = 0.01;
  {
    Mesh m = tapered_finger(0.03);
    ControlSkeleton sk = extract_skeleton(m, p);
    REQUIRE(sk.count(JointType::constriction) == 1);
    for (const auto& j : sk.joints)
      if (j.type == JointType::constriction) CHECK(std::abs(j.position[2] - 0.3) < 0.05);
  }
  {
    Mesh m = tapered_finger(0.0);  // a plain linear taper has no joint
    CHECK(extract_skeleton(m, p).count(JointType::constriction) == 0);
  }
}

TEST_CASE("chord_depth: zero on a line, positive in a valley, NaN past the ends", "[skeleton][filter]") {
  UniformSignal line, valley;
  line.start = valley.start = 0;
  line.step = valley.step = 0.01;
  for (int i = 0; i <= 100; ++i) {
    line.values.push_back(1 - 0.5 * i * 0.01);
    valley.values.push_back(0.5 + std::pow(i * 0.01 - 0.5, 2));
  }
  CHECK(chord_depth(line, 50, 0.1) == Approx(0).margin(1e-12));
  CHECK(chord_depth(valley, 50, 0.1) == Approx(0.01).epsilon(1e-9));  // (0.1^2 + 0.1^2) / 2 above the bottom
  // Between samples the signal is interpolated linearly: at 0.5 +- 0.105, halfway between 0.1^2 and 0.11^2.
  CHECK(chord_depth(valley, 50, 0.105) == Approx(0.5 * (0.01 + 0.0121)).epsilon(1e-9));
  CHECK(std::isnan(chord_depth(valley, 5, 0.1)));
  CHECK(std::isnan(chord_depth(valley, 95, 0.1)));
  CHECK_THROWS_AS(chord_depth(valley, 101, 0.1), InvalidInputError);
  // girth_minima: the line has no candidate, the valley one at its bottom, from either rule.
  CHECK(girth_minima(line, 0.1, 0.02, 0.01, 0.1, 0, 100).empty());
  const auto v = girth_minima(valley, 0.1, 0.0, 0.0, 0.1, 0, 100);
  REQUIRE(v.size() == 1);
  CHECK(v[0] == 50);
}

TEST_CASE("axis_turning: the corner's angle at an L, zero on straight parts, NaN where a chord leaves the range",
          "[skeleton][section]") {
  // An axis along x for s in [0, 1], then turned by 50 degrees in the xy plane; girth 2 pi * 0.1 (radius 0.1).
  const double theta = 50 * M_PI / 180, step = 0.005;
  std::vector<Vec3> axis;
  UniformSignal girth;
  girth.start = 0;
  girth.step = step;
  for (int i = 0; i <= 400; ++i) {
    const double s = i * step;
    axis.push_back(s <= 1 ? Vec3(s, 0, 0) : Vec3(1 + (s - 1) * std::cos(theta), (s - 1) * std::sin(theta), 0));
    girth.values.push_back(2 * M_PI * 0.1);
  }
  const AxisTurning turning = axis_turning(girth, axis, 0, 400, 2.0);  // chords of 0.2 each side
  const auto& t = turning.angle;
  CHECK(t[200] == Approx(theta).epsilon(1e-9));
  CHECK(std::abs(static_cast<int>(turning.from[200]) - 160) <= 1);  // 0.2 of length: 40 samples, +-1 for rounding
  CHECK(std::abs(static_cast<int>(turning.to[200]) - 240) <= 1);
  CHECK(t[100] == Approx(0).margin(1e-6));
  CHECK(t[300] == Approx(0).margin(1e-6));
  CHECK(std::isnan(t[10]));   // 0.05 from the start: no chord of 0.2 before it
  CHECK(std::isnan(t[395]));
  // Inside a narrower measured range the chords must stay in it too.
  const auto u = axis_turning(girth, axis, 150, 400, 2.0).angle;
  CHECK(std::isnan(u[180]));
  CHECK(u[200] == Approx(theta).epsilon(1e-9));
  // bend_maxima: the corner (a flat top of equal angles: once), not when below the threshold, and not within
  // delta of a girth minimum that is already there.
  const auto b = bend_maxima(turning, step, 0.1, 40 * M_PI / 180, {});
  REQUIRE(b.size() == 1);
  CHECK(std::abs(static_cast<int>(b[0]) - 200) <= 1);
  CHECK(bend_maxima(turning, step, 0.1, 55 * M_PI / 180, {}).empty());
  CHECK(bend_maxima(turning, step, 0.1, 40 * M_PI / 180, {185}).empty());
  CHECK(bend_maxima(turning, step, 0.1, 40 * M_PI / 180, {100}).size() == 1);
  // A girth minimum inside the corner's chords (160-240) and half again (140-260) but farther than delta (20
  // samples): the same joint; beyond that, another one.
  CHECK(bend_maxima(turning, step, 0.1, 40 * M_PI / 180, {235}).empty());
  CHECK(bend_maxima(turning, step, 0.1, 40 * M_PI / 180, {255}).empty());
  CHECK(bend_maxima(turning, step, 0.1, 40 * M_PI / 180, {265}).size() == 1);
}

TEST_CASE("cross-section: a bent tube without a waist gets one constriction at the bend from section_bend only",
          "[skeleton][section]") {
  REEB_REQUIRE_REEBGRAPH();
  PipelineParams p;
  p.skeleton.section_prominence = 0.03;
  p.skeleton.section_bend = 30;
  p.skeleton.section_bend_reach = 2;
  // A rod of radius 0.05 bent at z = 0.8 (the root is at its middle: the bend lies 0.3 from the saddle and 0.2
  // from the tip, so chords of two radii fit on both sides).
  for (double bend : {0.0, 15.0}) {
    INFO("bend " << bend << " degrees");
    Mesh m = bent_tube(bend, 0.0, 48, 320, 0.05, 0.8);
    CHECK(extract_skeleton(m, p).count(JointType::constriction) == 0);
  }
  for (double bend : {45.0, 60.0, 90.0}) {
    INFO("bend " << bend << " degrees");
    Mesh m = bent_tube(bend, 0.0, 48, 320, 0.05, 0.8);
    ControlSkeleton sk = extract_skeleton(m, p);
    REQUIRE(sk.count(JointType::constriction) == 1);
    for (const auto& j : sk.joints)
      if (j.type == JointType::constriction) {
        // The joint's point (0, 0, 0.8), where the blended rotation is centred.
        CHECK((j.position - Vec3(0, 0, 0.8)).norm() < 0.05);
      }
    // With a waist too: both, the waist from the girth, the bend from the axis.
    Mesh w = bent_tube(bend, 0.3, 48, 320, 0.05, 0.8);
    CHECK(extract_skeleton(w, p).count(JointType::constriction) == 2);
  }
  PipelineParams girth_only = p;  // without the rule the bend is not a constriction: the girth stays the same
  girth_only.skeleton.section_bend = 0;
  Mesh m = bent_tube(60, 0.0, 48, 320, 0.05, 0.8);
  CHECK(extract_skeleton(m, girth_only).count(JointType::constriction) == 0);
}

TEST_CASE("open_end_minimum: a plateau that rises beyond the band's first sample, not a falling or rippling one",
          "[skeleton][filter]") {
  UniformSignal neck, arm, ripple;
  neck.step = arm.step = ripple.step = 0.01;
  for (int i = 0; i <= 100; ++i) {
    const double x = i * 0.01;
    neck.values.push_back(x < 0.3 ? 0.34 : 0.34 + 0.5 * (x - 0.3));  // flat, then widening into the head
    arm.values.push_back(0.54 - 0.2 * x);                              // narrowing away from the body
    ripple.values.push_back(0.5 + 0.004 * std::sin(20 * x) - 0.1 * x);  // 0.8 % ripples on a falling girth
  }
  CHECK(open_end_minimum(neck, 0, 100, 0.1));
  CHECK(open_end_minimum(neck, 10, 100, 0.1));
  CHECK_FALSE(open_end_minimum(neck, 0, 100, 2.0));  // rises by 103 %, not 200 %
  CHECK_FALSE(open_end_minimum(neck, 0, 20, 0.1));   // the band ends on the plateau: no rise inside it
  CHECK_FALSE(open_end_minimum(arm, 0, 100, 0.1));
  CHECK_FALSE(open_end_minimum(ripple, 0, 100, 0.1));
  CHECK_FALSE(open_end_minimum(neck, 100, 100, 0.1));
}
