#include <catch2/catch.hpp>

#include <string>

#include "reeb/mesh/io.h"
#include "reeb/render/render.h"
#include "test_support.h"

using namespace reeb;

TEST_CASE("reebtool render writes a PNG of the requested size", "[render][cli]") {
  const std::string dir = test::scratch_dir("render_cli");
  save_mesh(test::torus(2, 0.8, 48, 24), dir + "/torus.off");
  test::write_text(dir + "/skel.json",
                   R"({"joints":[{"id":0,"type":"root","parent":-1,"position":[0,0,0]},)"
                   R"({"id":1,"type":"extremity","parent":0,"position":[2,0,0]}],)"
                   R"("bones":[{"id":0,"from":0,"to":1}]})");
  for (const std::string color : {"none", "curvature_index", "mean_curvature", "component"}) {
    INFO(color);
    auto r = test::run_reebtool("render '" + dir + "/torus.off' -o '" + dir + "/t.png' --size 120,90 --color-by " +
                                color + " --view 0,1,1 --up 0,0,1 --skeleton '" + dir + "/skel.json'");
    REQUIRE(r.exit_code == 0);
    render::Image img = render::read_png(dir + "/t.png");
    CHECK(img.width == 120);
    CHECK(img.height == 90);
  }
}

TEST_CASE("reebtool render reports bad input", "[render][cli]") {
  const std::string dir = test::scratch_dir("render_cli_bad");
  save_mesh(test::tetrahedron(), dir + "/tet.off");
  auto r = test::run_reebtool("render '" + dir + "/tet.off' -o /nonexistent-dir/out.png");
  CHECK(r.exit_code == 1);
  CHECK(r.err.find("/nonexistent-dir/out.png") != std::string::npos);
  r = test::run_reebtool("render '" + dir + "/missing.off' -o '" + dir + "/x.png'");
  CHECK(r.exit_code == 1);
  CHECK(r.err.find("missing.off") != std::string::npos);
  test::write_text(dir + "/bad.json", "{not json");
  r = test::run_reebtool("render '" + dir + "/tet.off' -o '" + dir + "/x.png' --skeleton '" + dir + "/bad.json'");
  CHECK(r.exit_code == 1);
  CHECK(r.err.find("bad.json") != std::string::npos);
  r = test::run_reebtool("render '" + dir + "/tet.off' -o '" + dir + "/x.png' --color-by nonsense");
  CHECK(r.exit_code == 2);
  r = test::run_reebtool("render '" + dir + "/tet.off' -o '" + dir + "/x.png' --size 0,10");
  CHECK(r.exit_code == 1);
}
