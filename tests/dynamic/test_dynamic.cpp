// Tests of reeb::dynamic: animation loading, L_d (eq. 8.2), elastic contours.
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <iterator>
#include <map>
#include <filesystem>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "reeb/dynamic/animation.h"
#include "reeb/dynamic/motion.h"
#include "reeb/mesh/attributes.h"
#include "reeb/mesh/errors.h"
#include "reeb/mesh/io.h"
#include "test_support.h"
#if __has_include("reeb/shapes/shapes.h")
#include "reeb/shapes/shapes.h"
#define TEST_HAS_SHAPES 1
#endif

using namespace reeb;
using namespace reeb::dynamic;

namespace {

constexpr double kPi = 3.14159265358979323846;

/// A closed tube along x in [-L/2, L/2] (rings of n vertices, radius r, fan caps at both ends).
Mesh tube(int rings, int n, double L, double r) {
  Mesh m;
  std::vector<std::vector<VertexHandle>> ring(rings);
  for (int i = 0; i < rings; ++i) {
    const double x = -L / 2 + L * i / (rings - 1);
    for (int k = 0; k < n; ++k) {
      const double a = 2 * kPi * k / n;
      ring[i].push_back(m.add_vertex(Vec3(x, r * std::cos(a), r * std::sin(a))));
    }
  }
  for (int i = 0; i + 1 < rings; ++i)
    for (int k = 0; k < n; ++k) {
      const int k1 = (k + 1) % n;
      m.add_face(ring[i][k], ring[i][k1], ring[i + 1][k1]);
      m.add_face(ring[i][k], ring[i + 1][k1], ring[i + 1][k]);
    }
  const VertexHandle c0 = m.add_vertex(Vec3(-L / 2 - r, 0, 0)), c1 = m.add_vertex(Vec3(L / 2 + r, 0, 0));
  for (int k = 0; k < n; ++k) {
    const int k1 = (k + 1) % n;
    m.add_face(c0, ring[0][k1], ring[0][k]);
    m.add_face(c1, ring[rings - 1][k], ring[rings - 1][k1]);
  }
  return m;
}

Vec3 rotate_z(const Vec3& p, const Vec3& c, double ang) {
  const double cs = std::cos(ang), sn = std::sin(ang);
  const Vec3 d = p - c;
  return c + Vec3(cs * d[0] - sn * d[1], sn * d[0] + cs * d[1], d[2]);
}

/// Frames of `rest` bent about the z axis at x = joint: points with x > joint + w
/// rotate by the full angle, points with x < joint - w stay, and a linear blend in between.
std::vector<Mesh> bend_frames(const Mesh& rest, double joint, double w, double degrees, int frames) {
  std::vector<Mesh> out;
  for (int t = 0; t < frames; ++t) {
    const double ang = degrees * kPi / 180 * t / (frames - 1);
    Mesh m = rest;
    for (auto v : m.vertices()) {
      const Vec3 p = rest.point(v);
      const double s = std::clamp((p[0] - (joint - w)) / (2 * w), 0.0, 1.0);
      const Vec3 q = rotate_z(p, Vec3(joint, 0, 0), ang);
      m.set_point(v, p * (1 - s) + q * s);
    }
    out.push_back(std::move(m));
  }
  return out;
}

/// analyze_motion rejects `params` (InvalidInputError) on a small bent tube.
void check_rejected(const MotionParams& params) {
  Mesh m = tube(10, 8, 2.0, 0.2);
  Animation anim = animation_from_meshes(bend_frames(m, 0.0, 0.2, 40, 3));
  CHECK_THROWS_AS(analyze_motion(anim, params), InvalidInputError);
}

}  // namespace

TEST_CASE("natural order and folder listing", "[dynamic]") {
  CHECK(natural_less("frame2.obj", "frame10.obj"));
  CHECK_FALSE(natural_less("frame10.obj", "frame2.obj"));
  CHECK(natural_less("a", "ab"));
  CHECK(natural_less("f_009", "f_010"));
  CHECK_FALSE(natural_less("x", "x"));
  const std::string dir = test::scratch_dir("dynamic_list");
  const Mesh t = test::tetrahedron();
  for (const char* name : {"f10.off", "f2.off", "f1.obj"}) save_mesh(t, dir + "/" + name);
  test::write_text(dir + "/notes.txt", "not a mesh");
  const auto files = list_frames(dir);
  REQUIRE(files.size() == 3);
  CHECK(std::filesystem::path(files[0]).filename() == "f1.obj");
  CHECK(std::filesystem::path(files[1]).filename() == "f2.off");
  CHECK(std::filesystem::path(files[2]).filename() == "f10.off");
  CHECK_THROWS_AS(list_frames(dir + "/missing"), InvalidInputError);
  const std::string empty = test::scratch_dir("dynamic_list_empty");
  CHECK_THROWS_AS(list_frames(empty), InvalidInputError);
}

TEST_CASE("loading: connectivity mismatch names the frame", "[dynamic]") {
  const std::string dir = test::scratch_dir("dynamic_mismatch");
  const Mesh a = test::icosphere(1);
  save_mesh(a, dir + "/f0.off");
  save_mesh(a, dir + "/f1.off");
  // Frame 2: same vertex count, one face list differs (a different sphere triangulation
  // would be hard to get; reverse the faces' order instead).
  {
    Mesh b;
    for (auto v : a.vertices()) b.add_vertex(a.point(v));
    std::vector<FaceHandle> faces(a.faces().begin(), a.faces().end());
    for (auto it = faces.rbegin(); it != faces.rend(); ++it) {
      std::vector<VertexHandle> vs;
      for (auto v : a.fv_range(*it)) vs.push_back(v);
      b.add_face(vs);
    }
    save_mesh(b, dir + "/f2.off");
  }
  save_mesh(test::icosphere(2), dir + "/f3.off");
  try {
    load_animation({dir + "/f0.off", dir + "/f1.off", dir + "/f2.off", dir + "/f3.off"});
    FAIL("no exception");
  } catch (const InvalidInputError& e) {
    const std::string msg = e.what();
    CHECK(msg.find("f2.off") != std::string::npos);
    CHECK(msg.find("connectivity differs") != std::string::npos);
    CHECK(msg.find("f3.off") == std::string::npos);
  }
  try {
    load_animation({dir + "/f0.off", dir + "/f3.off"});
    FAIL("no exception");
  } catch (const InvalidInputError& e) {
    CHECK(std::string(e.what()).find("f3.off") != std::string::npos);
    CHECK(std::string(e.what()).find("vertices") != std::string::npos);
  }
  CHECK_THROWS_AS(load_animation({dir + "/f0.off"}), InvalidInputError);                   // one frame
  CHECK_THROWS_AS(load_animation({dir + "/f0.off", dir + "/nope.off"}), InvalidInputError);  // unreadable
  CHECK(load_animation({dir + "/f0.off", dir + "/f1.off"}).n_frames() == 2);
}

namespace {

/// A tetrahedron as OBJ text: vertices scaled by `s`, with per-frame normals and
/// comments (ignored by both readers), CRLF line ends and a negative face index.
std::string tet_obj(double s, const std::string& face3 = "f -2 -4 -1") {
  auto num = [](double x) { return std::to_string(x); };
  std::string t = "# frame scaled by " + num(s) + "\r\n";
  t += "v 0 0 0\r\nvn 0 0 " + num(s) + "\r\n";
  t += "v " + num(s) + " 0 0\r\n";
  t += "v 0 " + num(s) + " 0\r\n";
  t += "f 1 3 2\r\n";  // a face between vertex lines: the v markers keep their place
  t += "v 0 0 " + num(s) + "\r\n";
  t += "f 1 2 4\r\nf 2 3 4\r\n" + face3 + "\r\n";
  return t;
}

void check_same_frames(const Animation& a, const Animation& b) {
  REQUIRE(a.n_frames() == b.n_frames());
  REQUIRE(a.mesh.n_vertices() == b.mesh.n_vertices());
  CHECK(a.mesh.n_faces() == b.mesh.n_faces());
  CHECK(a.names == b.names);
  for (std::size_t t = 0; t < a.n_frames(); ++t) {
    REQUIRE(a.frames[t].size() == b.frames[t].size());
    for (std::size_t v = 0; v < a.frames[t].size(); ++v) REQUIRE(a.frames[t][v] == b.frames[t][v]);
  }
}

}  // namespace

