// Control skeletons of the generated characters (reeb::shapes): the pipeline,
// pose editing of one bone (issue 6 item 5), the CLI, and small versions of
// the ground-truth evaluation (items 1-3; the full sweep is [slow] and in
// benchmarks/bench_skeleton_eval).
#if __has_include("reeb/shapes/shapes.h")
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <fstream>
#include <iterator>
#include <map>
#include <set>

#include <nlohmann/json.hpp>

#include "reeb/mesh/attributes.h"
#include "reeb/mesh/errors.h"
#include "reeb/mesh/io.h"
#include "reeb/shapes/shapes.h"
#include "reeb/skeleton/evaluate.h"
#include "reeb/skeleton/pose.h"
#include "reeb/skeleton/skeleton.h"
#include "reebgraph_available.h"
#include "test_support.h"

using namespace reeb;
using namespace reeb::skeleton;

namespace {

shapes::Shape make(shapes::Kind kind, std::uint64_t pose, double noise = 0.0) {
  shapes::ShapeParams p;
  p.kind = kind;
  p.random_pose = pose;
  p.noise = noise;
  p.seed = pose;
  return shapes::generate_shape(p);
}

std::vector<Vec3> truth_positions(const shapes::GroundTruth& t) {
  std::vector<Vec3> out;
  for (const auto& j : t.joints) out.push_back(j.position);
  return out;
}

/// Bones that move when `joint` is rotated: those leaving it or any descendant.
std::set<int> moving_bones(const ControlSkeleton& sk, int joint) {
  auto d = descendants(sk, joint);
  std::set<int> js(d.begin(), d.end());
  js.insert(joint);
  std::set<int> out;
  for (const auto& b : sk.bones)
    if (js.count(b.from)) out.insert(b.id);
  return out;
}

}  // namespace

TEST_CASE("skeleton shapes: humanoid skeleton is a tree with every vertex on a bone", "[skeleton][shapes]") {
  REEB_REQUIRE_REEBGRAPH();
  auto s = make(shapes::Kind::humanoid, 1);
  ControlSkeleton sk = extract_skeleton(s.mesh);
  CHECK(sk.count(JointType::root) == 1);
  CHECK(sk.count(JointType::extremity) >= 5);
  CHECK(sk.count(JointType::branch) >= 3);
  for (const auto& j : sk.joints) {
    if (j.type == JointType::root) CHECK(j.parent == -1);
    else CHECK(j.parent >= 0);
  }
  for (const auto& b : sk.bones) {
    CHECK(b.tree);
    CHECK(sk.joints[b.to].parent == b.from);
  }
  REQUIRE(sk.vertex_bone.size() == s.mesh.n_vertices());
  for (int b : sk.vertex_bone) CHECK((b >= 0 && b < static_cast<int>(sk.bones.size())));
}

TEST_CASE("skeleton shapes: limb_base_offset puts a branch joint at the base of every protrusion", "[skeleton][shapes]") {
  REEB_REQUIRE_REEBGRAPH();
  auto s = make(shapes::Kind::humanoid, 1);
  PipelineParams off, on;
  off.skeleton.limb_base_offset = -1;
  on.skeleton.limb_base_offset = 0.01;
  on.skeleton.limb_base_merge = -1;
  ControlSkeleton a = extract_skeleton(s.mesh, off);
  ControlSkeleton b = extract_skeleton(s.mesh, on);
  int bases = 0;
  for (const auto& j : b.joints) {
    if (j.type != JointType::branch || j.arc < 0) continue;
    ++bases;
    // Just above its saddle, on an arc that ends at a tip: walking down its arc reaches an extremity.
    REQUIRE(j.parent >= 0);
    const Joint& saddle = b.joints[j.parent];
    CHECK(saddle.type == JointType::branch);
    CHECK(saddle.arc == -1);
    CHECK(j.f_initial - saddle.f_initial >= 0.01);
    CHECK(j.f_initial - saddle.f_initial < 0.03);
    int k = j.id, steps = 0;
    while (b.joints[k].type != JointType::extremity && steps++ < 100) {
      int next = -1;
      for (int c : b.children(k))
        if (b.joints[c].arc == j.arc || b.joints[c].type == JointType::extremity) next = c;
      REQUIRE(next >= 0);
      k = next;
    }
    CHECK(b.joints[k].type == JointType::extremity);
  }
  // Two legs, two arms and the head leave saddles; everything else is as without the option.
  CHECK(bases == b.count(JointType::extremity));
  CHECK(b.count(JointType::branch) == a.count(JointType::branch) + bases);
  CHECK(b.count(JointType::extremity) == a.count(JointType::extremity));
  CHECK(b.count(JointType::root) == 1);
  CHECK(b.bones.size() + 1 == b.joints.size());
  for (const auto& bone : b.bones) CHECK(b.joints[bone.to].parent == bone.from);
  REQUIRE(b.vertex_bone.size() == s.mesh.n_vertices());
  for (int v : b.vertex_bone) CHECK((v >= 0 && v < static_cast<int>(b.bones.size())));
}

