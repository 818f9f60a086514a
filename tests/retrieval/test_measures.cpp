// D2 baseline, the Hungarian algorithm, NDCG and the classified-collection measures.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

#include "reeb/mesh/errors.h"
#include "reeb/retrieval/d2.h"
#include "reeb/retrieval/evaluation.h"
#include "reeb/retrieval/hungarian.h"
#include "test_support.h"

using namespace reeb;
using namespace reeb::retrieval;

TEST_CASE("D2 of a sphere follows the chord-length density d/2", "[retrieval][d2]") {
  Mesh sphere = test::icosphere(4);
  D2Params params;
  auto h = compute_d2(sphere, params);
  REQUIRE(h.size() == 64);
  CHECK(std::accumulate(h.begin(), h.end(), 0.0) == Approx(1.0));
  // Range is 3 * mean = 3 * 4/3 = 4 for the unit sphere; mass of [a, b] is (b^2 - a^2) / 4 for b <= 2.
  double l1 = 0;
  for (int b = 0; b < 64; ++b) {
    double lo = 4.0 * b / 64, hi = 4.0 * (b + 1) / 64;
    double expected = hi <= 2 ? (hi * hi - lo * lo) / 4 : 0.0;
    l1 += std::abs(h[static_cast<std::size_t>(b)] - expected);
  }
  CHECK(l1 < 0.06);
}

TEST_CASE("D2 is seeded, scale invariant and separates shapes", "[retrieval][d2]") {
  Mesh a = test::icosphere(3), big = test::icosphere(3, 7.5, Vec3(3, 1, 2));
  Mesh torus = test::torus(2, 0.5, 48, 24);
  auto ha = compute_d2(a), hb = compute_d2(big), ht = compute_d2(torus);
  CHECK(ha == compute_d2(a));  // same seed, same histogram
  D2Params other;
  other.seed = 99;
  CHECK(ha != compute_d2(a, other));
  double same = d2_distance(ha, hb), diff = d2_distance(ha, ht);
  CHECK(same < 0.08);
  CHECK(diff > 3 * same);
  CHECK(d2_distance(ha, ha) == 0);
  CHECK_THROWS_AS(d2_distance(ha, std::vector<double>(3)), InvalidInputError);
  CHECK_THROWS_AS(compute_d2(Mesh()), InvalidInputError);
  D2Params bad;
  bad.bins = 0;
  CHECK_THROWS_AS(compute_d2(a, bad), InvalidInputError);
}

namespace {
// The sampler of compute_d2 with a plain binary search over all faces (the
// reference for its bucketed face lookup): same generator, same draws.
std::vector<double> reference_d2(const Mesh& mesh, const D2Params& params) {
  std::vector<Vec3> tri;
  std::vector<double> cumulative;
  double total = 0;
  for (auto f : mesh.faces()) {
    Vec3 p[3];
    int k = 0;
    for (auto v : mesh.fv_range(f)) p[k++] = mesh.point(v);
    double a = 0.5 * ((p[1] - p[0]) % (p[2] - p[0])).norm();
    if (a <= 0) continue;
    total += a;
    tri.insert(tri.end(), p, p + 3);
    cumulative.push_back(total);
  }
  std::uint64_t state = params.seed;
  auto next = [&] {
    std::uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  };
  auto uniform = [&] { return static_cast<double>(next() >> 11) * (1.0 / 9007199254740992.0); };
  auto sample = [&] {
    double r = uniform() * total;
    auto i = static_cast<std::size_t>(std::upper_bound(cumulative.begin(), cumulative.end(), r) - cumulative.begin());
    i = std::min(i, cumulative.size() - 1);
    double s = std::sqrt(uniform()), t = uniform();
    return tri[3 * i] * (1 - s) + tri[3 * i + 1] * (s * (1 - t)) + tri[3 * i + 2] * (s * t);
  };
  std::vector<double> dist(static_cast<std::size_t>(params.pairs));
  double sum = 0;
  for (auto& d : dist) {
    Vec3 a = sample();
    Vec3 b = sample();
    d = (a - b).norm();
    sum += d;
  }
  double mean = sum / static_cast<double>(dist.size());
  std::vector<double> hist(static_cast<std::size_t>(params.bins), 0.0);
  const double scale = params.bins / (params.range_over_mean * mean);
  for (double d : dist)
    hist[static_cast<std::size_t>(std::min(params.bins - 1, static_cast<int>(d * scale)))] += 1.0 / static_cast<double>(dist.size());
  return hist;
}
}  // namespace

