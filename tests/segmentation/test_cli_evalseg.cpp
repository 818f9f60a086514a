#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include <filesystem>

#include "reeb/segmentation/evaluate.h"
#include "test_support.h"

using namespace reeb;

TEST_CASE("cli: evalseg prints the benchmark metrics as JSON", "[segmentation][cli]") {
  const std::string dir = test::scratch_dir("cli_evalseg");
  Mesh m = test::icosphere(1);
  // Written with our own writer to keep the face order.
  std::string off = "OFF\n" + std::to_string(m.n_vertices()) + " " + std::to_string(m.n_faces()) + " 0\n";
  for (auto v : m.vertices())
    off += std::to_string(m.point(v)[0]) + " " + std::to_string(m.point(v)[1]) + " " +
           std::to_string(m.point(v)[2]) + "\n";
  std::vector<int> a, b;
  for (auto f : m.faces()) {
    off += "3";
    Vec3 c(0, 0, 0);
    for (auto v : m.fv_range(f)) {
      off += " " + std::to_string(v.idx());
      c += m.point(v);
    }
    off += "\n";
    a.push_back(c[2] > 0 ? 1 : 0);
    b.push_back(c[2] > 0.5 ? 1 : 0);
  }
  test::write_text(dir + "/m.off", off);
  segmentation::write_seg(dir + "/a.seg", a);
  segmentation::write_seg(dir + "/b.seg", b);
  std::filesystem::create_directories(dir + "/truth");
  segmentation::write_seg(dir + "/truth/1.seg", a);
  segmentation::write_seg(dir + "/truth/2.seg", b);

  auto r = test::run_reebtool("evalseg " + dir + "/m.off --seg " + dir + "/a.seg --truth " + dir + "/truth --json");
  REQUIRE(r.exit_code == 0);
  auto j = nlohmann::json::parse(r.out);
  for (const char* k : {"cut_discrepancy", "hamming", "hamming_rm", "hamming_rf", "rand_index", "gce", "lce"})
    CHECK(j.contains(k));
  CHECK(j["references"] == 2);
  // Mean of a zero (a vs a) and of a vs b.
  auto ab = segmentation::evaluate_segmentation(m, a, {b});
  CHECK(j["rand_index"].get<double>() == Approx(ab.mean.rand_index / 2));
  CHECK(j["rand_index"].get<double>() > 0);

  auto bad = test::run_reebtool("evalseg " + dir + "/m.off --seg " + dir + "/missing.seg --truth " + dir + "/truth");
  CHECK(bad.exit_code == 1);
  CHECK(bad.err.find("missing.seg") != std::string::npos);
  test::write_text(dir + "/short.seg", "0\n1\n");
  auto wrong = test::run_reebtool("evalseg " + dir + "/m.off --seg " + dir + "/short.seg --truth " + dir + "/truth");
  CHECK(wrong.exit_code == 1);
  CHECK(wrong.err.find("80 faces") != std::string::npos);
}