TEST_CASE("skeleton shapes: base_merge_radius drops the protrusion bases that lie near their saddle's joint", "[skeleton][shapes]") {
  REEB_REQUIRE_REEBGRAPH();
  auto s = make(shapes::Kind::humanoid, 1);
  auto bases = [&](double radii) {
    PipelineParams p;
    p.skeleton.limb_base_offset = 0.01;
    p.skeleton.base_merge_radius = radii;
    ControlSkeleton sk = extract_skeleton(s.mesh, p);
    int n = 0;
    for (const auto& j : sk.joints) n += j.type == JointType::branch && j.arc >= 0;
    CHECK(sk.bones.size() + 1 == sk.joints.size());  // still a tree
    return n;
  };
  const int all = bases(-1);
  REQUIRE(all >= 5);  // legs, arms, head
  CHECK(bases(0) == all);     // no base lies exactly at its saddle's joint
  CHECK(bases(1e6) == 0);     // every base lies within a million contour radii of its saddle
  const int some = bases(3);  // the count can only fall as the radius grows
  CHECK(some <= all);
  CHECK(bases(6) <= some);
}

TEST_CASE("skeleton shapes: root_merge_radius moves a root on the body's surface onto its saddle", "[skeleton][shapes]") {
  REEB_REQUIRE_REEBGRAPH();
  // The quadruped's minimum of f lies on the torso's surface: a cap, one contour radius from the saddle above it.
  auto s = make(shapes::Kind::quadruped, 1);
  PipelineParams off, on, zero;
  on.skeleton.root_merge_radius = 1;
  zero.skeleton.root_merge_radius = 0;
  Mesh m1 = s.mesh, m2 = s.mesh, m3 = s.mesh;
  ControlSkeleton a = extract_skeleton(m1, off);
  ControlSkeleton b = extract_skeleton(m2, on);
  ControlSkeleton c = extract_skeleton(m3, zero);
  auto root_of = [](const ControlSkeleton& sk) {
    for (const auto& j : sk.joints)
      if (j.type == JointType::root) return j.id;
    return -1;
  };
  const int ra = root_of(a), rb = root_of(b);
  REQUIRE(ra >= 0);
  REQUIRE(rb >= 0);
  CHECK(b.count(JointType::root) == 1);
  CHECK(b.count(JointType::branch) == a.count(JointType::branch) - 1);  // the saddle's joint is now the root
  CHECK(b.count(JointType::extremity) == a.count(JointType::extremity));
  CHECK(b.count(JointType::constriction) == a.count(JointType::constriction));
  // The new root sits where the old root's child (the saddle) was, away from the old root.
  const auto kids = a.children(ra);
  REQUIRE(kids.size() == 1);
  const Joint& saddle = a.joints[kids[0]];
  CHECK(saddle.type == JointType::branch);
  CHECK((b.joints[rb].position - saddle.position).norm() < 1e-12);
  CHECK((b.joints[rb].position - a.joints[ra].position).norm() > 0.01 * bbox_diagonal(s.mesh));
  // Still a tree with every vertex on a bone.
  CHECK(b.bones.size() + 1 == b.joints.size());
  for (const auto& bone : b.bones) CHECK(b.joints[bone.to].parent == bone.from);
  REQUIRE(b.vertex_bone.size() == s.mesh.n_vertices());
  for (int v : b.vertex_bone) CHECK((v >= 0 && v < static_cast<int>(b.bones.size())));
  // A radius of 0 never fires (the minimum is not the saddle's barycenter).
  CHECK(c.count(JointType::branch) == a.count(JointType::branch));
  CHECK(c.joints.size() == a.joints.size());
}