TEST_CASE("loading: positions-only frames equal full loading", "[dynamic]") {
  AnimationParams full;
  full.positions_only = false;
  AnimationParams one;
  one.threads = 1;
  AnimationParams two;
  two.threads = 2;
  SECTION("OBJ with normals, comments, CRLF and a negative index") {
    const std::string dir = test::scratch_dir("dynamic_fast_obj");
    std::vector<std::string> paths;
    for (int t = 0; t < 5; ++t) {
      paths.push_back(dir + "/f" + std::to_string(t) + ".obj");
      test::write_text(paths.back(), tet_obj(1.0 + 0.25 * t));
    }
    const Animation slow = load_animation(paths, full);
    CHECK(slow.frames[3][1] == Vec3(1.75, 0, 0));
    CHECK_FALSE(slow.capped());  // a closed tetrahedron: every face line counts
    check_same_frames(load_animation(paths, one), slow);
    check_same_frames(load_animation(paths, two), slow);
    // Same connectivity in other bytes (positive indices): load_mesh decides, accepted.
    test::write_text(paths[2], tet_obj(1.5, "f 3 1 4"));
    check_same_frames(load_animation(paths, two), load_animation(paths, full));
    // Other connectivity in frame 3 (a duplicate face, dropped) and 4: the error names frame 3.
    test::write_text(paths[3], tet_obj(1.75, "f 1 2 3"));
    test::write_text(paths[4], tet_obj(2.0, "f 3 2 1"));
    try {
      load_animation(paths, two);
      FAIL("no exception");
    } catch (const InvalidInputError& e) {
      const std::string msg = e.what();
      CHECK(msg.find("f3.obj: connectivity differs from frame 0") != std::string::npos);
    }
    // A bad coordinate: load_mesh's message, naming the frame.
    test::write_text(paths[3], tet_obj(1.75));
    test::write_text(paths[4], "v 0 0 0\nv 1 0 x\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 2 3 4\nf 3 1 4\n");
    try {
      load_animation(paths, two);
      FAIL("no exception");
    } catch (const InvalidInputError& e) {
      CHECK(std::string(e.what()).find("f4.obj") != std::string::npos);
    }
  }
  SECTION("OFF frames of a bent tube, and an unreferenced vertex in frame 0") {
    const std::string dir = test::scratch_dir("dynamic_fast_off");
    const std::vector<Mesh> frames = bend_frames(tube(12, 10, 2.0, 0.2), 0.1, 0.2, 60, 6);
    std::vector<std::string> paths;
    for (std::size_t t = 0; t < frames.size(); ++t) {
      paths.push_back(dir + "/f" + std::to_string(t) + ".off");
      save_mesh(frames[t], paths.back());
    }
    const Animation slow = load_animation(paths, full);
    check_same_frames(load_animation(paths, two), slow);
    check_same_frames(load_animation(paths, one), slow);
    // Frame 0 with one more (unreferenced) vertex that the loader removes: no fast path
    // (indices would not match), every frame through load_mesh, same result.
    Mesh extra = frames[0];
    extra.add_vertex(Vec3(5, 5, 5));
    save_mesh(extra, paths[0]);
    const Animation a = load_animation(paths, two);
    check_same_frames(a, slow);
  }
}

TEST_CASE("open frames are capped identically, cap centroid per frame", "[dynamic]") {
  const Mesh g = test::grid(6, 5);
  std::vector<Mesh> frames{g, g, g};
  for (auto v : frames[1].vertices()) frames[1].set_point(v, g.point(v) + Vec3(1, 2, 3));
  for (auto v : frames[2].vertices()) frames[2].set_point(v, g.point(v) * 2.0);
  const Animation anim = animation_from_meshes(frames);
  REQUIRE(anim.capped());
  REQUIRE(anim.cap_loops.size() == 1);
  CHECK(anim.mesh.n_vertices() == g.n_vertices() + 1);
  const std::size_t c = anim.original_vertices;
  Vec3 mean(0, 0, 0);
  for (int v : anim.cap_loops[0]) mean += g.point(VertexHandle(v));
  mean /= static_cast<double>(anim.cap_loops[0].size());
  CHECK((anim.frames[0][c] - mean).norm() < 1e-12);
  CHECK((anim.frames[1][c] - (mean + Vec3(1, 2, 3))).norm() < 1e-12);
  CHECK((anim.frames[2][c] - mean * 2.0).norm() < 1e-12);
}

TEST_CASE("L_d is zero for a rigid motion and positive at a bent joint", "[dynamic]") {
  const Mesh rest = tube(61, 16, 4.0, 0.3);
  std::vector<std::vector<Vec3>> rigid;
  for (int t = 0; t < 6; ++t) {
    std::vector<Vec3> pos;
    for (auto v : rest.vertices()) pos.push_back(rotate_z(rest.point(v), Vec3(0.3, -1, 2), 0.4 * t) + Vec3(t, -2.0 * t, 0.5));
    rigid.push_back(pos);
  }
  const auto ld_rigid = edge_length_deviation(rest, rigid);
  double mx = 0;
  for (double x : ld_rigid) mx = std::max(mx, x);
  CHECK(mx < 1e-20);

  const auto bent = bend_frames(rest, 1.0, 0.15, 60.0, 6);
  const Animation anim = animation_from_meshes(bent);
  const auto ld = edge_length_deviation(anim.mesh, anim.frames);
  double at_joint = 0, far = 0;
  for (auto v : anim.mesh.vertices()) {
    const double x = rest.point(v)[0];
    if (std::abs(x - 1.0) < 0.15) at_joint = std::max(at_joint, ld[v.idx()]);
    if (std::abs(x - 1.0) > 0.3) far = std::max(far, ld[v.idx()]);
  }
  CHECK(at_joint > 1e-6);
  CHECK(far < 1e-20);
  CHECK_THROWS_AS(edge_length_deviation(rest, {std::vector<Vec3>(3)}), InvalidInputError);
}

TEST_CASE("tube bent at one joint: one elastic node near it, consistent segments", "[dynamic]") {
  const Mesh rest = tube(121, 20, 4.0, 0.3);
  Animation anim = animation_from_meshes(bend_frames(rest, 1.0, 0.12, 70.0, 8));
  const MotionSegmentation m = analyze_motion(anim);
  REQUIRE(m.count(NodeType::elastic) >= 1);
  double best = 1e9;
  for (const auto& n : m.nodes)
    if (n.type == NodeType::elastic) best = std::min(best, (n.position - Vec3(1.0, 0, 0)).norm());
  CHECK(best < 0.15);  // within the blend zone of the joint (tube length 4.6)
  // Every original face is labelled with an edge; regions = edges; labels cover the edges with faces.
  REQUIRE(m.face_segment.size() == rest.n_faces());
  for (int l : m.face_segment) REQUIRE((l >= 0 && l < static_cast<int>(m.edges.size())));
  CHECK(m.components == static_cast<int>(m.edges.size()));
  CHECK(has(anim.mesh, attr::motion_deviation));
  CHECK(has(anim.mesh, attr::motion_segment));
  CHECK(m.deviation_max > 0);

  // A rigid sequence of the same tube has no elastic node.
  std::vector<Mesh> rigid;
  for (int t = 0; t < 4; ++t) {
    Mesh f = rest;
    for (auto v : f.vertices()) f.set_point(v, rotate_z(rest.point(v), Vec3(0, 0, 0), 0.3 * t) + Vec3(0, t, 0));
    rigid.push_back(std::move(f));
  }
  Animation ra = animation_from_meshes(rigid);
  const MotionSegmentation rm = analyze_motion(ra);
  CHECK(rm.count(NodeType::elastic) == 0);
  CHECK(rm.deviation_max < 1e-20);
}

#ifdef TEST_HAS_SHAPES
namespace {

// The nearest elastic node to one joint of a generated humanoid animated by rotating that joint
// alone over 6 frames: distance as a fraction of the first frame's bounding-box diagonal, and
// whether that node sits at an arc end.
struct NearestNode {
  double fraction = 1e9;
  bool arc_end = false;
  bool fitted = false;
  double dy = 1e9;  // |node y - joint y| / bounding-box height of the first frame
};

// The nearest elastic node to `joint` of a generated animation, analysed with `params`.
NearestNode nearest_node_in(std::vector<shapes::Shape> shapes_frames, const std::string& joint,
                            const MotionParams& params) {
  Vec3 target(0, 0, 0);
  for (const auto& j : shapes_frames.front().truth.joints)
    if (j.name == joint) target = j.position;
  std::vector<Mesh> meshes;
  for (auto& s : shapes_frames) meshes.push_back(std::move(s.mesh));
  Animation anim = animation_from_meshes(meshes);
  const MotionSegmentation m = analyze_motion(anim, params);
  Vec3 lo(1e9, 1e9, 1e9), hi(-1e9, -1e9, -1e9);
  for (const auto& p : anim.frames[0])
    for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], p[k]), hi[k] = std::max(hi[k], p[k]);
  const double diag = (hi - lo).norm();
  NearestNode best;
  for (const auto& n : m.nodes)
    if (n.type == NodeType::elastic && (n.position - target).norm() / diag < best.fraction)
      best = {(n.position - target).norm() / diag, n.arc_end, n.fitted, std::abs(n.position[1] - target[1]) / (hi[1] - lo[1])};
  return best;
}

NearestNode nearest_elastic_node(const std::string& joint, const Vec3& rotation,
                                 shapes::Kind kind = shapes::Kind::humanoid, const MotionParams& params = {}) {
  shapes::ShapeParams sp;
  sp.kind = kind;
  sp.pose[joint] = rotation;
  return nearest_node_in(shapes::generate_animation(sp, 6), joint, params);
}