TEST_CASE("D2's bucketed face lookup draws the same faces as a binary search", "[retrieval][d2]") {
  // Faces of very different areas: a torus (thin inner side) and a graded grid.
  Mesh torus = test::torus(2, 0.5, 48, 24);
  Mesh grid = test::grid(30, 30);
  for (auto v : grid.vertices()) {
    auto p = grid.point(v);
    grid.set_point(v, Vec3(p[0] * p[0] * p[0], p[1] * std::abs(p[1]), 0));
  }
  for (Mesh* m : {&torus, &grid}) {
    D2Params params;
    params.pairs = 1 << 14;
    for (std::uint64_t seed : {1u, 7u, 123u}) {
      params.seed = seed;
      auto got = compute_d2(*m, params), want = reference_d2(*m, params);
      REQUIRE(got.size() == want.size());
      double l1 = 0;
      for (std::size_t i = 0; i < got.size(); ++i) l1 += std::abs(got[i] - want[i]);
      CHECK(l1 < 1e-12);
    }
  }
}

namespace {
double brute_force_best(const std::vector<double>& s, int rows, int cols, bool maximize) {
  // Enumerate injective maps from the smaller side.
  bool t = rows > cols;
  int n = t ? cols : rows, m = t ? rows : cols;
  std::vector<int> perm(static_cast<std::size_t>(m));
  std::iota(perm.begin(), perm.end(), 0);
  double best = maximize ? -1e300 : 1e300;
  do {
    double sum = 0;
    for (int i = 0; i < n; ++i) {
      int r = t ? perm[static_cast<std::size_t>(i)] : i, c = t ? i : perm[static_cast<std::size_t>(i)];
      sum += s[static_cast<std::size_t>(r * cols + c)];
    }
    best = maximize ? std::max(best, sum) : std::min(best, sum);
  } while (std::next_permutation(perm.begin(), perm.end()));
  return best;
}
}  // namespace

TEST_CASE("Hungarian assignment is optimal", "[retrieval][hungarian]") {
  // A known 3 x 3 minimisation: optimum 5 (0->1, 1->0, 2->2).
  std::vector<double> c = {4, 1, 3, 2, 0, 5, 3, 2, 2};
  auto a = solve_assignment(c, 3, 3, false);
  CHECK(a.total == Approx(5));
  CHECK(a.row_to_col == std::vector<int>{1, 0, 2});

  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0, 1);
  for (int trial = 0; trial < 60; ++trial) {
    int rows = 1 + trial % 6, cols = 1 + (trial / 6) % 6;
    std::vector<double> s(static_cast<std::size_t>(rows * cols));
    for (auto& x : s) x = std::round(u(rng) * 20) / 4;  // ties on purpose
    for (bool maximize : {true, false}) {
      auto r = solve_assignment(s, rows, cols, maximize);
      CHECK(r.total == Approx(brute_force_best(s, rows, cols, maximize)));
      // A valid matching of size min(rows, cols).
      std::vector<int> used(static_cast<std::size_t>(cols), 0);
      int matched = 0;
      double sum = 0;
      for (int i = 0; i < rows; ++i) {
        int j = r.row_to_col[static_cast<std::size_t>(i)];
        if (j < 0) continue;
        ++matched;
        CHECK(used[static_cast<std::size_t>(j)]++ == 0);
        sum += s[static_cast<std::size_t>(i * cols + j)];
      }
      CHECK(matched == std::min(rows, cols));
      CHECK(sum == Approx(r.total));
    }
  }
  CHECK(solve_assignment({}, 0, 4).row_to_col.empty());
  CHECK_THROWS_AS(solve_assignment({1, 2}, 2, 2), InvalidInputError);
  CHECK_THROWS_AS(solve_assignment({1, NAN}, 1, 2), InvalidInputError);
}