TEST_CASE("skeleton shapes: section_open_end finds a neck whose girth stays flat down to the shoulders", "[skeleton][shapes]") {
  REEB_REQUIRE_REEBGRAPH();
  // Humanoid pose 24 (noise 0.5 %, as in bench_skeleton_eval): the head's measured band starts on the neck's plateau,
  // so its girth has no interior minimum there (docs/skeleton.md, "Eleventh session" and "Twelfth session").
  auto s = make(shapes::Kind::humanoid, 24, 0.005);
  const double diag = bbox_diagonal(s.mesh);
  Vec3 neck, head;
  for (const auto& j : s.truth.joints) {
    if (j.name == "neck") neck = j.position;
    if (j.name == "head") head = j.position;
  }
  auto near_neck = [&](const ControlSkeleton& sk) {
    int n = 0;
    for (const auto& j : sk.joints)
      if (j.type == JointType::constriction &&
          std::min((j.position - neck).norm(), (j.position - head).norm()) < 0.05 * diag)
        ++n;
    return n;
  };
  PipelineParams off, on;
  off.skeleton = articulated_params();
  off.skeleton.section_open_end = 0;
  on.skeleton = off.skeleton;
  on.skeleton.section_open_end = 0.1;
  Mesh m1 = s.mesh, m2 = s.mesh;
  const ControlSkeleton a = extract_skeleton(m1, off), b = extract_skeleton(m2, on);
  CHECK(near_neck(a) == 0);
  CHECK(near_neck(b) == 1);
  CHECK(b.count(JointType::constriction) == a.count(JointType::constriction) + 1);
  CHECK(b.bones.size() + 1 == b.joints.size());
}

TEST_CASE("skeleton shapes: rotating one bone moves exactly its subtree (item 5)", "[skeleton][shapes][pose]") {
  REEB_REQUIRE_REEBGRAPH();
  auto s = make(shapes::Kind::humanoid, 2);
  ControlSkeleton sk = extract_skeleton(s.mesh);
  // A joint with a non-trivial subtree that is not the whole body: the constriction
  // or branch whose moving part is the smallest above 2 % of the vertices.
  int pick = -1;
  std::size_t pick_count = 0;
  for (const auto& j : sk.joints) {
    if (j.type == JointType::root || j.type == JointType::extremity) continue;
    auto mb = moving_bones(sk, j.id);
    std::size_t n = std::count_if(sk.vertex_bone.begin(), sk.vertex_bone.end(), [&](int b) { return mb.count(b) > 0; });
    if (n > s.mesh.n_vertices() / 50 && n < s.mesh.n_vertices() / 2 && (pick < 0 || n < pick_count)) pick = j.id, pick_count = n;
  }
  REQUIRE(pick >= 0);
  auto mb = moving_bones(sk, pick);
  Mesh posed = pose_mesh(s.mesh, sk, {{pick, Vec3(0.3, 0.2, 1.0), 35.0}});
  REQUIRE(posed.n_vertices() == s.mesh.n_vertices());
  REQUIRE(posed.n_faces() == s.mesh.n_faces());
  for (auto f : s.mesh.faces()) {
    auto a = s.mesh.fv_range(f).to_vector([](VertexHandle v) { return v.idx(); });
    auto b = posed.fv_range(posed.face_handle(f.idx())).to_vector([](VertexHandle v) { return v.idx(); });
    REQUIRE(a == b);
  }
  std::size_t moved = 0, still_violations = 0, subtree = 0;
  const Vec3 pivot = sk.joints[pick].position;
  for (auto v : s.mesh.vertices()) {
    double d = (posed.point(v) - s.mesh.point(v)).norm();
    if (mb.count(sk.vertex_bone[v.idx()])) {
      ++subtree;
      if (d > 1e-9) ++moved;
      // A rigid rotation about the pivot keeps the distance to it.
      CHECK((posed.point(v) - pivot).norm() == Approx((s.mesh.point(v) - pivot).norm()).epsilon(1e-9));
    } else if (d > 1e-12) {
      ++still_violations;
    }
  }
  CHECK(still_violations == 0);
  CHECK(moved == subtree);  // only vertices on the rotation axis could stay; a generic axis has none
  CHECK(subtree == pick_count);
}

