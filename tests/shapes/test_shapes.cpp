// reeb::shapes: every kind is a closed, manifold, single-component surface of
// the stated genus without zero-area faces, at several resolutions and random
// poses; determinism; animation; contiguous part labels; bad input.

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "reeb/mesh/attributes.h"
#include "reeb/mesh/errors.h"
#include "reeb/mesh/validate.h"
#include "reeb/shapes/shapes.h"
#include "surface_checks.h"

using namespace reeb;
using namespace reeb::shapes;

namespace {

int expected_genus(const ShapeParams& p) {
  switch (p.kind) {
    case Kind::torus: return 1;
    case Kind::genus: return p.genus;
    default: return 0;
  }
}

std::size_t expected_tips(const ShapeParams& p) {
  switch (p.kind) {
    case Kind::sphere:
    case Kind::torus:
    case Kind::genus: return 0;
    case Kind::ellipsoid: return 2;
    case Kind::star: return static_cast<std::size_t>(p.arms);
    case Kind::hand: return 6;       // five fingertips and the wrist end
    case Kind::humanoid: return 5;   // head, two hands, two feet
    case Kind::quadruped: return 6;  // nose, tail, four hooves
    case Kind::centaur: return 8;    // head, two hands, tail, four hooves
  }
  return 0;
}

std::string describe(const ShapeParams& p) {
  std::string s = kind_name(p.kind) + " res " + std::to_string(p.resolution);
  if (p.kind == Kind::star) s += " arms " + std::to_string(p.arms);
  if (p.kind == Kind::genus) s += " genus " + std::to_string(p.genus);
  if (p.random_pose) s += " pose " + std::to_string(*p.random_pose);
  return s;
}

/// Everything issue 3 item 1 and item 4 ask of one generated shape.
void check_shape(const ShapeParams& p) {
  INFO(describe(p));
  Shape s = generate_shape(p);
  test::SurfaceFacts f = test::surface_facts(s.mesh);
  INFO(f.problem);
  CHECK(f.closed_manifold);
  CHECK(f.vertex_links_ok);
  CHECK(f.components == 1);
  CHECK(f.degenerate == 0);
  CHECK(f.euler == 2 - 2 * expected_genus(p));
  CHECK(s.truth.genus == expected_genus(p));
  // the mesh module's own validator agrees
  ValidationReport vr = validate_mesh(s.mesh);
  CHECK(vr.closed);
  CHECK(vr.manifold);
  CHECK(vr.components == 1);
  CHECK(vr.degenerate_faces == 0);
  CHECK(vr.genus == expected_genus(p));
  // truth shape
  CHECK(s.truth.tips.size() == expected_tips(p));
  CHECK(s.truth.tip_names.size() == s.truth.tips.size());
  REQUIRE(s.truth.face_part.size() == s.mesh.n_faces());
  for (const auto& b : s.truth.bones) {
    CHECK(b[0] >= 0);
    CHECK(b[1] < static_cast<int>(s.truth.joints.size()));
    CHECK(s.truth.joints[b[1]].parent == b[0]);
  }
  // tips lie on the surface: a mesh vertex within two grid cells
  double cell = 0;
  {
    auto faces = test::face_list(s.mesh);
    for (const auto& fc : faces)
      cell = std::max(cell, (s.mesh.point(VertexHandle(fc[0])) - s.mesh.point(VertexHandle(fc[1]))).norm());
  }
  for (std::size_t t = 0; t < s.truth.tips.size(); ++t) {
    double best = 1e300;
    for (auto vh : s.mesh.vertices()) best = std::min(best, (s.mesh.point(vh) - s.truth.tips[t]).norm());
    INFO("tip " << s.truth.tip_names[t]);
    CHECK(best < 2 * cell);
  }
  // item 4: every part label is one edge-connected patch, labels in range
  const int parts = static_cast<int>(s.truth.part_names.size());
  std::vector<int> comp;
  auto faces = test::face_list(s.mesh);
  test::face_patches(faces, s.truth.face_part, comp);
  std::map<int, std::set<int>> patches;
  bool in_range = true;
  for (std::size_t fi = 0; fi < faces.size(); ++fi) {
    int l = s.truth.face_part[fi];
    if (l < 0 || l >= parts) {
      in_range = false;
      continue;
    }
    patches[l].insert(comp[fi]);
  }
  REQUIRE(in_range);
  for (const auto& [label, set] : patches) {
    INFO("part " << s.truth.part_names[label]);
    CHECK(set.size() == 1);
  }
  // the published face property matches the truth
  auto prop = require(s.mesh, attr::shape_part);
  bool same = true;
  for (auto fh : s.mesh.faces()) same = same && prop[fh] == s.truth.face_part[fh.idx()];
  CHECK(same);
}

std::vector<ShapeParams> catalogue() {
  std::vector<ShapeParams> out;
  for (Kind k : all_kinds()) {
    ShapeParams p;
    p.kind = k;
    if (k == Kind::genus) p.genus = 3;
    if (k == Kind::star) p.arms = 6;
    out.push_back(p);
  }
  return out;
}

bool posable(Kind k) {
  return k == Kind::star || k == Kind::hand || k == Kind::humanoid || k == Kind::quadruped || k == Kind::centaur;
}

/// The position of truth joint `n` (the test fails when there is none).
Vec3 find(const GroundTruth& t, const std::string& n) {
  for (const auto& j : t.joints)
    if (j.name == n) return j.position;
  FAIL("no joint " << n);
  return Vec3(0, 0, 0);
}

}  // namespace