TEST_CASE("Hungarian on a 200 x 200 matrix is fast and beats greedy", "[retrieval][hungarian]") {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0, 1);
  const int n = 200;
  std::vector<double> s(static_cast<std::size_t>(n * n));
  for (auto& x : s) x = u(rng);
  auto r = solve_assignment(s, n, n);
  // Greedy row-by-row lower bound.
  std::vector<char> used(n, 0);
  double greedy = 0;
  for (int i = 0; i < n; ++i) {
    int best = -1;
    for (int j = 0; j < n; ++j)
      if (!used[static_cast<std::size_t>(j)] && (best < 0 || s[static_cast<std::size_t>(i * n + j)] > s[static_cast<std::size_t>(i * n + best)])) best = j;
    used[static_cast<std::size_t>(best)] = 1;
    greedy += s[static_cast<std::size_t>(i * n + best)];
  }
  CHECK(r.total >= greedy);
  CHECK(r.total > 0.98 * n);  // random uniform scores: the optimum is close to n
}

TEST_CASE("NDCG with graded relevance on tiny rankings", "[retrieval][eval]") {
  // Ideal order: NDCG is 1 everywhere.
  for (double x : ndcg({2, 2, 1, 0, 0})) CHECK(x == Approx(1.0));
  // Worst order of one relevant item among three: DCG = [0, 0, 1/log2 3], IDCG = [1, 1, 1].
  auto v = ndcg({0, 0, 1});
  CHECK(v[0] == 0);
  CHECK(v[1] == 0);
  CHECK(v[2] == Approx(1 / std::log2(3.0)));
  // Hand computed: grades {1, 2, 0}: DCG = [1, 1 + 2 = 3, 3]; IDCG from {2, 1, 0} = [2, 3, 3].
  v = ndcg({1, 2, 0});
  CHECK(v[0] == Approx(0.5));
  CHECK(v[1] == Approx(1.0));
  CHECK(v[2] == Approx(1.0));
  for (double x : ndcg({0, 0})) CHECK(x == 0);
  CHECK_THROWS_AS(ndcg({-1}), InvalidInputError);

  auto m = mean_curve({{1, 0.5}, {0, 0.5}});
  CHECK(m == std::vector<double>{0.5, 0.5});
  CHECK(ndcg_gain({0.6, 0.6}, {0.5, 0.5}) == Approx(0.2));
  CHECK_THROWS_AS(ndcg_gain({1}, {0}), InvalidInputError);
  CHECK_THROWS_AS(ndcg_gain({1, 2}, {1}), InvalidInputError);
}

TEST_CASE("classified measures on tiny known rankings", "[retrieval][eval]") {
  // Classes: A = {0, 1, 2}, B = {3, 4}, C = {5} (no other member: not counted).
  std::vector<int> labels = {0, 0, 0, 1, 1, 2};
  std::vector<std::vector<int>> rankings = {
      {1, 2, 3, 4, 5},  // perfect: NN 1, FT 1, ST 1, DCG 1
      {3, 0, 4, 2, 5},  // NN 0, FT 1/2 (top 2: 3, 0), ST 2/2 (top 4 has 0, 2)
      {3, 4, 5, 0, 1},  // NN 0, FT 0, ST 1/2 (top 4: 3, 4, 5, 0)
      {4, 0, 1, 2, 5},  // NN 1, FT 1, ST 1
      {0, 1, 2, 5, 3},  // NN 0, FT 0, ST 0 (top 2: 0, 1)
      {0, 1, 2, 3, 4},
  };
  auto m = classified_measures(rankings, labels);
  CHECK(m.queries == 5);
  CHECK(m.nearest_neighbor == Approx(2.0 / 5));
  CHECK(m.first_tier == Approx((1 + 0.5 + 0 + 1 + 0) / 5));
  CHECK(m.second_tier == Approx((1 + 1 + 0.5 + 1 + 0) / 5));
  // DCG: ideal for |C|-1 = 2 is 1 + 1/log2(2) = 2; for 1 relevant it is 1.
  double q0 = (1 + 1 / std::log2(2.0)) / 2;
  double q1 = (1 / std::log2(2.0) + 1 / std::log2(4.0)) / 2;
  double q2 = (1 / std::log2(4.0) + 1 / std::log2(5.0)) / 2;
  double q3 = 1;
  double q4 = 1 / std::log2(5.0);
  CHECK(m.dcg == Approx((q0 + q1 + q2 + q3 + q4) / 5));
  CHECK_THROWS_AS(classified_measures({{0}}, {0}), InvalidInputError);
  CHECK_THROWS_AS(classified_measures({{1, 1}, {0}}, {0, 0}), InvalidInputError);
  CHECK_THROWS_AS(classified_measures({{1}}, {0, 0}), InvalidInputError);
}
