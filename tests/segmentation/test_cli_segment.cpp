#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include <map>
#include <sstream>

#include "reeb/segmentation/evaluate.h"
#include "test_support.h"

using reeb::test::run_reebtool;

namespace {

/// The OFF text of `off` without its face number `drop` (a one-triangle hole).
std::string without_face(const std::string& off, std::size_t drop) {
  std::istringstream in(off);
  std::string header, line;
  std::getline(in, header);
  std::size_t nv = 0, nf = 0, ne = 0;
  std::getline(in, line);
  std::istringstream(line) >> nv >> nf >> ne;
  std::string out = header + "\n" + std::to_string(nv) + " " + std::to_string(nf - 1) + " 0\n";
  for (std::size_t i = 0; i < nv && std::getline(in, line); ++i) out += line + "\n";
  for (std::size_t f = 0; f < nf && std::getline(in, line); ++f)
    if (f != drop) out += line + "\n";
  return out;
}

/// Fraction of faces whose label in `b` is the one the majority of their label in `a` maps to.
double agreement(const std::vector<int>& a, const std::vector<int>& b) {
  std::map<std::pair<int, int>, int> pairs;
  for (std::size_t i = 0; i < a.size(); ++i) ++pairs[{a[i], b[i]}];
  std::map<int, std::pair<int, int>> best;  // label in a -> (count, label in b)
  for (const auto& [ab, n] : pairs)
    if (n > best[ab.first].first) best[ab.first] = {n, ab.second};
  std::size_t same = 0;
  for (std::size_t i = 0; i < a.size(); ++i) same += best[a[i]].second == b[i];
  return a.empty() ? 0.0 : double(same) / double(a.size());
}

}  // namespace

TEST_CASE("reebtool segment: a 5-arm star, closed and with a one-face hole", "[segmentation][cli]") {
  const std::string dir = reeb::test::scratch_dir("cli_segment");
  auto g = run_reebtool("-q generate star --resolution 70 -o '" + dir + "/star.off'");
  REQUIRE(g.exit_code == 0);
  auto r = run_reebtool("-q segment '" + dir + "/star.off' -o '" + dir + "/star.json' --seg '" + dir +
                        "/star.seg' --ply '" + dir + "/star.ply'");
  REQUIRE(r.exit_code == 0);
  auto j = nlohmann::json::parse(reeb::test::read_text(dir + "/star.json"));
  const int faces = j["faces"];
  CHECK(j["capped_loops"] == 0);
  // The core and one segment per arm.
  const int level = j["default_level"];
  CHECK(j["levels"][level]["segments"] == 6);
  const auto closed = reeb::segmentation::read_seg(dir + "/star.seg");
  REQUIRE(closed.size() == std::size_t(faces));
  CHECK(reeb::test::read_text(dir + "/star.ply").find("element face " + std::to_string(faces) + "\n") != std::string::npos);

  // Open: capped for the analysis, every output on the file's faces.
  const std::size_t hole = 5000;
  reeb::test::write_text(dir + "/open.off", without_face(reeb::test::read_text(dir + "/star.off"), hole));
  auto o = run_reebtool("segment '" + dir + "/open.off' -o '" + dir + "/open.json' --seg '" + dir + "/open.seg' --ply '" +
                        dir + "/open.ply'");
  REQUIRE(o.exit_code == 0);
  CHECK(o.err.find("1 boundary loops capped") != std::string::npos);
  auto jo = nlohmann::json::parse(reeb::test::read_text(dir + "/open.json"));
  CHECK(jo["faces"] == faces - 1);
  CHECK(jo["capped_loops"] == 1);
  for (const auto& l : jo["levels"]) CHECK(l["face_labels"].size() == std::size_t(faces - 1));
  CHECK(jo["piece_labels"].size() == std::size_t(faces - 1));
  const auto open = reeb::segmentation::read_seg(dir + "/open.seg");
  REQUIRE(open.size() == std::size_t(faces - 1));
  CHECK(reeb::test::read_text(dir + "/open.ply").find("element face " + std::to_string(faces - 1) + "\n") != std::string::npos);
  // A hole of one triangle does not change the segmentation.
  CHECK(jo["levels"][int(jo["default_level"])]["segments"] == 6);
  std::vector<int> closed_rest(closed);
  closed_rest.erase(closed_rest.begin() + static_cast<std::ptrdiff_t>(hole));
  CHECK(agreement(closed_rest, open) > 0.99);

  auto bad = run_reebtool("segment '" + dir + "/missing.off'");
  CHECK(bad.exit_code == 1);
  CHECK(bad.err.find("missing.off") != std::string::npos);
}