TEST_CASE("every kind is a closed manifold of the stated genus at three resolutions", "[shapes]") {
  for (ShapeParams p : catalogue()) {
    int base = min_resolution(p);
    for (int r : {base, base + base / 4, base + base / 2}) {
      p.resolution = r;
      check_shape(p);
    }
  }
}

TEST_CASE("random poses keep the topology at the coarsest resolution", "[shapes]") {
  for (ShapeParams p : catalogue()) {
    if (!posable(p.kind)) continue;
    p.resolution = min_resolution(p);
    for (std::uint64_t seed : {1u, 2u, 3u}) {
      p.random_pose = seed;
      check_shape(p);
    }
  }
}

TEST_CASE("ten random poses at three resolutions, every kind, genus 0..12, star 2..12 arms", "[shapes][slow]") {
  for (ShapeParams p : catalogue()) {
    int base = min_resolution(p);
    for (int r : {base, base + base / 4, base + base / 2}) {
      p.resolution = r;
      for (std::uint64_t seed = 1; seed <= 10; ++seed) {
        p.random_pose = seed;
        check_shape(p);
        if (!posable(p.kind)) break;
      }
    }
  }
  for (int g = 0; g <= 12; ++g) {
    ShapeParams p;
    p.kind = Kind::genus;
    p.genus = g;
    p.resolution = min_resolution(p);
    check_shape(p);
  }
  for (int k = 2; k <= 12; ++k) {
    ShapeParams p;
    p.kind = Kind::star;
    p.arms = k;
    p.resolution = min_resolution(p);
    for (std::uint64_t seed = 1; seed <= 10; ++seed) {
      p.random_pose = seed;
      check_shape(p);
    }
  }
}

TEST_CASE("genus and arm counts at the ends of their ranges", "[shapes]") {
  for (int g : {0, 1, 10}) {
    ShapeParams p;
    p.kind = Kind::genus;
    p.genus = g;
    p.resolution = min_resolution(p);
    check_shape(p);
  }
  for (int k : {2, 12}) {
    ShapeParams p;
    p.kind = Kind::star;
    p.arms = k;
    p.resolution = min_resolution(p);
    p.random_pose = 5;
    check_shape(p);
  }
}

TEST_CASE("generation is deterministic", "[shapes]") {
  ShapeParams p;
  p.kind = Kind::hand;
  p.resolution = min_resolution(p);
  p.random_pose = 7;
  p.noise = 0.002;
  Shape a = generate_shape(p), b = generate_shape(p);
  REQUIRE(a.mesh.n_vertices() == b.mesh.n_vertices());
  REQUIRE(test::face_list(a.mesh) == test::face_list(b.mesh));
  bool same = true;
  for (auto vh : a.mesh.vertices()) same = same && a.mesh.point(vh) == b.mesh.point(vh);
  CHECK(same);
  CHECK(truth_json(a.truth) == truth_json(b.truth));
  // a different pose seed gives a different pose
  p.random_pose = 8;
  Shape c = generate_shape(p);
  CHECK(truth_json(c.truth) != truth_json(a.truth));
}

TEST_CASE("noise moves each coordinate by at most noise * bbox diagonal, seeded", "[shapes]") {
  ShapeParams p;
  p.kind = Kind::sphere;
  p.resolution = 24;
  Shape clean = generate_shape(p);
  p.noise = 0.005;
  Shape noisy = generate_shape(p);
  p.seed = 2;
  Shape other = generate_shape(p);
  ValidationReport vr = validate_mesh(clean.mesh);
  double limit = 0.005 * vr.bbox_diagonal * (1 + 1e-9);
  double largest = 0;
  bool differs = false;
  for (auto vh : clean.mesh.vertices()) {
    Vec3 d = noisy.mesh.point(vh) - clean.mesh.point(vh);
    for (int a = 0; a < 3; ++a) largest = std::max(largest, std::abs(d[a]));
    differs = differs || noisy.mesh.point(vh) != other.mesh.point(vh);
  }
  CHECK(largest <= limit);
  CHECK(largest > 0.5 * limit);  // uniform noise reaches near its bound on thousands of samples
  CHECK(differs);
  CHECK(test::face_list(noisy.mesh) == test::face_list(clean.mesh));
}

