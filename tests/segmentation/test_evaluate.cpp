#include <catch2/catch.hpp>

#include <OpenMesh/Core/IO/MeshIO.hh>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <random>
#include <set>

#include "reeb/mesh/errors.h"
#include "reeb/segmentation/evaluate.h"
#include "test_support.h"

using namespace reeb;
using namespace reeb::segmentation;

namespace {

/// Brute-force oracle of the region metrics, straight from the definitions
/// (per face pair / per face / per segment), O(F^2).
struct Oracle {
  double rand_index, gce, lce, rm, rf;
};

Oracle oracle(const Mesh& mesh, const std::vector<int>& s1, const std::vector<int>& s2) {
  const std::size_t n = s1.size();
  std::vector<double> area(n);
  double total = 0;
  for (auto f : mesh.faces()) {
    std::vector<Vec3> p;
    for (auto v : mesh.fv_range(f)) p.push_back(mesh.point(v));
    area[f.idx()] = 0.5 * ((p[1] - p[0]) % (p[2] - p[0])).norm();
    total += area[f.idx()];
  }
  Oracle o{};
  double disagree = 0, pairs = 0;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      pairs += 1;
      if ((s1[i] == s1[j]) != (s2[i] == s2[j])) disagree += 1;
    }
  o.rand_index = pairs > 0 ? disagree / pairs : 0;
  // E(A,B,f) = |R(A,f) \ R(B,f)| / |R(A,f)|
  auto local = [&](const std::vector<int>& a, const std::vector<int>& b, std::size_t f) {
    double ra = 0, diff = 0;
    for (std::size_t g = 0; g < n; ++g)
      if (a[g] == a[f]) {
        ra += 1;
        if (b[g] != b[f]) diff += 1;
      }
    return diff / ra;
  };
  double e12 = 0, e21 = 0, emin = 0;
  for (std::size_t f = 0; f < n; ++f) {
    e12 += local(s1, s2, f);
    e21 += local(s2, s1, f);
    emin += std::min(local(s1, s2, f), local(s2, s1, f));
  }
  o.gce = std::min(e12, e21) / n;
  o.lce = emin / n;
  // D_H(A => B) = sum over segments R of B of area(R \ best-overlapping segment of A)
  auto directional = [&](const std::vector<int>& a, const std::vector<int>& b) {
    std::set<int> segs_b(b.begin(), b.end()), segs_a(a.begin(), a.end());
    double d = 0;
    for (int rb : segs_b) {
      double rb_area = 0, best = 0;
      for (std::size_t f = 0; f < n; ++f)
        if (b[f] == rb) rb_area += area[f];
      for (int ra : segs_a) {
        double inter = 0;
        for (std::size_t f = 0; f < n; ++f)
          if (b[f] == rb && a[f] == ra) inter += area[f];
        best = std::max(best, inter);
      }
      d += rb_area - best;
    }
    return d;
  };
  o.rm = directional(s1, s2) / total;
  o.rf = directional(s2, s1) / total;
  return o;
}

/// Labels faces by the side of a plane x < t through their centroid, plus a
/// second plane, so that segments are meaningful regions.
std::vector<int> slab_labels(const Mesh& mesh, const std::vector<double>& cuts, int axis = 0) {
  std::vector<int> labels(mesh.n_faces());
  for (auto f : mesh.faces()) {
    Vec3 c(0, 0, 0);
    for (auto v : mesh.fv_range(f)) c += mesh.point(v);
    c /= 3.0;
    int l = 0;
    for (double t : cuts)
      if (c[axis] > t) ++l;
    labels[f.idx()] = l;
  }
  return labels;
}

}  // namespace

TEST_CASE("evaluate: identical segmentations have zero error", "[segmentation][evaluate]") {
  Mesh m = test::icosphere(2);
  auto s = slab_labels(m, {-0.3, 0.4});
  SegmentationEvaluator ev(m);
  auto r = ev.compare(s, s);
  CHECK(r.rand_index == 0);
  CHECK(r.gce == 0);
  CHECK(r.lce == 0);
  CHECK(r.hamming == Approx(0).margin(1e-12));
  CHECK(r.hamming_rm == Approx(0).margin(1e-12));
  CHECK(r.hamming_rf == Approx(0).margin(1e-12));
  REQUIRE(r.cut_discrepancy_defined);
  CHECK(r.cut_discrepancy == 0);
  // Renaming the segments changes nothing.
  std::vector<int> renamed(s);
  for (int& l : renamed) l = 100 - 7 * l;
  auto r2 = ev.compare(s, renamed);
  CHECK(r2.rand_index == 0);
  CHECK(r2.gce == 0);
  CHECK(r2.hamming == Approx(0).margin(1e-12));
  CHECK(r2.cut_discrepancy == 0);
}

