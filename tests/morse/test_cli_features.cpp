#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include "reeb/mesh/io.h"
#include "test_support.h"

using namespace reeb;

TEST_CASE("reebtool features: JSON on a sphere and on an open grid", "[morse][cli]") {
  const std::string dir = test::scratch_dir("cli_features");
  save_mesh(test::icosphere(3), dir + "/sphere.off");
  auto r = test::run_reebtool("-q features --json '" + dir + "/sphere.off'");
  REQUIRE(r.exit_code == 0);
  auto j = nlohmann::json::parse(r.out);
  CHECK(j["features"].size() == 2);
  CHECK(j["diameter_endpoints"].size() == 2);
  CHECK(j["diameter"].get<double>() > 3.0);
  CHECK(j["epsilon"].get<double>() == 0.05);
  CHECK(j["critical"]["minima"] == 1);
  CHECK(j["critical"]["maxima"] == 2);
  CHECK(j["critical"]["saddles"] == 1);
  for (const auto& f : j["features"]) {
    CHECK(f["vertex"].get<int>() >= 0);
    CHECK(f["position"].size() == 3);
  }

  // An open mesh is capped; features are reported on original vertices only.
  save_mesh(test::grid(20, 10, 2.0, 1.0), dir + "/grid.off");
  r = test::run_reebtool("-q features --json --geodesic dijkstra --epsilon 0.1 --persistence 0 '" + dir + "/grid.off'");
  REQUIRE(r.exit_code == 0);
  j = nlohmann::json::parse(r.out);
  CHECK(j["capped"] == true);
  CHECK(j["epsilon"].get<double>() == 0.1);
  for (const auto& f : j["features"]) CHECK(f["vertex"].get<int>() < 200);
  CHECK(j["critical"]["minima"] == 1);
}

TEST_CASE("reebtool features: bad input and bad options", "[morse][cli]") {
  const std::string dir = test::scratch_dir("cli_features_bad");
  auto r = test::run_reebtool("features '" + dir + "/missing.off'");
  CHECK(r.exit_code == 1);
  CHECK(r.err.find("missing.off") != std::string::npos);
  save_mesh(test::icosphere(1), dir + "/s.off");
  r = test::run_reebtool("features --geodesic heat '" + dir + "/s.off'");
  CHECK(r.exit_code == 2);
  r = test::run_reebtool("features --epsilon 2 '" + dir + "/s.off'");
  CHECK(r.exit_code == 2);
}