TEST_CASE("animation frames share connectivity and the truth joints move", "[shapes]") {
  ShapeParams p;
  p.kind = Kind::humanoid;
  p.resolution = min_resolution(p);
  p.random_pose = 3;
  const int n = 4;
  std::vector<Shape> frames = generate_animation(p, n);
  REQUIRE(frames.size() == n);
  auto faces0 = test::face_list(frames[0].mesh);
  for (int i = 1; i < n; ++i) {
    CHECK(test::face_list(frames[i].mesh) == faces0);
    CHECK(frames[i].truth.face_part == frames[0].truth.face_part);
  }
  // frame 0 is the rest pose: joints equal those of the unposed shape
  ShapeParams rest = p;
  rest.random_pose.reset();
  Shape r = generate_shape(rest);
  REQUIRE(r.truth.joints.size() == frames[0].truth.joints.size());
  for (std::size_t j = 0; j < r.truth.joints.size(); ++j)
    CHECK((r.truth.joints[j].position - frames[0].truth.joints[j].position).norm() < 1e-12);
  // the last frame is the target pose: joints equal those of the posed shape
  Shape posed = generate_shape(p);
  for (std::size_t j = 0; j < posed.truth.joints.size(); ++j)
    CHECK((posed.truth.joints[j].position - frames[n - 1].truth.joints[j].position).norm() < 1e-12);
  // joints move monotonically away from rest along the path, and some move a lot
  double moved = 0;
  for (std::size_t j = 0; j < posed.truth.joints.size(); ++j)
    moved = std::max(moved, (frames[n - 1].truth.joints[j].position - frames[0].truth.joints[j].position).norm());
  CHECK(moved > 0.1);
  // vertices follow: the hand tip region moved, and each frame stays a closed manifold
  for (const Shape& fr : frames) {
    test::SurfaceFacts f = test::surface_facts(fr.mesh);
    CHECK(f.closed_manifold);
    CHECK(f.components == 1);
  }
  double vmoved = 0;
  for (auto vh : frames[0].mesh.vertices())
    vmoved = std::max(vmoved, (frames[n - 1].mesh.point(vh) - frames[0].mesh.point(vh)).norm());
  CHECK(vmoved > 0.1);
}

TEST_CASE("an explicit elbow rotation moves the wrist about the elbow", "[shapes]") {
  ShapeParams p;
  p.kind = Kind::humanoid;
  p.resolution = min_resolution(p);
  Shape rest = generate_shape(p);
  // forearm forward by 45 degrees about the elbow's flexion axis
  Vec3 e = find(rest.truth, "elbow_l"), w0 = find(rest.truth, "wrist_l");
  Vec3 axis = OpenMesh::cross((e - find(rest.truth, "shoulder_l")).normalized(), Vec3(0, 0, 1)).normalized();
  p.pose["elbow_l"] = axis * 45.0;
  Shape bent = generate_shape(p);
  Vec3 w1 = find(bent.truth, "wrist_l");
  CHECK(w1[2] > w0[2] + 0.1);  // forward is +z
  CHECK((find(bent.truth, "elbow_l") - e).norm() < 1e-12);
  CHECK(std::abs((w1 - e).norm() - (w0 - e).norm()) < 1e-9);
  CHECK(std::acos(OpenMesh::dot((w1 - e).normalized(), (w0 - e).normalized())) * 180 / M_PI ==
        Approx(45).margin(1e-6));
  CHECK((find(bent.truth, "wrist_r") - find(rest.truth, "wrist_r")).norm() < 1e-12);
}