TEST_CASE("evaluate: hand-computed four-triangle case", "[segmentation][evaluate]") {
  // 3 x 2 grid of vertices over [0,2]x[0,1]: 2 unit squares, 4 triangles of area 1/2.
  Mesh m = test::grid(3, 2, 2.0, 1.0);
  REQUIRE(m.n_faces() == 4);
  // Order faces by centroid x to name them independently of the grid's face order.
  std::vector<std::pair<double, int>> order;
  for (auto f : m.faces()) {
    Vec3 c(0, 0, 0);
    for (auto v : m.fv_range(f)) c += m.point(v);
    order.push_back({c[0] + 1e-3 * c[1], f.idx()});
  }
  std::sort(order.begin(), order.end());
  std::vector<int> s1(4), s2(4);
  const int a1[4] = {0, 0, 1, 1};  // split at x = 1
  const int a2[4] = {0, 1, 1, 1};  // first triangle alone
  for (int k = 0; k < 4; ++k) {
    s1[order[k].second] = a1[k];
    s2[order[k].second] = a2[k];
  }
  auto r = SegmentationEvaluator(m).compare(s1, s2);
  // Pairs: 01 disagree, 02 agree, 03 agree, 12 disagree, 13 disagree, 23 agree -> 3/6.
  CHECK(r.rand_index == Approx(0.5));
  // Cells (0,0)=1 (0,1)=1 (1,1)=2 faces; sizes S1 {2,2}, S2 {1,3}.
  // E12 per cell 1/2, 1/2, 0 -> sum 1; E21 per cell 0, 2/3, 1/3 -> sum 4/3.
  CHECK(r.gce == Approx(0.25));
  CHECK(r.lce == Approx(0.125));
  // Equal areas: same values area-based.
  CHECK(r.gce_area == Approx(0.25));
  CHECK(r.lce_area == Approx(0.125));
  // S2 segment {0}: best overlap 1/2 of 1/2; {1,2,3}: best 1 of 3/2 -> D_H(S1=>S2) = 1/2.
  CHECK(r.hamming_rm == Approx(0.25));
  CHECK(r.hamming_rf == Approx(0.25));
  CHECK(r.hamming == Approx(0.25));
}

TEST_CASE("evaluate: two-face cases", "[segmentation][evaluate]") {
  Mesh m = test::grid(2, 2);  // unit square, 2 triangles
  REQUIRE(m.n_faces() == 2);
  SegmentationEvaluator ev(m);
  auto r = ev.compare({0, 0}, {0, 1});
  CHECK(r.rand_index == Approx(1.0));  // the only pair disagrees
  CHECK(r.hamming_rm == Approx(0.0));  // every S2 segment lies inside the single S1 segment
  CHECK(r.hamming_rf == Approx(0.5));
  CHECK(r.hamming == Approx(0.25));
  CHECK(r.gce == 0);  // S1 is one segment: trivial case
  CHECK(r.lce == 0);
  CHECK_FALSE(r.cut_discrepancy_defined);  // S1 has no cut
  auto same = ev.compare({3, 5}, {1, 0});
  CHECK(same.rand_index == 0);
  CHECK(same.hamming == Approx(0).margin(1e-12));
  REQUIRE(same.cut_discrepancy_defined);
  CHECK(same.cut_discrepancy == 0);
}

