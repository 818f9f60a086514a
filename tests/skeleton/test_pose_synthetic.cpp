#include <catch2/catch.hpp>

#include <cmath>

#include "reeb/mesh/errors.h"
#include "reeb/skeleton/pose.h"
#include "reeb/skeleton/winding_number.h"
#include "test_support.h"

using namespace reeb;
using namespace reeb::skeleton;

namespace {
/// A chain skeleton along x: joints at x = 0, 1, 2, 3 with a side branch at joint 1
/// (joint 4 at (1, 1, 0)); vertices of a grid map to bones by position.
struct Rig {
  Mesh mesh;
  ControlSkeleton sk;
};
Rig chain_rig() {
  Rig r;
  r.mesh = test::grid(31, 21, 3.0, 2.0);  // x in [0, 3], y in [0, 2]
  auto add_joint = [&](JointType t, int parent, Vec3 p) {
    Joint j;
    j.id = static_cast<int>(r.sk.joints.size());
    j.type = t;
    j.parent = parent;
    j.position = p;
    r.sk.joints.push_back(j);
  };
  add_joint(JointType::root, -1, Vec3(0, 0.5, 0));
  add_joint(JointType::branch, 0, Vec3(1, 0.5, 0));
  add_joint(JointType::constriction, 1, Vec3(2, 0.5, 0));
  add_joint(JointType::extremity, 2, Vec3(3, 0.5, 0));
  add_joint(JointType::extremity, 1, Vec3(1, 2, 0));
  auto add_bone = [&](int a, int b) {
    Bone bone;
    bone.id = static_cast<int>(r.sk.bones.size());
    bone.from = a;
    bone.to = b;
    r.sk.bones.push_back(bone);
  };
  add_bone(0, 1);  // 0
  add_bone(1, 2);  // 1
  add_bone(2, 3);  // 2
  add_bone(1, 4);  // 3
  for (auto v : r.mesh.vertices()) {
    Vec3 p = r.mesh.point(v);
    int b = p[1] > 1.0 ? 3 : (p[0] < 1.0 ? 0 : (p[0] < 2.0 ? 1 : 2));
    r.sk.vertex_bone.push_back(b);
  }
  return r;
}
}  // namespace

TEST_CASE("pose: rotating a joint moves exactly its subtree", "[skeleton][pose]") {
  Rig r = chain_rig();
  CHECK(descendants(r.sk, 2) == std::vector<int>{3});
  auto d1 = descendants(r.sk, 1);
  std::sort(d1.begin(), d1.end());
  CHECK(d1 == std::vector<int>{2, 3, 4});
  Mesh posed = pose_mesh(r.mesh, r.sk, {{2, Vec3(0, 0, 1), 90.0}});
  REQUIRE(posed.n_vertices() == r.mesh.n_vertices());
  REQUIRE(posed.n_faces() == r.mesh.n_faces());
  for (auto f : r.mesh.faces()) {
    std::vector<int> a, b;
    for (auto v : r.mesh.fv_range(f)) a.push_back(v.idx());
    for (auto v : posed.fv_range(posed.face_handle(f.idx()))) b.push_back(v.idx());
    CHECK(a == b);
  }
  int moved = 0;
  for (auto v : r.mesh.vertices()) {
    Vec3 p = r.mesh.point(v), q = posed.point(v);
    if (r.sk.vertex_bone[v.idx()] == 2) {
      // 90 degrees about z through (2, 0.5, 0): (x, y) -> (2 - (y - 0.5), 0.5 + (x - 2)).
      CHECK(q[0] == Approx(2 - (p[1] - 0.5)).margin(1e-12));
      CHECK(q[1] == Approx(0.5 + (p[0] - 2)).margin(1e-12));
      if ((q - p).norm() > 1e-9) ++moved;
    } else {
      CHECK((q - p).norm() <= 1e-12);
    }
  }
  CHECK(moved > 0);
}

TEST_CASE("pose: rotations compose down the hierarchy", "[skeleton][pose]") {
  Rig r = chain_rig();
  // Rotating joint 1 by +30 and joint 2 by -30 about z: bone 1 and the branch turn by 30,
  // bone 2 keeps its direction (the two rotations cancel in orientation).
  auto q = pose_positions(r.mesh, r.sk, {{1, Vec3(0, 0, 1), 30.0}, {2, Vec3(0, 0, 2), -30.0}});
  for (auto v : r.mesh.vertices()) {
    int b = r.sk.vertex_bone[v.idx()];
    Vec3 p = r.mesh.point(v);
    if (b == 0) CHECK((q[v.idx()] - p).norm() <= 1e-12);
    if (b == 1 || b == 3) CHECK((q[v.idx()] - Vec3(1, 0.5, 0)).norm() == Approx((p - Vec3(1, 0.5, 0)).norm()));
  }
  // Bone 2 is translated rigidly: all its vertices move by the same vector.
  Vec3 shift(0, 0, 0);
  bool first = true;
  for (auto v : r.mesh.vertices()) {
    if (r.sk.vertex_bone[v.idx()] != 2) continue;
    Vec3 d = q[v.idx()] - r.mesh.point(v);
    if (first) shift = d, first = false;
    CHECK((d - shift).norm() < 1e-12);
  }
  CHECK(shift.norm() > 0.1);
}