TEST_CASE("skeleton shapes: reebtool skeleton + pose round trip", "[skeleton][shapes][cli]") {
  REEB_REQUIRE_REEBGRAPH();
  auto s = make(shapes::Kind::hand, 3);
  std::string dir = test::scratch_dir("skeleton_cli");
  save_mesh(s.mesh, dir + "/hand.off");
  auto r = test::run_reebtool("skeleton '" + dir + "/hand.off' -o '" + dir + "/sk.json' --obj '" + dir +
                              "/sk.obj' --ply '" + dir + "/bones.ply' --png '" + dir + "/view.png'");
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  std::ifstream in(dir + "/sk.json");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const nlohmann::json j = nlohmann::json::parse(text);
  REQUIRE(j["vertex_bone"].size() == s.mesh.n_vertices());
  REQUIRE(j["joints"].size() >= 2);
  // The CLI formats vertex_bone itself (apps/reebtool/cmd_skeleton.cpp): the
  // file must be exactly what nlohmann's dump(2) writes for the same document.
  CHECK(text == j.dump(2) + "\n");
  auto r_stdout = test::run_reebtool("-q skeleton '" + dir + "/hand.off'");
  REQUIRE(r_stdout.exit_code == 0);
  CHECK(r_stdout.out == text);
  int roots = 0, child = -1;
  for (const auto& jt : j["joints"]) {
    if (jt["parent"] == -1) ++roots;
    else if (child < 0 && jt["type"] != "extremity") child = jt["id"];
  }
  CHECK(roots == 1);
  REQUIRE(child >= 0);
  for (const auto& b : j["bones"]) CHECK(j["joints"][b["to"].get<int>()]["parent"] == b["from"]);
  r = test::run_reebtool("pose '" + dir + "/hand.off' --skeleton '" + dir + "/sk.json' --rotate " +
                         std::to_string(child) + ":0,0,1:20 -o '" + dir + "/posed.obj'");
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  Mesh posed = load_mesh(dir + "/posed.obj");
  CHECK(posed.n_vertices() == s.mesh.n_vertices());
  CHECK(posed.n_faces() == s.mesh.n_faces());
  // Bad rotation spec and missing skeleton: clear errors, exit 1.
  r = test::run_reebtool("pose '" + dir + "/hand.off' --skeleton '" + dir + "/sk.json' --rotate x:1,2:3 -o '" + dir +
                         "/p.obj'");
  CHECK(r.exit_code == 1);
  CHECK(r.err.find("--rotate") != std::string::npos);
  r = test::run_reebtool("pose '" + dir + "/hand.off' --skeleton '" + dir + "/nope.json' --rotate 1:0,0,1:3 -o '" + dir +
                         "/p.obj'");
  CHECK(r.exit_code == 1);
  CHECK(r.err.find("nope.json") != std::string::npos);
}