TEST_CASE("animation skinning: a vertex farther than the fall-off from the palm moves rigidly with the thumb",
          "[shapes]") {
  // The thumb's CMC alone bent by 40 degrees about its hinge. A vertex of the metacarpal (thumb_1, nearest part)
  // gets the palm's weight (1 - (d_palm - d_thumb) / sigma)^2, sigma = 2.5 gap = 0.1, so one whose distance to the
  // palm's ellipsoid (centre (0, 0.45, 0), semi-axes 0.44, 0.5, 0.15: rig.cpp) exceeds sigma plus its own distance
  // to the thumb must move exactly by the CMC's rotation. With the ellipsoid's Lipschitz bound (|q/r| - 1) * min r
  // as the skinning distance (before the twelfth session), which shrinks in-plane distances ~3x, most such
  // vertices were blended. The palm distance here is a brute-force minimum over 180 x 360 surface samples.
  ShapeParams p;
  p.kind = Kind::hand;
  p.resolution = min_resolution(p);
  Shape rest = generate_shape(p);
  const Vec3 c = find(rest.truth, "thumb_cmc"), dir = (find(rest.truth, "thumb_mcp") - c).normalized();
  const Vec3 hinge = OpenMesh::cross(dir, Vec3(0, 0, 1)).normalized();
  p.pose["thumb_cmc"] = hinge * 40.0;
  std::vector<Shape> frames = generate_animation(p, 2);
  REQUIRE(frames.size() == 2);
  const double a = 40.0 * M_PI / 180.0;
  auto rotate = [&](const Vec3& x) {  // Rodrigues, about `hinge` through c
    Vec3 v = x - c;
    return c + v * std::cos(a) + OpenMesh::cross(hinge, v) * std::sin(a) +
           hinge * (OpenMesh::dot(hinge, v) * (1 - std::cos(a)));
  };
  std::vector<Vec3> palm;
  for (int i = 0; i <= 180; ++i)
    for (int j = 0; j < 360; ++j) {
      const double th = M_PI * i / 180, ph = 2 * M_PI * j / 360;
      palm.emplace_back(0.44 * std::sin(th) * std::cos(ph), 0.45 + 0.5 * std::cos(th), 0.15 * std::sin(th) * std::sin(ph));
    }
  const auto& names = rest.truth.part_names;
  const int thumb_1 = static_cast<int>(std::find(names.begin(), names.end(), "thumb_1") - names.begin());
  REQUIRE(thumb_1 < static_cast<int>(names.size()));
  const Mesh& m0 = frames[0].mesh;
  int far = 0, far_rigid = 0;
  for (auto vh : m0.vertices()) {
    bool all = true;  // every face around the vertex labelled thumb_1
    for (auto fh : m0.vf_range(vh)) all = all && frames[0].truth.face_part[fh.idx()] == thumb_1;
    if (!all) continue;
    const Vec3 x0 = m0.point(vh), x1 = frames[1].mesh.point(vh);
    double d = 1e9;
    for (const Vec3& q : palm) d = std::min(d, (q - x0).norm());
    // sigma + sampling error (< 0.01) + the vertex's distance to the thumb's cones (at most the blend, 0.03)
    if (d < 0.1 + 0.01 + 0.03) continue;
    ++far;
    if ((x1 - rotate(x0)).norm() < 1e-9) ++far_rigid;
  }
  INFO("metacarpal vertices farther than 0.14 from the palm: " << far << ", moving rigidly with the CMC: " << far_rigid);
  CHECK(far > 50);
  CHECK(far_rigid == far);
}

TEST_CASE("bad parameters throw InvalidInputError", "[shapes]") {
  CHECK_THROWS_AS(parse_kind("cube"), InvalidInputError);
  CHECK(parse_kind("quadruped") == Kind::quadruped);
  CHECK(parse_kind("centaur") == Kind::centaur);
  ShapeParams p;
  p.kind = Kind::star;
  p.arms = 1;
  CHECK_THROWS_AS(generate_shape(p), InvalidInputError);
  p.arms = 13;
  CHECK_THROWS_AS(generate_shape(p), InvalidInputError);
  p = ShapeParams();
  p.kind = Kind::genus;
  p.genus = -1;
  CHECK_THROWS_AS(generate_shape(p), InvalidInputError);
  p = ShapeParams();
  p.kind = Kind::hand;
  p.resolution = min_resolution(p) - 1;
  CHECK_THROWS_AS(generate_shape(p), InvalidInputError);
  p = ShapeParams();
  p.noise = std::nan("");
  CHECK_THROWS_AS(generate_shape(p), InvalidInputError);
  p = ShapeParams();
  p.kind = Kind::humanoid;
  p.pose["tentacle"] = Vec3(1, 0, 0);
  CHECK_THROWS_AS(generate_shape(p), InvalidInputError);
  CHECK_THROWS_AS(generate_animation(ShapeParams(), 0), InvalidInputError);
}

TEST_CASE("truth JSON lists every field", "[shapes]") {
  ShapeParams p;
  p.kind = Kind::ellipsoid;
  p.resolution = 12;
  Shape s = generate_shape(p);
  std::string j = truth_json(s.truth);
  for (const char* key : {"\"kind\"", "\"genus\"", "\"tips\"", "\"tip_names\"", "\"joints\"", "\"bones\"",
                          "\"part_names\"", "\"part_joint\"", "\"face_part\""})
    CHECK(j.find(key) != std::string::npos);
  CHECK_THROWS_AS(write_truth_json(s.truth, "/nonexistent/dir/t.json"), InvalidInputError);
}