TEST_CASE("evaluate: cut discrepancy on a strip", "[segmentation][evaluate]") {
  // 5 x 2 vertices over [0,4]x[0,1]: cuts at x = 2 and x = 3 are one unit edge apart.
  Mesh m = test::grid(5, 2, 4.0, 1.0);
  SegmentationEvaluator ev(m);
  auto s1 = slab_labels(m, {2.0});
  auto s2 = slab_labels(m, {3.0});
  auto r = ev.compare(s1, s2);
  REQUIRE(r.cut_discrepancy_defined);
  // Independent average radius: area-weighted centroid distance of face centroids.
  double area = 0, dist = 0;
  Vec3 cen(0, 0, 0);
  std::vector<std::pair<double, Vec3>> fc;
  for (auto f : m.faces()) {
    std::vector<Vec3> p;
    for (auto v : m.fv_range(f)) p.push_back(m.point(v));
    double a = 0.5 * ((p[1] - p[0]) % (p[2] - p[0])).norm();
    Vec3 c = (p[0] + p[1] + p[2]) / 3.0;
    fc.push_back({a, c});
    area += a;
    cen += a * c;
  }
  cen /= area;
  for (auto& [a, c] : fc) dist += a * (c - cen).norm();
  const double radius = dist / area;
  CHECK(ev.average_radius() == Approx(radius));
  // Every cut vertex is exactly one edge (length 1) away from the other cut.
  CHECK(r.cut_discrepancy == Approx(1.0 / radius));
  CHECK(ev.compare(s2, s1).cut_discrepancy == Approx(r.cut_discrepancy));
}

TEST_CASE("evaluate: matches the brute-force definitions, symmetries and refinement",
          "[segmentation][evaluate]") {
  Mesh m = test::icosphere(1);  // 80 faces
  SegmentationEvaluator ev(m);
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> pick(0, 3);
  for (int trial = 0; trial < 5; ++trial) {
    std::vector<int> a(m.n_faces()), b(m.n_faces());
    for (auto& l : a) l = pick(rng);
    for (auto& l : b) l = pick(rng) * 10;
    const Oracle o = oracle(m, a, b);
    const auto r = ev.compare(a, b);
    CHECK(r.rand_index == Approx(o.rand_index));
    CHECK(r.gce == Approx(o.gce));
    CHECK(r.lce == Approx(o.lce));
    CHECK(r.hamming_rm == Approx(o.rm));
    CHECK(r.hamming_rf == Approx(o.rf));
    const auto t = ev.compare(b, a);
    CHECK(t.rand_index == Approx(r.rand_index));
    CHECK(t.gce == Approx(r.gce));
    CHECK(t.lce == Approx(r.lce));
    CHECK(t.hamming == Approx(r.hamming));
    CHECK(t.hamming_rm == Approx(r.hamming_rf));
    CHECK(t.hamming_rf == Approx(r.hamming_rm));
    REQUIRE(r.cut_discrepancy_defined);
    CHECK(t.cut_discrepancy == Approx(r.cut_discrepancy));
    CHECK(r.cut_discrepancy >= 0);  // random labels put every vertex on both cuts: 0
  }
  // A refinement has zero consistency error but a non-zero Rand Index error.
  auto coarse = slab_labels(m, {0.0});
  auto fine = slab_labels(m, {-0.5, 0.0, 0.5});
  auto r = ev.compare(fine, coarse);
  CHECK(r.gce == 0);
  CHECK(r.lce == 0);
  CHECK(r.rand_index > 0.1);
  CHECK(r.hamming_rf == Approx(0).margin(1e-12));  // each fine segment lies inside a coarse one
  CHECK(r.hamming_rm > 0.1);
}

TEST_CASE("evaluate: bad input throws", "[segmentation][evaluate]") {
  Mesh m = test::icosphere(0);
  SegmentationEvaluator ev(m);
  std::vector<int> ok(m.n_faces(), 0);
  CHECK_THROWS_AS(ev.compare(ok, std::vector<int>(3, 0)), InvalidInputError);
  CHECK_THROWS_AS(evaluate_segmentation(m, ok, {}), InvalidInputError);
  CHECK_THROWS_AS(SegmentationEvaluator(Mesh()), InvalidInputError);

  const std::string dir = test::scratch_dir("seg_io");
  const std::string path = dir + "/a.seg";
  write_seg(path, {0, 1, 1, 2});
  CHECK(read_seg(path) == std::vector<int>{0, 1, 1, 2});
  CHECK(read_seg(path, 4).size() == 4);
  CHECK_THROWS_AS(read_seg(path, 5), InvalidInputError);
  CHECK_THROWS_WITH(read_seg(path, 5), Catch::Contains("4 segment ids") && Catch::Contains("5 faces"));
  test::write_text(dir + "/bad.seg", "0\n1\nx2\n");
  CHECK_THROWS_WITH(read_seg(dir + "/bad.seg"), Catch::Contains("entry 3"));
  CHECK_THROWS_AS(read_seg(dir + "/missing.seg"), InvalidInputError);
  test::write_text(dir + "/empty.seg", "\n");
  CHECK_THROWS_AS(read_seg(dir + "/empty.seg"), InvalidInputError);
}