// The nearest elastic node to `joint` in random pose `seed` of a generated `kind` (8 frames, as
// bench_dynamic_eval), analysed with `params`.
NearestNode nearest_in_random_pose(shapes::Kind kind, std::uint64_t seed, const std::string& joint,
                                   const MotionParams& params) {
  shapes::ShapeParams sp;
  sp.kind = kind;
  sp.random_pose = seed;
  return nearest_node_in(shapes::generate_animation(sp, 8), joint, params);
}

// The nearest elastic node to `joint` in random pose `seed` with an option switched on and off:
// set(params, on) sets it.
template <class Set>
std::pair<NearestNode, NearestNode> on_and_off(shapes::Kind kind, std::uint64_t seed, const std::string& joint, Set set) {
  MotionParams on, off;
  set(on, true);
  set(off, false);
  return {nearest_in_random_pose(kind, seed, joint, on), nearest_in_random_pose(kind, seed, joint, off)};
}

}  // namespace

TEST_CASE("generated humanoid bending one elbow: an elastic node near the elbow", "[dynamic]") {
  const NearestNode best = nearest_elastic_node("elbow_l", Vec3(0, 0, 70));  // flex the left elbow only
  INFO("nearest elastic node to the elbow: " << best.fraction << " of the diagonal");
  CHECK(best.fraction < 0.05);
}
#endif

TEST_CASE("tube bent at one joint: the joint fit lands on the joint, the contour barycenter does not", "[dynamic]") {
  // Rings every 4 / 120 along x: a contour barycenter can be off the joint by the ring spacing and
  // by the bend; the rigid fit of both sides recovers the rotation centre itself.
  const Mesh rest = tube(121, 20, 4.0, 0.3);
  const double x_joint = 1.0 + 0.5 * 4.0 / 120;  // midway between two rings
  const Vec3 joint(x_joint, 0, 0);
  auto nearest = [&](const MotionSegmentation& m, bool& at_end) {
    double best = 1e9;
    for (const auto& n : m.nodes)
      if (n.type == NodeType::elastic && (n.position - joint).norm() < best)
        best = (n.position - joint).norm(), at_end = n.arc_end;
    return best;
  };
  Animation anim = animation_from_meshes(bend_frames(rest, x_joint, 0.12, 70.0, 8));
  bool end = false;
  const double fit = nearest(analyze_motion(anim), end);
  MotionParams bary;
  bary.weighted_position = false;
  bary.joint_fit = false;
  Animation anim2 = animation_from_meshes(bend_frames(rest, x_joint, 0.12, 70.0, 8));
  const double plain = nearest(analyze_motion(anim2, bary), end);
  INFO("joint fit " << fit << ", contour barycenter " << plain);
  CHECK(fit < 0.03);  // tube length 4.6: 0.65 % of it
  CHECK(fit < plain);
}

namespace {

/// Two tubes in one mesh (two components): a thick one (radius 0.3) bent by `big` degrees at x = 1,
/// and a thin one (radius 0.08, offset by 3 in y) bent by `small` degrees at x = 1.
Animation two_tubes(double big, double small) {
  const Mesh a = tube(121, 20, 4.0, 0.3), b = tube(121, 12, 4.0, 0.08);
  const auto fa = bend_frames(a, 1.0, 0.12, big, 8), fb = bend_frames(b, 1.0, 0.12, small, 8);
  std::vector<Mesh> frames;
  for (std::size_t t = 0; t < fa.size(); ++t) {
    Mesh m = fa[t];
    test::append(m, fb[t], Vec3(0, 3, 0));
    frames.push_back(std::move(m));
  }
  return animation_from_meshes(frames);
}

double nearest_elastic(const MotionSegmentation& m, const Vec3& p) {
  double best = 1e9;
  for (const auto& n : m.nodes)
    if (n.type == NodeType::elastic) best = std::min(best, (n.position - p).norm());
  return best;
}

}  // namespace

TEST_CASE("arc_relative: a thin, slightly bent tube is judged on its own arc's scale", "[dynamic]") {
  const Vec3 thick_joint(1, 0, 0), thin_joint(1, 3, 0);
  MotionParams global;  // arc_relative = 0: min_relative of the whole mesh's largest measure
  global.arc_relative = 0;
  // Unscaled by the contour radius (threshold_radius_power, default 1 since the thirteenth session, also admits the
  // thin tube's joint: its radius is a fraction of the thick tube's).
  global.threshold_radius_power = 0;
  Animation a1 = two_tubes(80, 20);
  const MotionSegmentation m1 = analyze_motion(a1, global);
  CHECK(nearest_elastic(m1, thick_joint) < 0.15);
  const double thin_global = nearest_elastic(m1, thin_joint);
  MotionParams local = global;
  local.arc_relative = 0.1;
  local.floor_relative = 0.001;
  Animation a2 = two_tubes(80, 20);
  const MotionSegmentation m2 = analyze_motion(a2, local);
  const double thin_local = nearest_elastic(m2, thin_joint);
  INFO("thin tube's joint: nearest elastic node " << thin_global << " (global threshold), " << thin_local
                                                  << " (arc_relative)");
  CHECK(thin_global > 0.5);  // below 1 % of the thick tube's measure: missed with the global threshold
  CHECK(thin_local < 0.15);
  CHECK(nearest_elastic(m2, thick_joint) < 0.15);
  // A rigid thin tube gets no node from the per-arc scale: the floor holds.
  Animation a3 = two_tubes(80, 0);
  CHECK(nearest_elastic(analyze_motion(a3, local), thin_joint) > 0.5);
}

namespace {

// 8 frames of a tube bent by 40 degrees at x = j0 and, carried by that bend, at x = j1; each joint
// blends over [j - 0.4, j + 0.4] (overlapping zones when the joints are less than 0.8 apart).
std::vector<Mesh> two_joint_tube_frames(double j0, double j1) {
  const double w = 0.4;
  const Mesh rest = tube(121, 20, 4.0, 0.3);
  const auto f1 = bend_frames(rest, j0, w, 40.0, 8);
  std::vector<Mesh> frames;
  for (int t = 0; t < 8; ++t) {
    Mesh m = f1[t];
    const double ang = 40.0 * kPi / 180 * t / 7;
    const Vec3 c = rotate_z(Vec3(j1, 0, 0), Vec3(j0, 0, 0), ang);  // the second joint, carried by the first
    for (auto v : m.vertices()) {
      const double s = std::clamp((rest.point(v)[0] - (j1 - w)) / (2 * w), 0.0, 1.0);
      const Vec3 p = m.point(v);
      m.set_point(v, p * (1 - s) + rotate_z(p, c, ang) * s);
    }
    frames.push_back(std::move(m));
  }
  return frames;
}

}  // namespace

TEST_CASE("two joints of one arc with wide blend zones: one node each", "[dynamic]") {
  // Joints at x = J0 and x = J1 of one tube, each bent by 40 degrees, overlapping blend zones (defaults;
  // this tube's dip between the joints stays deep, so merge_span is not what separates them here).
  const double J0 = 0.0, J1 = 0.75;
  const std::vector<Mesh> frames = two_joint_tube_frames(J0, J1);
  auto count_near = [&] {
    Animation anim = animation_from_meshes(frames);
    const MotionSegmentation m = analyze_motion(anim);
    int near0 = 0, near1 = 0;
    for (const auto& n : m.nodes) {
      if (n.type != NodeType::elastic) continue;
      near0 += (n.position - Vec3(J0, 0, 0)).norm() < 0.15;
      near1 += (n.position - Vec3(J1, 0, 0)).norm() < 0.15;
    }
    return std::make_pair(near0, near1);
  };
  const auto [a, b] = count_near();
  INFO("nodes near the joints: " << a << ", " << b);
  CHECK(a == 1);
  CHECK(b == 1);
}

#ifdef TEST_HAS_SHAPES
TEST_CASE("generated humanoid raising one shoulder: a saddle-end elastic node near the shoulder", "[dynamic]") {
  // The shoulder sits where the arm's arc ends at a saddle: no interior maximum of the measure.
  const NearestNode best = nearest_elastic_node("shoulder_l", Vec3(0, 0, 60));
  INFO("nearest elastic node to the shoulder: " << best.fraction << " of the diagonal, arc end " << best.arc_end);
  CHECK(best.fraction < 0.03);
  CHECK(best.arc_end);
}
#endif