TEST_CASE("skeleton shapes: reebtool skeleton --limb-base --limb-merge --merge-radius --root-merge --preset reach the library", "[skeleton][shapes][cli]") {
  REEB_REQUIRE_REEBGRAPH();
  auto s = make(shapes::Kind::humanoid, 1);
  std::string dir = test::scratch_dir("skeleton_cli_limb");
  save_mesh(s.mesh, dir + "/h.off");
  Mesh loaded = load_mesh(dir + "/h.off");  // the CLI's input, exactly
  auto counts = [&](const std::string& flags) {
    auto r = test::run_reebtool("-q skeleton '" + dir + "/h.off' " + flags);
    INFO(flags << ": " << r.err);
    REQUIRE(r.exit_code == 0);
    const nlohmann::json j = nlohmann::json::parse(r.out);
    return std::array<int, 4>{j["counts"]["root"].get<int>(), j["counts"]["branch"].get<int>(),
                              j["counts"]["extremity"].get<int>(), j["counts"]["constriction"].get<int>()};
  };
  auto library = [&](double base, double merge, double radius, double root = -1) {
    PipelineParams p;
    p.skeleton.limb_base_offset = base;
    p.skeleton.limb_base_merge = merge;
    p.skeleton.joint_merge_radius = radius;
    p.skeleton.root_merge_radius = root;
    Mesh m = loaded;
    ControlSkeleton sk = extract_skeleton(m, p);
    return std::array<int, 4>{sk.count(JointType::root), sk.count(JointType::branch), sk.count(JointType::extremity),
                              sk.count(JointType::constriction)};
  };
  const auto off = counts("");
  const auto bases = counts("--limb-base 0.01");
  CHECK(off == library(-1, -1, -1));
  CHECK(bases == library(0.01, -1, -1));
  CHECK(bases[1] > off[1]);  // the protrusion bases are branch joints
  CHECK(counts("--limb-base 0 --limb-merge 0.6") == library(0, 0.6, -1));
  const auto merged = counts("--merge-radius 3");
  CHECK(merged == library(-1, -1, 3));
  CHECK(merged[3] <= off[3]);  // merging only drops constrictions
  CHECK(counts("--root-merge 2") == library(-1, -1, -1, 2));
  // The articulated preset is the eight options of the combination (the same as the library's articulated_params()),
  // and explicit options still win over it.
  const auto combo = counts("--section-prominence 0.015 --limb-base 0 --merge-radius 0.75 --root-merge 1 "
                            "--section-bend 25 --section-bend-reach 2 --section-open-end 0.1 --end-margin 0.07");
  CHECK(counts("--preset articulated") == combo);
  {
    PipelineParams p;
    p.skeleton = articulated_params();
    Mesh m = loaded;
    ControlSkeleton sk = extract_skeleton(m, p);
    CHECK(combo == (std::array<int, 4>{sk.count(JointType::root), sk.count(JointType::branch),
                                       sk.count(JointType::extremity), sk.count(JointType::constriction)}));
  }
  CHECK(combo != off);
  CHECK(counts("--preset articulated --section-prominence 0 --limb-base -1 --merge-radius -1 --root-merge -1 --end-margin 0") ==
        off);
  CHECK(counts("--preset thesis") == off);
  auto bad_preset = test::run_reebtool("skeleton '" + dir + "/h.off' --preset cartoon");
  CHECK(bad_preset.exit_code != 0);
  CHECK(bad_preset.err.find("--preset") != std::string::npos);
  // Out of range: a clear error naming the option, non-zero exit.
  auto bad = test::run_reebtool("skeleton '" + dir + "/h.off' --merge-radius 1000");
  CHECK(bad.exit_code != 0);
  CHECK(bad.err.find("--merge-radius") != std::string::npos);
  auto bad_root = test::run_reebtool("skeleton '" + dir + "/h.off' --root-merge 1000");
  CHECK(bad_root.exit_code != 0);
  CHECK(bad_root.err.find("--root-merge") != std::string::npos);
}

TEST_CASE("skeleton shapes: small ground-truth evaluation, one pose per kind", "[skeleton][shapes][eval]") {
  REEB_REQUIRE_REEBGRAPH();
  for (auto kind : {shapes::Kind::hand, shapes::Kind::humanoid, shapes::Kind::quadruped}) {
    auto s = make(kind, 4, 0.005);
    ControlSkeleton sk = extract_skeleton(s.mesh);
    double radius = 0.05 * bbox_diagonal(s.mesh);
    JointMatch m = match_joints(sk, truth_positions(s.truth), radius, s.truth.tips);
    InsideCheck ic = inside_check(s.mesh, sk, 200);
    INFO("kind " << static_cast<int>(kind) << ": recall " << m.recall() << " precision " << m.precision());
    // Regression levels of the measured method (docs/skeleton.md: 10-pose means
    // 79-88 % recall, 73-86 % precision, 94-95 % of joints inside); the issue's
    // targets are checked by the [slow][!mayfail] sweep below.
    CHECK(m.recall() >= 0.7);
    CHECK(m.precision() >= 0.65);
    CHECK(ic.joint_fraction() >= 0.85);
    CHECK(ic.point_fraction() >= 0.99);
  }
}

