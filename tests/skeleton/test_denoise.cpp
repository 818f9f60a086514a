#include <catch2/catch.hpp>

#include <cstdint>

#include "reeb/mesh/curvature.h"
#include "reeb/mesh/errors.h"
#include "reeb/skeleton/denoise.h"
#include "test_support.h"

using namespace reeb;

namespace {

/// Moves every vertex by a deterministic pseudo-random offset in [-amp, amp]^3.
void add_noise(Mesh& m, double amp) {
  std::uint64_t s = 12345;
  auto next = [&] {
    s = s * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(s >> 11) / static_cast<double>(1ULL << 53) * 2 - 1;
  };
  for (auto v : m.vertices()) {
    Vec3 p = m.point(v);
    p[0] += amp * next(), p[1] += amp * next(), p[2] += amp * next();
    m.set_point(v, p);
  }
}

struct Stats {
  double mean = 0;
  double negative = 0;  // fraction of vertices with a negative index
};

Stats stats(const std::vector<double>& ci) {
  Stats s;
  for (double x : ci) s.mean += x, s.negative += x < 0 ? 1 : 0;
  s.mean /= static_cast<double>(ci.size());
  s.negative /= static_cast<double>(ci.size());
  return s;
}

}  // namespace

TEST_CASE("denoised_curvature_index: 0 passes is the raw curvature index", "[skeleton][denoise]") {
  Mesh m = reeb::test::icosphere(3);
  add_noise(m, 0.02);
  auto raw = curvature(m).index;
  auto zero = skeleton::denoised_curvature_index(m, 0);
  REQUIRE(zero.size() == raw.size());
  for (std::size_t i = 0; i < raw.size(); ++i) CHECK(zero[i] == raw[i]);
  CHECK_THROWS_AS(skeleton::denoised_curvature_index(m, -1), InvalidInputError);
}

TEST_CASE("denoised_curvature_index: a noisy sphere becomes more convex and the mesh is untouched", "[skeleton][denoise]") {
  Mesh m = reeb::test::icosphere(4);
  // Noise of about half the mean edge length (the issue's +-0.5 % of the diagonal is 0.7 edges on the
  // generated characters): the one-ring index of the sphere (+1 everywhere when clean) is noise-dominated.
  double edge = 0;
  for (auto e : m.edges()) edge += m.calc_edge_length(e);
  edge /= static_cast<double>(m.n_edges());
  add_noise(m, 0.5 * edge);
  std::vector<Vec3> before;
  for (auto v : m.vertices()) before.push_back(m.point(v));
  Stats raw = stats(curvature(m).index);
  Stats den = stats(skeleton::denoised_curvature_index(m, 10));
  Stats more = stats(skeleton::denoised_curvature_index(m, 40));
  INFO("raw mean " << raw.mean << " negative " << raw.negative << "; 10 passes mean " << den.mean << " negative "
                   << den.negative << "; 40 passes mean " << more.mean << " negative " << more.negative);
  CHECK(raw.negative > 0.3);  // the premise: the noise flips the sign of many vertices (clean sphere: index +1)
  CHECK(den.mean > raw.mean + 0.25);
  CHECK(den.negative < 0.5 * raw.negative);
  CHECK(more.mean > den.mean);  // a longer low-pass gets closer to the clean sphere
  CHECK(more.negative < den.negative);
  for (auto v : m.vertices()) CHECK(m.point(v) == before[v.idx()]);
}