TEST_CASE("reebtool motion: JSON, PLY, usage and bad input", "[dynamic][cli]") {
  const std::string dir = test::scratch_dir("dynamic_cli");
  const Mesh rest = tube(81, 16, 4.0, 0.3);
  const auto frames = bend_frames(rest, 1.0, 0.12, 60.0, 5);
  std::string list;
  for (std::size_t t = 0; t < frames.size(); ++t) {
    const std::string p = dir + "/frame_" + std::to_string(t) + ".off";
    save_mesh(frames[t], p);
    list += " " + p;
  }
  auto r = test::run_reebtool("motion --frames " + dir + " -o " + dir + "/m.json --ply " + dir + "/s.ply");
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  std::ifstream in(dir + "/m.json");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (const char* key : {"\"frames\"", "\"nodes\"", "\"edges\"", "\"face_labels\"", "\"L_d\"", "\"elastic\""})
    CHECK(text.find(key) != std::string::npos);
  CHECK(std::filesystem::exists(dir + "/s.ply"));
  r = test::run_reebtool("motion" + list + " -o -");
  CHECK(r.exit_code == 0);
  CHECK(r.out.find("\"face_labels\"") != std::string::npos);
  r = test::run_reebtool("motion");
  CHECK(r.exit_code == 2);
  save_mesh(test::icosphere(1), dir + "/frame_9.off");
  r = test::run_reebtool("motion --frames " + dir);
  CHECK(r.exit_code == 1);
  CHECK(r.err.find("frame_9.off") != std::string::npos);
}

TEST_CASE("reebtool motion: a flag for every MotionParams field, with range checks", "[dynamic][cli]") {
  const std::string dir = test::scratch_dir("dynamic_cli_flags");
  const Mesh rest = tube(81, 16, 4.0, 0.3);
  const auto frames = bend_frames(rest, 1.0, 0.12, 60.0, 5);
  for (std::size_t t = 0; t < frames.size(); ++t) save_mesh(frames[t], dir + "/frame_" + std::to_string(t) + ".off");
  auto run = [&](const std::string& flags) {
    auto r = test::run_reebtool("motion --frames " + dir + " -o - " + flags);
    INFO(flags << ": " << r.err);
    REQUIRE(r.exit_code == 0);
    return nlohmann::json::parse(r.out);
  };
  // Every option reaches the parameters analyze_motion gets (echoed in "parameters").
  const auto d = run("");
  const MotionParams def;
  CHECK(d["parameters"]["end_trim"] == def.end_trim_fraction);
  CHECK(d["parameters"]["end_prefer_limb"] == def.end_merge_prefer_limb);
  CHECK(d["parameters"]["position"] == "joint_fit");
  const auto j = run("--end-trim 0.5 --end-prefer-limb --rigid-fraction 0.4 --refit-any --end-centroid-prior "
                     "--closed-saddle-sides --saddle-side-fit 0 --saddle-side-reach 0.3 --saddle-side-rigid 0.5 "
                     "--merge-cut-midway --whole-face-charts --min-arc-vertices 9 --samples-per-unit 256 --end-reach 0.05 "
                     "--no-merge-above-threshold --end-blend-fit --end-axis-step 0.05 --no-saddle-side-split "
                     "--merge-prefer-fit 0.1 --no-end-saddle-side-fit --no-unfiltered-support --threshold-radius-power 0.5 "
                     "--end-drop-at-delta --no-end-limb-level");
  const auto& p = j["parameters"];
  CHECK(p["end_trim"] == 0.5);
  CHECK(p["end_prefer_limb"] == true);
  CHECK(p["rigid_fraction"] == 0.4);
  CHECK(p["refit_keep_better"] == false);
  CHECK(p["end_barycenter_prior"] == false);
  CHECK(p["open_saddle_sides"] == false);
  CHECK(p["saddle_side_fit"] == 0);
  CHECK(d["parameters"]["saddle_side_fit"] == def.saddle_side_fit);
  CHECK(p["saddle_side_reach"] == 0.3);
  CHECK(p["saddle_side_rigid"] == 0.5);
  CHECK(p["merge_cut_at_point"] == false);
  CHECK(p["exact_charts"] == false);
  CHECK(p["min_arc_vertices"] == 9);
  CHECK(p["samples_per_unit"] == 256);
  CHECK(p["end_reach"] == 0.05);
  CHECK(d["parameters"]["end_reach"] == def.end_reach);
  CHECK(p["merge_above_threshold"] == false);
  CHECK(p["end_blend_fit"] == true);
  CHECK(p["end_axis_step"] == 0.05);
  CHECK(d["parameters"]["end_axis_step"] == def.end_axis_step);
  CHECK(d["parameters"]["end_blend_fit"] == def.end_blend_fit);
  CHECK(p["saddle_side_split"] == false);
  CHECK(d["parameters"]["saddle_side_split"] == def.saddle_side_split);
  CHECK(run("--saddle-side-split")["parameters"]["saddle_side_split"] == true);
  CHECK(p["merge_prefer_fit"] == 0.1);
  CHECK(p["end_saddle_side_fit"] == false);
  CHECK(d["parameters"]["end_saddle_side_fit"] == def.end_saddle_side_fit);
  CHECK(run("--end-saddle-side-fit")["parameters"]["end_saddle_side_fit"] == true);
  CHECK(p["unfiltered_support"] == false);
  CHECK(d["parameters"]["unfiltered_support"] == def.unfiltered_support);
  CHECK(run("--unfiltered-support")["parameters"]["unfiltered_support"] == true);
  CHECK(p["threshold_radius_power"] == 0.5);
  CHECK(p["end_drop_deepest"] == false);
  CHECK(d["parameters"]["end_drop_deepest"] == def.end_drop_deepest);
  CHECK(run("--end-drop-deepest")["parameters"]["end_drop_deepest"] == true);
  CHECK(p["end_limb_level"] == false);
  CHECK(d["parameters"]["end_limb_level"] == def.end_limb_level);
  CHECK(run("--end-limb-level")["parameters"]["end_limb_level"] == true);
  CHECK(d["parameters"]["threshold_radius_power"] == def.threshold_radius_power);
  CHECK(d["parameters"]["merge_prefer_fit"] == def.merge_prefer_fit);
  CHECK(run("--merge-above-threshold")["parameters"]["merge_above_threshold"] == true);
  CHECK(d["parameters"]["merge_above_threshold"] == def.merge_above_threshold);
  CHECK(run("--no-end-prefer-limb")["parameters"]["end_prefer_limb"] == false);
  // The switches act on the result: no fit, no elastic node on arcs shorter than the tube's.
  const auto nofit = run("--no-fit");
  CHECK(nofit["parameters"]["position"] == "weighted");
  int elastic = 0;
  for (const auto& n : nofit["nodes"])
    if (n["type"] == "elastic") {
      ++elastic;
      CHECK(n["fitted"] == false);
    }
  CHECK(elastic >= 1);
  CHECK(run("--min-arc-vertices 100000")["counts"]["elastic"] == 0);
  // Out of range: a usage error (2) naming the option.
  for (const char* bad : {"--end-trim 0", "--end-trim 1.5", "--rigid-fraction -1", "--saddle-side-rigid 0",
                          "--saddle-side-fit 3", "--saddle-side-reach -0.1", "--min-relative 2", "--cutoff -1",
                          "--min-arc-vertices -1", "--samples-per-unit 0", "--end-trim x", "--end-reach -1", "--end-axis-step -1",
                          "--merge-prefer-fit 2"}) {
    const auto r = test::run_reebtool("motion --frames " + dir + " -o - " + bad);
    INFO(bad << ": " << r.err);
    CHECK(r.exit_code == 2);
    const std::string opt = std::string(bad).substr(0, std::string(bad).find(' '));
    CHECK(r.err.find(opt) != std::string::npos);
  }
}

TEST_CASE("shared data: horse gallop (capped) and rigged cylinder", "[dynamic][data]") {
  REEB_REQUIRE_SHARED_DATA(data);
  Animation horse = load_animation_folder(data + "/anim/horse-gallop");
  CHECK(horse.n_frames() == 12);
  {
    AnimationParams full;
    full.positions_only = false;
    check_same_frames(horse, load_animation_folder(data + "/anim/horse-gallop", full));
  }
  CHECK(horse.original_faces == 16843);
  CHECK(horse.cap.loops_capped == 2);  // the horse has two holes (16 + 3 boundary edges)
  const MotionSegmentation hm = analyze_motion(horse);
  CHECK(hm.face_segment.size() == 16843);
  CHECK(hm.count(NodeType::elastic) >= 4);  // at least one articulation per leg
  for (int l : hm.face_segment) REQUIRE(l >= 0);
  // Every node lies inside the first frame's bounding box. The hind legs gallop together, so the hinge axis of a hind
  // hip's fit is left to its prior: end_saddle_side_fit's wide neighbourhood let the point run 0.4 along it, to
  // x = -0.51 (the horse spans |x| <= 0.203), until its point was held within the first fit's 3 contour radii.
  Vec3 lo(1e9, 1e9, 1e9), hi(-1e9, -1e9, -1e9);
  for (std::size_t v = 0; v < horse.original_vertices; ++v)
    for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], horse.frames[0][v][k]), hi[k] = std::max(hi[k], horse.frames[0][v][k]);
  for (const auto& n : hm.nodes) {
    INFO("node " << n.id << " at " << n.position[0] << " " << n.position[1] << " " << n.position[2]);
    for (int k = 0; k < 3; ++k) CHECK((n.position[k] >= lo[k] && n.position[k] <= hi[k]));
  }

  const std::string cyl = data + "/anim/cylinder-all";
  std::vector<std::string> paths{cyl + "/cylinder.obj"};
  for (int k = 1; k <= 4; ++k) paths.push_back(cyl + "/poses-1/cylinder-" + std::to_string(k) + ".obj");
  Animation c = load_animation(paths);
  CHECK(c.original_vertices == 420);
  CHECK(c.cap.loops_capped == 2);  // an open tube
  const MotionSegmentation cm = analyze_motion(c);
  CHECK(cm.count(NodeType::elastic) >= 1);
}