// The targets (recall >= 90 %, precision >= 80 %, counts agree in >= 9 of
// 10 poses). Not all are met yet (docs/skeleton.md has the measured table):
// [!mayfail] reports the misses without failing the run.
namespace {
void full_sweep(const PipelineParams& params) {
  for (auto kind : {shapes::Kind::hand, shapes::Kind::humanoid, shapes::Kind::quadruped}) {
    int truth = 0, found = 0, joints = 0, correct = 0;
    std::map<std::array<int, 4>, int> counts;
    for (std::uint64_t pose = 1; pose <= 10; ++pose) {
      auto s = make(kind, pose, 0.005);
      ControlSkeleton sk = extract_skeleton(s.mesh, params);
      JointMatch m = match_joints(sk, truth_positions(s.truth), 0.05 * bbox_diagonal(s.mesh), s.truth.tips);
      truth += m.truth, found += m.found, joints += m.joints, correct += m.correct;
      InsideCheck ic = inside_check(s.mesh, sk, 200);
      CHECK(ic.joints_inside == ic.joints);
      CHECK(ic.point_fraction() >= 0.99);
      ++counts[{sk.count(JointType::root), sk.count(JointType::branch), sk.count(JointType::extremity),
                sk.count(JointType::constriction)}];
    }
    int mode = 0;
    for (auto& [k, n] : counts) mode = std::max(mode, n);
    INFO("kind " << static_cast<int>(kind));
    CHECK(double(found) / truth >= 0.9);
    CHECK(double(correct) / joints >= 0.8);
    CHECK(mode >= 9);
  }
}
}  // namespace

TEST_CASE("skeleton shapes: full ground-truth sweep, 10 poses per kind (items 1-3)", "[skeleton][shapes][eval][slow][!mayfail]") {
  REEB_REQUIRE_REEBGRAPH();
  full_sweep(PipelineParams{});
}

// The same sweep with the articulated preset meets every target on these seeds (docs/skeleton.md, "Twelfth
// session": hand 94.5/90.0 % and 9/10, humanoid 96.5/95.7 % and 10/10, quadruped 97.0/83.6 % and 10/10).
TEST_CASE("skeleton shapes: full ground-truth sweep with the articulated preset (items 1-3)", "[skeleton][shapes][eval][slow]") {
  REEB_REQUIRE_REEBGRAPH();
  PipelineParams p;
  p.skeleton = articulated_params();
  full_sweep(p);
}
#endif

namespace {
int feature_count(Mesh& m) {
  auto f = require(m, attr::morse_feature);
  int n = 0;
  for (auto v : m.vertices()) n += f[v] ? 1 : 0;
  return n;
}
}  // namespace

TEST_CASE("skeleton shapes: extract_skeleton(mesh, {}, &t) uses the default epsilon", "[skeleton][shapes]") {
  REEB_REQUIRE_REEBGRAPH();
  shapes::ShapeParams sp;
  sp.kind = shapes::Kind::star;
  sp.arms = 6;
  sp.noise = 0.005;
  sp.seed = 3;
  Mesh base = shapes::generate_shape(sp).mesh;
  // The test can fail: epsilon = 0 is rejected by the Morse function, so a
  // braced {} that lost the default would throw.
  Mesh mz = base;
  PipelineParams zero;
  zero.epsilon = 0;
  CHECK_THROWS_AS(extract_skeleton(mz, zero), reeb::Error);
  Mesh m1 = base;
  ControlSkeleton named = extract_skeleton(m1, PipelineParams{});
  const int defaults = feature_count(m1);
  // Brace-initialised, with and without the times argument.
  Mesh m2 = base;
  StageTimes t;
  ControlSkeleton braced;
  REQUIRE_NOTHROW(braced = extract_skeleton(m2, {}, &t));
  CHECK(feature_count(m2) == defaults);
  CHECK(braced.joints.size() == named.joints.size());
  CHECK(t.morse > 0);
  Mesh m3 = base;
  REQUIRE_NOTHROW(extract_skeleton(m3, {}));
  CHECK(feature_count(m3) == defaults);
}