TEST_CASE("pose: blending is continuous across a joint and optional", "[skeleton][pose]") {
  Rig r = chain_rig();
  PoseParams bp;
  bp.blend_radius = 0.25;
  auto rigid = pose_positions(r.mesh, r.sk, {{2, Vec3(0, 0, 1), 40.0}});
  auto blend = pose_positions(r.mesh, r.sk, {{2, Vec3(0, 0, 1), 40.0}}, bp);
  // Far from joint 2 both agree; near it the blended positions lie between the bones' transforms.
  double max_jump_rigid = 0, max_jump_blend = 0;
  for (auto e : r.mesh.edges()) {
    auto h = r.mesh.halfedge_handle(e, 0);
    int a = r.mesh.from_vertex_handle(h).idx(), b = r.mesh.to_vertex_handle(h).idx();
    auto on_chain = [&](int x) { return r.sk.vertex_bone[x] == 1 || r.sk.vertex_bone[x] == 2; };
    if (!on_chain(a) || !on_chain(b)) continue;  // the chain 1 -> 2 is what blending smooths
    double rest = (r.mesh.point(r.mesh.vertex_handle(a)) - r.mesh.point(r.mesh.vertex_handle(b))).norm();
    max_jump_rigid = std::max(max_jump_rigid, (rigid[a] - rigid[b]).norm() / rest);
    max_jump_blend = std::max(max_jump_blend, (blend[a] - blend[b]).norm() / rest);
  }
  CHECK(max_jump_blend < max_jump_rigid);
  for (auto v : r.mesh.vertices())
    if (r.mesh.point(v)[0] < 1.5 && r.sk.vertex_bone[v.idx()] <= 1) CHECK((blend[v.idx()] - r.mesh.point(v)).norm() <= 1e-12);
}

TEST_CASE("pose: bad input throws", "[skeleton][pose]") {
  Rig r = chain_rig();
  CHECK_THROWS_AS(pose_positions(r.mesh, r.sk, {{9, Vec3(0, 0, 1), 10.0}}), InvalidInputError);
  CHECK_THROWS_AS(pose_positions(r.mesh, r.sk, {{1, Vec3(0, 0, 0), 10.0}}), InvalidInputError);
  CHECK_THROWS_AS(pose_positions(r.mesh, r.sk, {{1, Vec3(0, 0, 1), NAN}}), InvalidInputError);
  PoseParams bad;
  bad.blend_radius = 0.9;
  CHECK_THROWS_AS(pose_positions(r.mesh, r.sk, {}, bad), InvalidInputError);
  ControlSkeleton s = r.sk;
  s.vertex_bone.pop_back();
  CHECK_THROWS_AS(pose_positions(r.mesh, s, {}), InvalidInputError);
  s = r.sk;
  s.vertex_bone[0] = 17;
  CHECK_THROWS_AS(pose_positions(r.mesh, s, {}), InvalidInputError);
  s = r.sk;
  s.joints[0].parent = 3;  // cycle 0 -> 3 -> 2 -> 1 -> 0
  CHECK_THROWS_AS(pose_positions(r.mesh, s, {}), InvalidInputError);
}

TEST_CASE("winding number: 1 inside, 0 outside a closed mesh", "[skeleton][winding]") {
  Mesh s = test::icosphere(2, 1.0);
  TriangleSoup t = triangle_soup(s);
  CHECK(winding_number(t, Vec3(0, 0, 0)) == Approx(1.0).margin(1e-9));
  CHECK(winding_number(t, Vec3(0.3, -0.5, 0.2)) == Approx(1.0).margin(1e-9));
  CHECK(winding_number(t, Vec3(2, 0, 0)) == Approx(0.0).margin(1e-9));
  CHECK(winding_number(t, Vec3(0, 0, 1.2)) == Approx(0.0).margin(1e-9));
  Mesh tor = test::torus(2.0, 0.5, 32, 16);
  TriangleSoup tt = triangle_soup(tor);
  CHECK(winding_number(tt, Vec3(2, 0, 0)) == Approx(1.0).margin(1e-6));
  CHECK(winding_number(tt, Vec3(0, 0, 0)) == Approx(0.0).margin(1e-6));  // the hole
}