TEST_CASE("overlapping blend zones: the re-centred fit lands nearer the joints than the fit at the peaks",
          "[dynamic]") {
  // Joints at x = 0 and 0.75, each bent by 40 degrees, blend zones 0.8 wide (overlapping): between the joints the
  // vertices mix three motions, and a band at a deformation peak has its two sides there. The
  // re-centred band straddles the joint found by the first fit.
  const double J0 = 0.0, J1 = 0.75;
  const std::vector<Mesh> frames = two_joint_tube_frames(J0, J1);
  auto error = [&](int refits) {
    Animation anim = animation_from_meshes(frames);
    MotionParams p;
    p.refit_iterations = refits;
    const MotionSegmentation m = analyze_motion(anim, p);
    return nearest_elastic(m, Vec3(J0, 0, 0)) + nearest_elastic(m, Vec3(J1, 0, 0));
  };
  const double first = error(0), refit = error(1);
  INFO("summed distance of the nearest elastic nodes to the two joints: " << first << " (fits at the peaks), "
                                                                           << refit << " (re-centred)");
  CHECK(refit < first);
}

#ifdef TEST_HAS_SHAPES
TEST_CASE("open_saddle_sides: a node next to a saddle is fitted with the body beyond the saddle as one side",
          "[dynamic]") {
  // The index MCP bent by 60 degrees: its node's band lies within two band widths of the saddle where the
  // finger's arc meets the palm; fitted (the palm beyond the saddle, opened, is the rigid side) and on the joint.
  // Until the rig's skinning measured ellipsoids by a true distance (twelfth session) the closed side held only
  // the proximal phalanx's blend and the fit fell back (0.0038 open against 2x that closed); with the palm's weight
  // ending at the fall-off sigma the finger's side is rigid enough and both give 0.0038. With the twelfth session's
  // defaults (saddle_side_fit 2) opening changes three joints of poses 1-9 by more than 0.1 % of the diagonal:
  // random pose 3 of the generated humanoid, the right elbow (its node within reach of the shoulder's saddle),
  // 0.0021 open against 0.0044 closed, checked here; two left elbows (poses 1, 6) are 0.0014 and 0.0011 closer
  // closed. The PIP, far from any saddle, is unaffected.
  auto nearest = [](const char* joint, bool open, bool& fitted) {
    MotionParams p;
    p.open_saddle_sides = open;
    const NearestNode n = nearest_elastic_node(joint, Vec3(60, 0, 0), shapes::Kind::hand, p);
    fitted = n.fitted;
    return n.fraction;
  };
  bool fit_open = false, fit_closed = false;
  const double open = nearest("index_mcp", true, fit_open), closed = nearest("index_mcp", false, fit_closed);
  INFO("index MCP: nearest elastic node " << open << " (open, fitted " << fit_open << "), " << closed
                                          << " (closed, fitted " << fit_closed << ")");
  CHECK(fit_open);
  CHECK(open < 0.01);
  const auto [elbow_open, elbow_closed] = on_and_off(shapes::Kind::humanoid, 3, "elbow_r",
                                                     [](MotionParams& p, bool on) { p.open_saddle_sides = on; });
  INFO("humanoid pose 3 right elbow: nearest elastic node " << elbow_open.fraction << " (open), "
                                                            << elbow_closed.fraction << " (closed)");
  CHECK(elbow_open.fitted);
  CHECK(elbow_open.fraction < 0.003);
  CHECK(elbow_open.fraction < 0.7 * elbow_closed.fraction);
  bool f1 = false, f2 = false;
  const double pip_open = nearest("index_pip", true, f1), pip_closed = nearest("index_pip", false, f2);
  CHECK(pip_open == pip_closed);
  CHECK(pip_open < 0.01);
}

TEST_CASE("saddle_side_fit: a joint whose L_d peak lies up the limb is fitted from the body side", "[dynamic]") {
  // The middle MCP alone bent by 60 degrees over 6 frames: the joint is inside the palm and the L_d peak of its
  // blend zone lies up the finger. The saddle-side fit (band from the palm's saddle to the peak, the palm as one
  // side) lands on the joint. Until the rig's skinning measured ellipsoids by a true distance (twelfth session)
  // both sides of the peak's band lay in the palm's stretched blend and without this fit no node was within 0.03;
  // now the fit without it is on the joint too (0.0041 against 0.0024). The case where it still matters: random
  // pose 8 of the generated humanoid, the right hip (inside the pelvis): the saddle-side fit's interior node lands
  // 0.0045 of the diagonal from the joint, without it the nearest node is the arc-end one at 0.0085.
  // Since the thirteenth session the arc-end nodes of both cases are fitted from the saddle too
  // (end_saddle_side_fit) and pose 8's interior hip node was a filter lobe on the rigid thigh (unfiltered_support
  // drops it): both off here, the interior nodes' rule alone.
  auto probe = [](int mode) {
    MotionParams p;
    p.saddle_side_fit = mode;
    p.end_saddle_side_fit = false;
    p.unfiltered_support = false;
    return nearest_elastic_node("middle_mcp", Vec3(60, 0, 0), shapes::Kind::hand, p);
  };
  const NearestNode on = probe(1), off = probe(0);
  INFO("middle MCP: nearest elastic node " << on.fraction << " of the diagonal (saddle-side fit, fitted " << on.fitted
                                           << "), " << off.fraction << " (off)");
  CHECK(on.fitted);
  CHECK(!on.arc_end);
  CHECK(on.fraction < 0.01);
  CHECK(on.fraction <= off.fraction);
  const auto [hip_on, hip_off] = on_and_off(shapes::Kind::humanoid, 8, "hip_r", [](MotionParams& p, bool on) {
    p.saddle_side_fit = on ? 1 : 0;
    p.end_saddle_side_fit = false;
    p.unfiltered_support = false;
  });
  INFO("humanoid pose 8 right hip: nearest elastic node " << hip_on.fraction << " (saddle-side fit), "
                                                          << hip_off.fraction << " (off)");
  CHECK(hip_on.fitted);
  CHECK(!hip_on.arc_end);
  CHECK(hip_off.arc_end);
  CHECK(hip_on.fraction < 0.006);
  CHECK(hip_on.fraction < 0.7 * hip_off.fraction);
  // Mode 2 (the default) also re-fits a node whose first fit did not fall back, keeping the lower misfit:
  // random pose 3 of the generated hand, the thumb CMC's node lands 0.0034 of the diagonal from the joint
  // (mode 1: 0.0225, the first fit's point up the metacarpal).
  const auto [cmc_2, cmc_1] = on_and_off(shapes::Kind::hand, 3, "thumb_cmc",
                                         [](MotionParams& p, bool on) { p.saddle_side_fit = on ? 2 : 1; });
  INFO("hand pose 3 thumb CMC: nearest elastic node " << cmc_2.fraction << " (mode 2), " << cmc_1.fraction
                                                      << " (mode 1)");
  CHECK(cmc_2.fitted);
  CHECK(cmc_2.fraction < 0.006);
  CHECK(cmc_1.fraction > 0.015);
  CHECK(MotionParams{}.saddle_side_fit == 2);
  // Bad parameters are refused.
  MotionParams bad;
  bad.saddle_side_fit = 3;
  Mesh m = tube(10, 8, 2.0, 0.2);
  Animation anim = animation_from_meshes(bend_frames(m, 0.0, 0.2, 40, 3));
  CHECK_THROWS_AS(analyze_motion(anim, bad), InvalidInputError);
  bad.saddle_side_fit = 1;
  bad.saddle_side_rigid_fraction = 0;
  CHECK_THROWS_AS(analyze_motion(anim, bad), InvalidInputError);
}
#endif