namespace {

/// Mean over the models of `ids` of the mean pairwise metrics between their
/// human segmentations (each human against every other human).
struct HumanStats {
  double rand_index = 0, gce = 0, lce = 0, hamming = 0, cut_discrepancy = 0;
  int models = 0;
};

HumanStats human_vs_human(const std::string& psb, const std::vector<int>& ids) {
  HumanStats s;
  for (int id : ids) {
    Mesh m;
    const std::string off = psb + "/off/" + std::to_string(id) + ".off";
    REQUIRE(OpenMesh::IO::read_mesh(m, off));
    std::vector<std::vector<int>> humans;
    for (auto& e : std::filesystem::directory_iterator(psb + "/seg/" + std::to_string(id)))
      if (e.path().extension() == ".seg") humans.push_back(read_seg(e.path().string(), m.n_faces()));
    REQUIRE(humans.size() >= 2);
    SegmentationEvaluator ev(m);
    double ri = 0, gce = 0, lce = 0, hd = 0, cd = 0;
    int pairs = 0, cd_pairs = 0;
    for (std::size_t i = 0; i < humans.size(); ++i)
      for (std::size_t j = 0; j < humans.size(); ++j) {
        if (i == j) continue;
        auto r = ev.compare(humans[i], humans[j]);
        ri += r.rand_index;
        gce += r.gce;
        lce += r.lce;
        hd += r.hamming;
        if (r.cut_discrepancy_defined) {
          cd += r.cut_discrepancy;
          ++cd_pairs;
        }
        ++pairs;
      }
    s.rand_index += ri / pairs;
    s.gce += gce / pairs;
    s.lce += lce / pairs;
    s.hamming += hd / pairs;
    s.cut_discrepancy += cd_pairs ? cd / cd_pairs : 0;
    ++s.models;
  }
  s.rand_index /= s.models;
  s.gce /= s.models;
  s.lce /= s.models;
  s.hamming /= s.models;
  s.cut_discrepancy /= s.models;
  return s;
}

}  // namespace

TEST_CASE("evaluate: human vs human on one PSB model", "[segmentation][evaluate][psb]") {
  REEB_REQUIRE_SHARED_DATA(data);
  auto s = human_vs_human(data + "/psb", {1});
  INFO("human 1: RI " << s.rand_index << " GCE " << s.gce << " LCE " << s.lce << " HD " << s.hamming);
  // Humans agree far better than chance but not perfectly.
  CHECK(s.rand_index > 0.01);
  CHECK(s.rand_index < 0.25);
  CHECK(s.lce <= s.gce);
}

TEST_CASE("evaluate: human vs human on the 38 PSB models", "[segmentation][evaluate][psb][slow]") {
  REEB_REQUIRE_SHARED_DATA(data);
  std::vector<int> ids;
  for (auto& e : std::filesystem::directory_iterator(data + "/psb/off"))
    ids.push_back(std::stoi(e.path().stem().string()));
  std::sort(ids.begin(), ids.end());
  REQUIRE(ids.size() == 38);
  auto s = human_vs_human(data + "/psb", ids);
  WARN("PSB human vs human over " << s.models << " models: 1-RI " << s.rand_index << ", GCE " << s.gce
                                  << ", LCE " << s.lce << ", Hamming " << s.hamming << ", CD "
                                  << s.cut_discrepancy);
  // The benchmark paper reports a human Rand Index error of about 0.103 over all
  // 380 models; 38 of them should land in the same neighbourhood.
  CHECK(s.rand_index > 0.06);
  CHECK(s.rand_index < 0.15);
}
