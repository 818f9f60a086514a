// reebtool generate: files, truth, determinism (byte-identical), frames, and
// `reebtool info` on the result (issue 3 items 1-3 through the CLI).

#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "test_support.h"

using reeb::test::run_reebtool;

namespace {

nlohmann::json info(const std::string& mesh) {
  auto r = run_reebtool("info --json " + mesh);
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  return nlohmann::json::parse(r.out);
}

}  // namespace

TEST_CASE("generate writes a mesh that info reports closed, manifold, one component, exact genus", "[shapes][cli]") {
  std::string dir = reeb::test::scratch_dir("cli_generate");
  struct Case {
    std::string args;
    int genus;
  };
  for (const Case& c : {Case{"torus --resolution 20", 1}, Case{"genus --genus 4 --resolution 40", 4},
                        Case{"star --arms 7 --random-pose 3", 0}}) {
    INFO(c.args);
    std::string mesh = dir + "/m.off", truth = dir + "/t.json";
    auto r = run_reebtool("generate " + c.args + " -o " + mesh + " --truth " + truth);
    INFO(r.err);
    REQUIRE(r.exit_code == 0);
    auto j = info(mesh);
    CHECK(j["closed"] == true);
    CHECK(j["manifold"] == true);
    CHECK(j["components"] == 1);
    CHECK(j["degenerate_faces"] == 0);
    CHECK(j["genus"] == c.genus);
    CHECK(j["dropped_faces"] == 0);
    auto t = nlohmann::json::parse(reeb::test::read_text(truth));
    CHECK(t["genus"] == c.genus);
    CHECK(t["face_part"].size() == j["faces"].get<std::size_t>());
  }
}

TEST_CASE("generate is byte-identical for the same arguments", "[shapes][cli]") {
  std::string dir = reeb::test::scratch_dir("cli_generate_det");
  std::string args = "generate hand --random-pose 4 --noise 0.003 --seed 9";
  REQUIRE(run_reebtool(args + " -o " + dir + "/a.obj --truth " + dir + "/a.json").exit_code == 0);
  REQUIRE(run_reebtool(args + " -o " + dir + "/b.obj --truth " + dir + "/b.json").exit_code == 0);
  CHECK(reeb::test::read_text(dir + "/a.obj") == reeb::test::read_text(dir + "/b.obj"));
  CHECK(reeb::test::read_text(dir + "/a.json") == reeb::test::read_text(dir + "/b.json"));
  CHECK(reeb::test::read_text(dir + "/a.obj").size() > 1000);
  REQUIRE(run_reebtool("generate hand --random-pose 5 --noise 0.003 --seed 9 -o " + dir + "/c.obj").exit_code == 0);
  CHECK(reeb::test::read_text(dir + "/a.obj") != reeb::test::read_text(dir + "/c.obj"));
}

TEST_CASE("generate --frames writes one mesh and one truth per frame", "[shapes][cli]") {
  std::string dir = reeb::test::scratch_dir("cli_generate_frames");
  auto r = run_reebtool("generate quadruped --frames 3 --random-pose 2 -o " + dir + "/f_%02d.off --truth " + dir +
                        "/truth");
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  std::vector<std::string> faces;
  std::vector<nlohmann::json> truths;
  for (int i = 0; i < 3; ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "/f_%02d.off", i);
    std::string text = reeb::test::read_text(dir + name);
    REQUIRE(!text.empty());
    faces.push_back(text.substr(text.find("\n3 ")));  // the face block (vertex lines start with coordinates)
    std::snprintf(name, sizeof name, "/truth/frame_%03d.json", i);
    truths.push_back(nlohmann::json::parse(reeb::test::read_text(dir + name)));
  }
  CHECK(faces[0] == faces[1]);
  CHECK(faces[0] == faces[2]);
  CHECK(truths[0]["joints"] != truths[2]["joints"]);
  CHECK(truths[0]["face_part"] == truths[2]["face_part"]);
}

TEST_CASE("generate rejects bad arguments with a message", "[shapes][cli]") {
  auto r = run_reebtool("generate cube");
  CHECK(r.exit_code == 1);
  CHECK(r.err.find("cube") != std::string::npos);
  r = run_reebtool("generate hand --resolution 20");
  CHECK(r.exit_code == 1);
  CHECK(r.err.find("minimum") != std::string::npos);
  r = run_reebtool("generate star --arms 40");
  CHECK(r.exit_code == 2);
  r = run_reebtool("generate humanoid --pose elbow_l=1,2");
  CHECK(r.exit_code == 1);
  std::string dir = reeb::test::scratch_dir("cli_generate_bad");
  r = run_reebtool("generate sphere --frames 2 -o " + dir + "/x_%d_%d.off");
  CHECK(r.exit_code == 1);
}