#ifdef TEST_HAS_SHAPES
TEST_CASE("saddle_side_split: the thumb CMC is fitted from the vertices that move with the metacarpal", "[dynamic]") {
  // The thumb's arc leaves the palm at a saddle, and its first contours still run over the palm's thenar side, which
  // moves with the palm: the saddle-side fit's limb side (its lowest-L_d quarter) was palm. Random pose 4 of the
  // generated hand (CMC bent 16.5 degrees, MCP 35): that fit's two sides moved as one rigid body (no relative
  // rotation, now refused as no joint) and the CMC had no node within 5 % of the diagonal; with the limb side cut
  // to the vertices one rigid motion other than the palm's carries, its node lies 0.028 from the joint (its offset
  // is along the hinge axis, which only the prior places). Random pose 2: 0.043 -> 0.027.
  const auto [cmc4_on, cmc4_off] = on_and_off(shapes::Kind::hand, 4, "thumb_cmc",
                                              [](MotionParams& p, bool on) { p.saddle_side_split = on; });
  INFO("hand pose 4 thumb CMC: nearest elastic node " << cmc4_on.fraction << " (split), " << cmc4_off.fraction
                                                      << " (not split)");
  CHECK(cmc4_on.fitted);
  CHECK(cmc4_on.fraction < 0.035);
  CHECK(cmc4_off.fraction > 0.05);
  const auto [cmc2_on, cmc2_off] = on_and_off(shapes::Kind::hand, 2, "thumb_cmc",
                                              [](MotionParams& p, bool on) { p.saddle_side_split = on; });
  INFO("hand pose 2 thumb CMC: nearest elastic node " << cmc2_on.fraction << " (split), " << cmc2_off.fraction
                                                      << " (not split)");
  CHECK(cmc2_on.fraction < 0.7 * cmc2_off.fraction);
  CHECK(MotionParams{}.saddle_side_split);
}

TEST_CASE("merge_prefer_fit: two nodes fitting one joint keep the point of the far better fit", "[dynamic]") {
  // Random pose 4 of the generated humanoid: the neck's two nodes on the torso's arc fit one point; one fit's
  // misfit is 160 times lower than the other's and lies 0.003 of the diagonal from the joint, the midpoint 0.020.
  // (Since the thirteenth session the other node is dropped as a filter lobe, unfiltered_support, and the neck's
  // node is the good one without a merge: off here.)
  const auto [neck_on, neck_off] = on_and_off(shapes::Kind::humanoid, 4, "neck", [](MotionParams& p, bool on) {
    p.merge_prefer_fit = on ? MotionParams{}.merge_prefer_fit : 0.0;
    p.unfiltered_support = false;
  });
  INFO("humanoid pose 4 neck: nearest elastic node " << neck_on.fraction << " (prefer the better fit), "
                                                     << neck_off.fraction << " (midpoint)");
  CHECK(neck_on.fitted);
  CHECK(neck_on.fraction < 0.006);
  CHECK(neck_off.fraction > 0.015);
  CHECK(MotionParams{}.merge_prefer_fit > 0);
  MotionParams bad;
  bad.merge_prefer_fit = 1.5;
  Mesh m = tube(10, 8, 2.0, 0.2);
  Animation anim = animation_from_meshes(bend_frames(m, 0.0, 0.2, 40, 3));
  CHECK_THROWS_AS(analyze_motion(anim, bad), InvalidInputError);
  bad.merge_prefer_fit = -0.1;
  CHECK_THROWS_AS(analyze_motion(anim, bad), InvalidInputError);
}
#endif

#ifdef TEST_HAS_SHAPES
TEST_CASE("end_trim_fraction: a quadruped's front hip is fitted from the vertices that move rigidly", "[dynamic]") {
  // Random pose 1 of the generated quadruped: the front left hip (hinge x) is an arc-end node. Both sides of
  // its band hold blended vertices (the leg's upper blend zone, the body around the leg's root), whose best
  // rigid motion turns about a point displaced into the leg: the fit lands low (0.0048 of the diagonal).
  // With each side trimmed to the half its own rigid motion carries best, the height error shrinks. (The
  // hip bent alone gives an interior node already at 0.14 % of the diagonal.)
  const auto [on, off] = on_and_off(shapes::Kind::quadruped, 1, "front_l_hip",
                                    [](MotionParams& p, bool on) { p.end_trim_fraction = on ? 0.5 : 1.0; });
  INFO("front left hip: nearest elastic node " << on.fraction << " of the diagonal, |dy| " << on.dy
                                               << " of the height (trimmed); " << off.fraction << ", " << off.dy
                                               << " (untrimmed)");
  CHECK(on.arc_end);
  CHECK(off.arc_end);
  CHECK(on.fitted);
  CHECK(on.dy < 0.7 * off.dy);
  CHECK(on.fraction < off.fraction);
  MotionParams bad;
  bad.end_trim_fraction = 0;
  check_rejected(bad);
}

TEST_CASE("end_reach: a shoulder whose L_d peak lies a little way up the arm is an arc-end node", "[dynamic]") {
  // Random pose 3 of the generated humanoid: the right shoulder (inside the torso) bends 30 degrees. On the arm's
  // arc, which starts at the shoulder's saddle, the filtered measure rises from the saddle end to a peak 0.067 f_I
  // up the arm (the blend zone cut by the saddle), so the end rule rejects the end; the peak then merges with the
  // elbow's (0.147 apart) into one interior node, fitted at the elbow, and the shoulder has no node. The limb root's
  // arc-end node added at the saddle end lands near the shoulder.
  const auto [on, off] =
      on_and_off(shapes::Kind::humanoid, 3, "shoulder_r", [](MotionParams& p, bool on) {
        p.end_reach = on ? 0.07 : 0.0;
        p.end_limb_level = false;  // which admits this end too (thirteenth session, second round)
      });
  INFO("right shoulder: nearest elastic node " << on.fraction << " of the diagonal (end_reach 0.07), " << off.fraction
                                               << " (off)");
  CHECK(on.arc_end);
  CHECK(on.fitted);
  CHECK(on.fraction < 0.015);
  CHECK(off.fraction > 0.05);
  // Random pose 6: the right arm's saddle lies low and its first maximum, within reach of the saddle end, is the
  // elbow's (bend 27 degrees). The maximum keeps its own node (0.0010 of the diagonal from the elbow) and the
  // shoulder (bend 19 degrees) gets the added arc-end node (0.0060). When the arc-end node replaced the maximum's
  // (the tenth session's rule) the elbow had no node within its matching radius.
  MotionParams reach;
  reach.end_reach = 0.07;
  const NearestNode elbow = nearest_in_random_pose(shapes::Kind::humanoid, 6, "elbow_r", reach);
  const NearestNode shoulder = nearest_in_random_pose(shapes::Kind::humanoid, 6, "shoulder_r", reach);
  INFO("pose 6: right elbow " << elbow.fraction << ", right shoulder " << shoulder.fraction << " of the diagonal");
  CHECK(!elbow.arc_end);
  CHECK(elbow.fraction < 0.003);
  CHECK(shoulder.arc_end);
  CHECK(shoulder.fraction < 0.01);
  CHECK(MotionParams{}.end_reach == 0);  // opt-in again since the thirteenth session, third round
  MotionParams bad;
  bad.end_reach = -0.1;
  check_rejected(bad);
}

TEST_CASE("end_drop: a hind hip whose measure falls by less than half within delta is an arc-end node", "[dynamic]") {
  // Random pose 5 of the generated quadruped: the hind left hip bends 21 degrees. On the leg's arc the filtered
  // measure at the saddle end is the largest within delta and falls by 40-50 % there (the knee's peak lies 0.2 f_I
  // up the leg, beyond end_reach); with end_drop 0.5 the end is rejected and the nearest node is the body arc's
  // end node, fitted mid-body. With 0.6 (the default since the twelfth session) the leg's arc-end node lands
  // 0.0035 of the diagonal from the hip. The fall measured at delta (end_drop_deepest off, the default): measured at
  // the deepest sample within delta it is more than half and 0.5 admits the end too.
  const auto [on, off] = on_and_off(shapes::Kind::quadruped, 5, "hind_l_hip", [](MotionParams& p, bool on) {
    p.end_drop = on ? 0.6 : 0.5;
    p.end_drop_deepest = false;
    p.end_limb_level = false;  // which admits this end too (thirteenth session, second round)
  });
  INFO("hind left hip: nearest elastic node " << on.fraction << " of the diagonal (end_drop 0.6), " << off.fraction
                                              << " (0.5)");
  CHECK(on.arc_end);
  CHECK(on.fitted);
  CHECK(on.fraction < 0.006);
  CHECK(off.fraction > 0.02);
  CHECK(MotionParams{}.end_drop == 0.6);
}

TEST_CASE("end_axis_step: a front hip at a saddle shared by both front legs is placed on its leg's axis", "[dynamic]") {
  // Random pose 1 of the generated quadruped: both front legs leave the body at one saddle; the limb's first contour is
  // a lobe of the saddle's figure-of-eight whose barycenter, the fit's prior along the hip's hinge axis (x), lies
  // towards the midline: the node sits 0.0177 of the diagonal from the joint, nearly all of it in x. With the prior
  // on the leg's axis (through the barycenters of three contours 0.05 f_I apart past the band) it halves.
  const auto [on, off] = on_and_off(shapes::Kind::quadruped, 1, "front_l_hip",
                                    [](MotionParams& p, bool on) { p.end_axis_step = on ? 0.05 : 0.0; });
  INFO("front left hip: nearest elastic node " << on.fraction << " of the diagonal (axis prior), " << off.fraction
                                               << " (contour barycenter)");
  CHECK(on.arc_end);
  CHECK(on.fitted);
  CHECK(on.fraction < 0.012);
  CHECK(off.fraction > 0.015);
  CHECK(MotionParams{}.end_axis_step == 0);
  MotionParams bad;
  bad.end_axis_step = -0.05;
  check_rejected(bad);
}

