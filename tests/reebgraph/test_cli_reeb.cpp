#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include <fstream>

#include "test_support.h"

using reeb::test::run_reebtool;

TEST_CASE("reebtool reeb: JSON on the example torus", "[reebgraph][cli]") {
  const std::string mesh = std::string(REEB_SOURCE_DIR) + "/examples/meshes/torus.off";
  const std::string out = reeb::test::scratch_dir("cli_reeb") + "/graph.json";
  auto r = run_reebtool("-q reeb '" + mesh + "' --json -o '" + out + "'");
  REQUIRE(r.exit_code == 0);
  auto j = nlohmann::json::parse(r.out);
  CHECK(j["loops"] == 1);
  CHECK(j["components"] == 1);
  const int minima = j["critical"]["minima"], maxima = j["critical"]["maxima"], saddles = j["critical"]["saddles"];
  CHECK(minima == 1);
  CHECK(minima - saddles + maxima == 0);  // Euler characteristic of the torus
  CHECK(j["nodes"].size() == std::size_t(minima + maxima + saddles));
  for (auto& n : j["nodes"]) {
    const std::string t = n["type"];
    CHECK((t == "minimum" || t == "maximum" || t == "split_saddle" || t == "merge_saddle"));
    CHECK(n["position"].size() == 3);
  }
  int total = 0;
  for (auto& a : j["arcs"]) {
    total += int(a["vertex_count"]);
    const std::string c = a["chart"];
    CHECK((c == "disk" || c == "annulus"));
  }
  CHECK(total + int(j["nodes"].size()) == int(j["vertices"]));
  CHECK(int(j["arcs"].size()) - int(j["nodes"].size()) + int(j["components"]) == int(j["loops"]));
  std::ifstream in(out);
  REQUIRE(in.good());
  auto jf = nlohmann::json::parse(in);
  CHECK(jf == j);
}

TEST_CASE("reebtool reeb: open mesh is capped, bad file is an error", "[reebgraph][cli]") {
  const std::string dir = reeb::test::scratch_dir("cli_reeb_open");
  // An open box (cube without its top face): capped, genus 0.
  reeb::test::write_text(dir + "/box.off",
                         "OFF\n8 10 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n0 0 1\n1 0 1\n1 1 1\n0 1 1\n"
                         "3 0 2 1\n3 0 3 2\n3 0 1 5\n3 0 5 4\n3 1 2 6\n3 1 6 5\n3 2 3 7\n3 2 7 6\n3 3 0 4\n3 3 4 7\n");
  auto r = run_reebtool("reeb '" + dir + "/box.off' --json");
  REQUIRE(r.exit_code == 0);
  auto j = nlohmann::json::parse(r.out);
  CHECK(j["capped_loops"] == 1);
  CHECK(j["loops"] == 0);
  CHECK(j["vertices"] == 8);
  for (auto& n : j["nodes"]) {
    CHECK(int(n["vertex"]) >= 0);
    CHECK(int(n["vertex"]) < 8);
  }
  auto bad = run_reebtool("reeb '" + dir + "/missing.off'");
  CHECK(bad.exit_code == 1);
  CHECK(bad.err.find("missing.off") != std::string::npos);
}
