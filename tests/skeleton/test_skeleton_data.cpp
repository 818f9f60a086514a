// The pipeline on real meshes of ../shared/data (skipped when absent).
#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>

#include "reeb/mesh/io.h"
#include "reeb/skeleton/evaluate.h"
#include "reeb/skeleton/skeleton.h"
#include "reebgraph_available.h"
#include "test_support.h"

using namespace reeb;
using namespace reeb::skeleton;

TEST_CASE("skeleton data: CGAL hand (a fist) has one root, its extremities, joints inside", "[skeleton][data]") {
  REEB_REQUIRE_REEBGRAPH();
  REEB_REQUIRE_SHARED_DATA(data);
  Mesh m = load_mesh(data + "/cgal/hand.off");
  ControlSkeleton sk = extract_skeleton(m);
  CHECK(sk.count(JointType::root) == 1);
  // CGAL's hand is a closed fist: the Morse function finds 2 features (wrist, thumb).
  CHECK(sk.count(JointType::extremity) >= 2);
  CHECK(sk.vertex_bone.size() == m.n_vertices());
  for (int b : sk.vertex_bone) CHECK(b >= 0);
}

// Issue 6 item 2 on a real mesh. Third session: 10/10 joints and 1186/1187 polyline
// points inside (8/9 and 92.6 % at the end of the second session; not bisected which change fixed it).
TEST_CASE("skeleton data: CGAL hand joints and polylines inside (winding number)", "[skeleton][data]") {
  REEB_REQUIRE_REEBGRAPH();
  REEB_REQUIRE_SHARED_DATA(data);
  Mesh m = load_mesh(data + "/cgal/hand.off");
  ControlSkeleton sk = extract_skeleton(m);
  InsideCheck ic = inside_check(m, sk, 300);
  CHECK(ic.joint_fraction() == 1.0);
  CHECK(ic.point_fraction() >= 0.99);
}

TEST_CASE("skeleton data: the open horse is capped and reported on its own vertices", "[skeleton][data]") {
  REEB_REQUIRE_REEBGRAPH();
  REEB_REQUIRE_SHARED_DATA(data);
  Mesh m = load_mesh(data + "/anim/horse-gallop/0001.obj");
  const auto nv = m.n_vertices(), nf = m.n_faces();
  ControlSkeleton sk = extract_skeleton(m);
  CHECK(m.n_vertices() == nv);  // the input mesh is not modified
  CHECK(m.n_faces() == nf);
  REQUIRE(sk.vertex_bone.size() == nv);
  for (int b : sk.vertex_bone) CHECK((b >= 0 && b < static_cast<int>(sk.bones.size())));
  CHECK(sk.count(JointType::extremity) >= 4);
}

TEST_CASE("skeleton data: reebtool skeleton fails cleanly on bad input", "[skeleton][cli]") {
  std::string dir = test::scratch_dir("skeleton_bad");
  test::write_text(dir + "/empty.off", "");
  auto r = test::run_reebtool("skeleton '" + dir + "/empty.off' -o '" + dir + "/x.json'");
  CHECK(r.exit_code == 1);
  CHECK(r.err.find("empty.off") != std::string::npos);
  r = test::run_reebtool("skeleton '" + dir + "/missing.off'");
  CHECK(r.exit_code == 1);
  r = test::run_reebtool("skeleton");
  CHECK(r.exit_code == 2);
}

TEST_CASE("skeleton data: reebtool skeleton replaces existing output files exactly", "[skeleton][cli]") {
  REEB_REQUIRE_REEBGRAPH();
  std::string dir = test::scratch_dir("skeleton_overwrite");
  save_mesh(test::icosphere(3), dir + "/ball.off");
  const std::string outputs = " -o '" + dir + "/%.json' --obj '" + dir + "/%.obj' --ply '" + dir + "/%.ply'";
  auto with = [&](const std::string& name) {
    std::string s = outputs;
    for (std::size_t at; (at = s.find('%')) != std::string::npos;) s.replace(at, 1, name);
    return s;
  };
  auto fresh = test::run_reebtool("skeleton '" + dir + "/ball.off'" + with("fresh"));
  REQUIRE(fresh.exit_code == 0);
  // Existing files longer and shorter than the new contents: both end up
  // holding exactly what a fresh file gets (write_file cuts the longer ones).
  for (const char* ext : {".json", ".obj", ".ply"}) {
    const std::string size = test::read_text(dir + "/fresh" + ext);
    test::write_text(dir + "/long" + ext, std::string(size.size() + 100000, 'x'));
    test::write_text(dir + "/short" + ext, "x");
  }
  for (const char* name : {"long", "short"}) {
    auto r = test::run_reebtool("skeleton '" + dir + "/ball.off'" + with(name));
    REQUIRE(r.exit_code == 0);
    for (const char* ext : {".json", ".obj", ".ply"}) {
      INFO(name << ext);
      CHECK(test::read_text(dir + "/" + name + ext) == test::read_text(dir + "/fresh" + ext));
    }
  }
  // An output that cannot be opened: one line, exit 1.
  auto bad = test::run_reebtool("skeleton '" + dir + "/ball.off' -o '" + dir + "/no/such/dir/x.json'");
  CHECK(bad.exit_code == 1);
  CHECK(bad.err.find("x.json: cannot open for writing") != std::string::npos);
}

TEST_CASE("skeleton data: every real mesh of ../shared/data (item 4)", "[skeleton][data][slow]") {
  REEB_REQUIRE_REEBGRAPH();
  REEB_REQUIRE_SHARED_DATA(data);
  namespace fs = std::filesystem;
  std::vector<std::string> files;
  for (const char* dir : {"/cgal", "/psb/off"})
    for (const auto& e : fs::directory_iterator(data + dir))
      if (e.path().extension() == ".off") files.push_back(e.path().string());
  files.push_back(data + "/anim/horse-gallop/0001.obj");
  files.push_back(data + "/anim/cylinder-all/cylinder.obj");
  std::sort(files.begin(), files.end());
  PipelineParams articulated;
  articulated.skeleton = articulated_params();
  for (const auto& f : files) {
    for (const PipelineParams& p : {PipelineParams{}, articulated}) {
      INFO(f << (p.skeleton.root_merge_radius >= 0 ? " (articulated preset)" : " (defaults)"));
      Mesh m = load_mesh(f);
      ControlSkeleton sk;
      REQUIRE_NOTHROW(sk = extract_skeleton(m, p));
      CHECK(sk.vertex_bone.size() == m.n_vertices());
      for (int b : sk.vertex_bone) CHECK((b >= 0 && b < static_cast<int>(sk.bones.size())));
      CHECK(sk.count(JointType::root) >= 1);
      // Up to 1000 sampled polyline points: with 300 the rigged cylinder's ~400 points were sampled every other
      // one, 0.98995 with the articulated preset where all of them give 0.9925.
      InsideCheck ic = inside_check(m, sk, 1000);
      CHECK(ic.joint_fraction() == 1.0);   // item 2: every joint (keep_inside)
      CHECK(ic.point_fraction() >= 0.99);  // and at least 99 % of polyline points
    }
  }
}