TEST_CASE("end_blend_fit: a quadruped's front hip no longer sits low", "[dynamic]") {
  // Random pose 1 of the generated quadruped: the front left hip's arc-end node, fitted from two rigid sides, sits
  // low (the limb side holds the blend zone). Seen from the body side, the band's displacements are chords of the
  // hip's rotation whatever their weights; their rotation centre, across the fitted axis, is nearer the joint.
  const auto [on, off] = on_and_off(shapes::Kind::quadruped, 1, "front_l_hip",
                                    [](MotionParams& p, bool on) { p.end_blend_fit = on; });
  INFO("front left hip: nearest elastic node " << on.fraction << " of the diagonal, |dy| " << on.dy
                                               << " of the height (blend-aware); " << off.fraction << ", " << off.dy
                                               << " (two-side fit)");
  CHECK(on.arc_end);
  CHECK(off.arc_end);
  CHECK(on.fitted);
  CHECK(on.dy < 0.5 * off.dy);
  // The distance is dominated by the offset along the hip's hinge axis (x, ~0.017 of the diagonal), left to the
  // two-side fit's prior either way.
  CHECK(on.fraction < 0.025);
}

TEST_CASE("merge_above_threshold: a band ends where the measure dips below the arc's threshold", "[dynamic]") {
  // Random pose 1 of the generated hand: the index PIP bends 18 degrees, the DIP above it 32; the PIP has a node of
  // its own. (Until the rig's skinning measured ellipsoids by a true distance, twelfth session, the PIP's small
  // maximum and the DIP's lower blend peak were merged across a dip below the threshold and fitted between the
  // joints, 0.03 and more from the PIP; with the corrected rig both settings give 0.0043.) Random pose 2: the thumb
  // MCP's band, kept to the run above the threshold, is fitted 0.0097 of the diagonal from the joint; merged across
  // the dip, 0.0185.
  const auto [on, off] = on_and_off(shapes::Kind::hand, 1, "index_pip",
                                    [](MotionParams& p, bool on) { p.merge_above_threshold = on; });
  INFO("index PIP: nearest elastic node " << on.fraction << " of the diagonal (bands above the threshold), "
                                          << off.fraction << " (off)");
  CHECK(on.fitted);
  CHECK(on.fraction < 0.01);
  const auto [mcp_on, mcp_off] = on_and_off(shapes::Kind::hand, 2, "thumb_mcp",
                                            [](MotionParams& p, bool on) { p.merge_above_threshold = on; });
  INFO("thumb MCP (pose 2): nearest elastic node " << mcp_on.fraction << " of the diagonal (on), " << mcp_off.fraction
                                                   << " (off)");
  CHECK(mcp_on.fitted);
  CHECK(mcp_on.fraction < 0.012);
  CHECK(mcp_on.fraction < 0.7 * mcp_off.fraction);
  // Random pose 2 of the generated humanoid: the left ankle's two blend peaks, 0.13 f_I apart with a dip below the
  // threshold at the joint, were one band; split, their two nodes fit one point and are fitted again from the union
  // band, as the merged band was (the mean of the two fits lay 0.0053 of the diagonal off, the band's fit 0.0035).
  const auto [ankle_on, ankle_off] = on_and_off(shapes::Kind::humanoid, 2, "ankle_l",
                                                [](MotionParams& p, bool on) { p.merge_above_threshold = on; });
  INFO("left ankle: nearest elastic node " << ankle_on.fraction << " of the diagonal (on), " << ankle_off.fraction
                                           << " (off)");
  CHECK(ankle_on.fitted);
  CHECK(ankle_on.fraction < 0.005);
  CHECK(std::abs(ankle_on.fraction - ankle_off.fraction) < 0.0005);
}

TEST_CASE("end_merge_prefer_limb: two front legs at one saddle keep the limb's arc-end node", "[dynamic]") {
  // Random pose 5 of the generated quadruped: both front legs leave the body at one saddle between them, and
  // the chest's arc (saddle to saddle) ends there too. The right leg's arc-end node and the chest arc's one
  // fall within a contour radius and are one joint; by the larger measure the chest's node is kept and the
  // right hip has no node within the matching radius (0.017 of the diagonal with the limb's node kept). (Pose 3
  // showed this until the rig's skinning measured ellipsoids by a true distance, twelfth session.)
  const auto [on, off] = on_and_off(shapes::Kind::quadruped, 5, "front_r_hip",
                                    [](MotionParams& p, bool on) { p.end_merge_prefer_limb = on; });
  INFO("front right hip: nearest elastic node " << on.fraction << " of the diagonal (limb preferred), "
                                                << off.fraction << " (larger measure)");
  CHECK(on.arc_end);
  CHECK(on.fraction < 0.02);
  CHECK(off.fraction > 0.025);
}
#endif

TEST_CASE("shared data: a merged node of the rigged cylinder cuts through its fitted point", "[dynamic][data]") {
  // poses-2 of the rigged cylinder: the two deformation peaks of joint 4 (x = -0.9, on the x axis) fit
  // one point and become one node. Its elastic contour is the contour through that point, not the one
  // midway between the two peaks' contours (merge_cut_at_point = false), which lies farther from the joint.
  REEB_REQUIRE_SHARED_DATA(data);
  const std::string cyl = data + "/anim/cylinder-all";
  std::vector<std::string> paths{cyl + "/cylinder.obj"};
  for (int k = 1; k <= 4; ++k) paths.push_back(cyl + "/poses-2/cylinder-" + std::to_string(k) + ".obj");
  auto cut_offset = [&](bool at_point, double& node_x) {
    Animation c = load_animation(paths);
    MotionParams p;
    p.merge_cut_at_point = at_point;
    const MotionSegmentation m = analyze_motion(c, p);
    double best = 1e9, cut = NAN;
    for (const auto& n : m.nodes)
      if (n.type == NodeType::elastic && std::abs(n.position[0] + 0.9) < best)
        best = std::abs(n.position[0] + 0.9), cut = n.contour_barycenter[0], node_x = n.position[0];
    return std::abs(cut - node_x);
  };
  double x_point = NAN, x_mid = NAN;
  const double at_point = cut_offset(true, x_point), midway = cut_offset(false, x_mid);
  INFO("x of the cut's contour barycenter minus the node's x: " << at_point << " (at the point), " << midway
                                                                << " (midway); node x " << x_point << ", " << x_mid);
  CHECK(x_point == x_mid);  // the node itself does not move
  CHECK(at_point < midway);
  CHECK(at_point < 0.1);  // rings are 0.2 apart along x
}

TEST_CASE("threshold_radius_power: a thin ankle bending 16 degrees is judged on its own contour's scale", "[dynamic]") {
  // Random pose 3 of the generated humanoid: the right ankle bends 16.1 degrees; its two blend peaks reach 0.86-0.96 %
  // of the mesh's largest filtered measure (the right hip's saddle end, on a contour several times wider), under the
  // 1 % threshold, so the leg's arc has no node there. With the threshold scaled by the contour radius ratio
  // (threshold_radius_power 1, default since the thirteenth session) the ankle's maximum is admitted and its node
  // lands near the joint.
  const auto [on, off] = on_and_off(shapes::Kind::humanoid, 3, "ankle_r",
                                    [](MotionParams& p, bool on) { p.threshold_radius_power = on ? 1.0 : 0.0; });
  INFO("humanoid pose 3 right ankle: nearest elastic node " << on.fraction << " of the diagonal (power 1), "
                                                              << off.fraction << " (off)");
  CHECK(on.fraction < 0.012);
  CHECK(off.fraction > 0.02);
  CHECK(MotionParams{}.threshold_radius_power == 1.0);
  MotionParams bad;
  bad.threshold_radius_power = -1;
  check_rejected(bad);
}

TEST_CASE("threshold_radius_power: a filter lobe on the rigid shin is not an elastic contour", "[dynamic]") {
  // Random pose 3 of the generated humanoid: the right shin between the knee's and the ankle's blend zones moves
  // rigidly (L_d ~1e-32 there), but the low-pass filter rings beyond the knee's band (~20 % of the largest
  // measure): a lobe of 0.99 % stands on the rigid shin, above the scaled threshold. Such a weak maximum needs the
  // unfiltered measure to be above the rigid floor; without that rule a node was fitted mid-shin (y 0.315, the
  // ankle at 0.118, the knee at 0.52).
  shapes::ShapeParams sp;
  sp.kind = shapes::Kind::humanoid;
  sp.random_pose = 3;
  std::vector<shapes::Shape> frames = shapes::generate_animation(sp, 8);
  Vec3 knee(0, 0, 0), ankle(0, 0, 0);
  for (const auto& j : frames.front().truth.joints) {
    if (j.name == "knee_r") knee = j.position;
    if (j.name == "ankle_r") ankle = j.position;
  }
  std::vector<Mesh> meshes;
  for (auto& f : frames) meshes.push_back(std::move(f.mesh));
  Animation anim = animation_from_meshes(meshes);
  MotionParams params;
  params.threshold_radius_power = 1.0;
  const MotionSegmentation m = analyze_motion(anim, params);
  const Vec3 axis = knee - ankle;
  const double len = axis.norm();
  int mid_shin = 0, at_ankle = 0;
  for (const auto& n : m.nodes) {
    if (n.type != NodeType::elastic) continue;
    const double t = (n.position - ankle).dot(axis) / (len * len);
    const double off = (n.position - ankle - axis * t).norm();
    if (t > 0.3 && t < 0.7 && off < 0.1) ++mid_shin;
    if ((n.position - ankle).norm() < 0.03) ++at_ankle;
  }
  CHECK(mid_shin == 0);
  CHECK(at_ankle == 1);  // the ankle's own weak maximum stands on deformation and keeps its node
}

#ifdef TEST_HAS_SHAPES
namespace {
// The nearest elastic node to `joint` when only the joints of `pose` bend (8 frames, as bench_dynamic_eval --bend).
NearestNode nearest_with_bends(shapes::Kind kind, const std::map<std::string, Vec3>& pose, const std::string& joint,
                               const MotionParams& params) {
  shapes::ShapeParams sp;
  sp.kind = kind;
  sp.pose = pose;
  return nearest_node_in(shapes::generate_animation(sp, 8), joint, params);
}
}  // namespace

TEST_CASE("end_saddle_side_fit: a hip inside the pelvis is fitted from its saddle to past its blend zone", "[dynamic]") {
  // A hip's arc-end node was fitted with the band at the saddle (f_I within 2 band widths): its limb side lay in the
  // hip's blend zone, which reaches on up the thigh, and the node landed 0.0070 of the diagonal from the humanoid's
  // left hip bent alone by 40 degrees (0.0037 for the quadruped's left hind hip bent by 25). Fitted again with the
  // band from the saddle to where the measure falls below the threshold (plus `band`), the limb side is the rigid
  // thigh: 0.0004 and 0.0008.
  MotionParams on, off;
  off.end_saddle_side_fit = false;
  CHECK(on.end_saddle_side_fit);
  const std::map<std::string, Vec3> hip{{"hip_l", Vec3(40, 0, 0)}}, hind{{"hind_l_hip", Vec3(25, 0, 0)}};
  const NearestNode h_on = nearest_with_bends(shapes::Kind::humanoid, hip, "hip_l", on),
                    h_off = nearest_with_bends(shapes::Kind::humanoid, hip, "hip_l", off);
  const NearestNode q_on = nearest_with_bends(shapes::Kind::quadruped, hind, "hind_l_hip", on),
                    q_off = nearest_with_bends(shapes::Kind::quadruped, hind, "hind_l_hip", off);
  INFO("humanoid hip_l: " << h_on.fraction << " (on), " << h_off.fraction << " (off); quadruped hind_l_hip: "
                          << q_on.fraction << ", " << q_off.fraction);
  CHECK(h_on.arc_end);
  CHECK(h_on.fitted);
  CHECK(h_on.fraction < 0.002);
  CHECK(h_off.fraction > 0.005);
  CHECK(q_on.fraction < 0.002);
  CHECK(q_off.fraction > 0.003);
  // Both hind hips bent: the belly next to the left leg's saddle moves with the right leg (its blend reaches across
  // the body between the legs), so the body side of the new fit is not the body; its point lay 0.0235 of the
  // diagonal low, with a misfit 17 times below the first fit's. The new fit is kept only when its body side moves
  // less than the first fit's: here it moves more, and the first fit stands (0.0037).
  const std::map<std::string, Vec3> both{{"hind_l_hip", Vec3(25, 0, 0)}, {"hind_r_hip", Vec3(20, 0, 0)}};
  const NearestNode b_on = nearest_with_bends(shapes::Kind::quadruped, both, "hind_l_hip", on),
                    b_off = nearest_with_bends(shapes::Kind::quadruped, both, "hind_l_hip", off);
  INFO("both hind hips bent, hind_l_hip: " << b_on.fraction << " (on), " << b_off.fraction << " (off)");
  CHECK(b_on.fraction < 0.006);
  CHECK(b_on.fraction <= b_off.fraction + 1e-9);
  // Mode 0 of saddle_side_fit switches it off too.
  MotionParams none;
  none.saddle_side_fit = 0;
  CHECK(nearest_with_bends(shapes::Kind::humanoid, hip, "hip_l", none).fraction > 0.005);
}

TEST_CASE("unfiltered_support: filter lobes on rigid parts are no elastic contours", "[dynamic]") {
  // Random pose 8 of the generated humanoid: the right hip's saddle-end band (unfiltered measure 114 % of the
  // mesh's largest filtered one at f_I 0.05, 0 from f_I 0.17 on) makes the low-pass filter ring on the rigid thigh,
  // a lobe of +1.8 % at f_I 0.21, above the 1 % threshold. With unfiltered_support every elastic contour's band has
  // an unfiltered measure of at least floor_relative of the largest; without it some band has none.
  shapes::ShapeParams sp;
  sp.kind = shapes::Kind::humanoid;
  sp.random_pose = 8;
  std::vector<shapes::Shape> frames = shapes::generate_animation(sp, 8);
  std::vector<Mesh> meshes;
  for (auto& f : frames) meshes.push_back(std::move(f.mesh));
  // The number of elastic contours whose maximum stands on no unfiltered measure of floor_relative of the largest.
  auto lobes = [&](bool on) {
    Animation anim = animation_from_meshes(meshes);
    MotionParams p;
    p.unfiltered_support = on;
    const MotionSegmentation m = analyze_motion(anim, p);
    double gmax = 0;
    for (const auto& sg : m.signals)
      for (double x : sg.g_hat.values)
        if (std::isfinite(x)) gmax = std::max(gmax, x);
    int count = 0;
    for (const auto& sg : m.signals)
      for (std::size_t k : sg.maxima) {
        const double raw = k < sg.g.values.size() && std::isfinite(sg.g.values[k]) ? sg.g.values[k] : 0.0;
        count += raw < p.floor_relative * gmax;
      }
    return count;
  };
  const int with = lobes(true), without = lobes(false);
  INFO("elastic contours on filter lobes: " << with << " (unfiltered_support), " << without << " (off)");
  CHECK(with == 0);
  CHECK(without >= 1);
  CHECK(MotionParams{}.unfiltered_support);
}
#endif

#ifdef TEST_HAS_SHAPES
TEST_CASE("end_drop_deepest: a hind hip whose band ends before the knee's blend rises is a saddle-end node", "[dynamic]") {
  // Random pose 16 of the generated quadruped: on the left hind leg's arc the measure falls from 64 % of the mesh's
  // largest at the saddle end to 6 % 0.06 f_I down the leg, then rises into the knee's band, 95 % at delta = 0.1
  // from the end: measured at delta the fall was none, and the hip (bending 26 degrees) had no node. Measured at the
  // deepest sample within delta, the end is an elastic contour and its node is fitted near the hip.
  const auto [on, off] = on_and_off(shapes::Kind::quadruped, 16, "hind_l_hip",
                                    [](MotionParams& p, bool on) {
                                      p.end_drop_deepest = on;
                                      p.end_limb_level = false;  // which admits this end too (second round)
                                    });
  INFO("quadruped pose 16 left hind hip: nearest elastic node " << on.fraction << " (deepest), " << off.fraction
                                                                 << " (at delta)");
  CHECK(on.arc_end);
  CHECK(on.fitted);
  CHECK(on.fraction < 0.006);
  CHECK(off.fraction > 0.02);
  CHECK(!MotionParams{}.end_drop_deepest);  // opt-in since the thirteenth session, third round
}

TEST_CASE("end_limb_level: a shoulder whose end the elbow's rising blend hides is a saddle-end node", "[dynamic]") {
  // Random pose 9 of the generated humanoid: the right shoulder bends 16 degrees, the elbow 50. Bent alone, the
  // shoulder's saddle end passes the end rule (the measure largest there, 0.05 % of the diagonal from the joint).
  // With the elbow, its proximal peak lies 0.074 f_I up the arm (beyond end_reach) and the measure rises all the way
  // from the end (6 % of the largest there, 0 with the elbow alone): the end fails the shape tests and the shoulder had
  // no node. Admitted by its level, with a fitted node, it lands 0.9 % of the diagonal from the joint.
  const auto [on, off] = on_and_off(shapes::Kind::humanoid, 9, "shoulder_r",
                                    [](MotionParams& p, bool on) { p.end_limb_level = on; });
  INFO("humanoid pose 9 right shoulder: nearest elastic node " << on.fraction << " (level), " << off.fraction
                                                                << " (shape tests only)");
  CHECK(on.arc_end);
  CHECK(on.fitted);
  CHECK(on.fraction < 0.012);
  CHECK(off.fraction > 0.03);
  CHECK(MotionParams{}.end_limb_level);
}
#endif
