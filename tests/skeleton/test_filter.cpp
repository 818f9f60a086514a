#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

#include "reeb/mesh/errors.h"
#include "reeb/skeleton/filter.h"

using namespace reeb;
using namespace reeb::skeleton;

namespace {
UniformSignal sample(double length, std::size_t n, double (*fn)(double)) {
  UniformSignal s;
  s.start = 0;
  s.step = length / static_cast<double>(n - 1);
  for (std::size_t i = 0; i < n; ++i) s.values.push_back(fn(s.position(i)));
  return s;
}
}  // namespace

TEST_CASE("low-pass: keeps low cosines, removes high ones", "[skeleton][filter]") {
  // On [0, 1] with n samples, cos(2 pi k x) has k cycles per unit.
  const std::size_t n = 400;
  auto s = sample(1.0, n, [](double x) { return std::cos(2 * M_PI * 3 * x) + 0.5 * std::cos(2 * M_PI * 40 * x); });
  UniformSignal out = low_pass(s, 8.0);
  // An ideal filter rings (Gibbs) near the ends of a non-periodic grid: check
  // the interior tightly and the ends loosely.
  double inner = 0, ends = 0;
  for (std::size_t i = 0; i < n; ++i) {
    double e = std::abs(out.values[i] - std::cos(2 * M_PI * 3 * out.position(i)));
    (i >= n / 20 && i < n - n / 20 ? inner : ends) = std::max(i >= n / 20 && i < n - n / 20 ? inner : ends, e);
  }
  CHECK(inner < 0.01);
  CHECK(ends < 0.06);
  // A cut-off above 40 keeps the signal.
  UniformSignal all = low_pass(s, 60.0);
  for (std::size_t i = n / 20; i < n - n / 20; ++i) CHECK(all.values[i] == Approx(s.values[i]).margin(0.01));
}

TEST_CASE("low-pass: the cut-off is per unit of position, not per arc", "[skeleton][filter]") {
  // 3 cycles over an arc of length 0.25 is 12 cycles per unit: above f_tau = 8.
  auto s = sample(0.25, 200, [](double x) { return std::cos(2 * M_PI * 12 * x); });
  UniformSignal out = low_pass(s, 8.0);
  for (double v : out.values) CHECK(std::abs(v) < 0.1);
  UniformSignal kept = low_pass(s, 13.0);
  for (std::size_t i = 0; i < s.values.size(); ++i) CHECK(kept.values[i] == Approx(s.values[i]).margin(0.05));
}

TEST_CASE("low-pass: a cut-off of 0 leaves the mean, short signals pass through", "[skeleton][filter]") {
  auto s = sample(1.0, 64, [](double x) { return 2.0 + std::sin(7 * x); });
  double mean = 0;
  for (double v : s.values) mean += v;
  mean /= 64;
  for (double v : low_pass(s, 0.0).values) CHECK(v == Approx(mean));
  UniformSignal tiny;
  tiny.step = 0.1;
  tiny.values = {1.0, -2.0};
  CHECK(low_pass(tiny, 8).values == tiny.values);
  CHECK_THROWS_AS(low_pass(s, -1.0), InvalidInputError);
  CHECK_THROWS_AS(low_pass(s, NAN), InvalidInputError);
}

TEST_CASE("low-pass: plans are reused across lengths", "[skeleton][filter]") {
  LowPassFilter f;
  for (int rep = 0; rep < 3; ++rep)
    for (std::size_t n : {5u, 17u, 128u, 1000u}) {
      auto s = sample(1.0, n, [](double x) { return std::cos(2 * M_PI * 2 * x); });
      UniformSignal out = f.apply(s, 8.0);
      for (std::size_t i = 0; i < n; ++i) CHECK(out.values[i] == Approx(s.values[i]).margin(0.05));
    }
}

TEST_CASE("low-pass: matches the DCT definition on every length (own transform and FFTW)", "[skeleton][filter]") {
  // Reference by direct sums: D_k = 2 sum_j x_j cos(pi k (2j+1) / 2n), keep or weight D_k,
  // x'_i = (D_0 + 2 sum_(k>=1) D_k cos(pi k (2i+1) / 2n)) / 2n. Lengths up to 1024 that are
  // powers of two use the filter's own transform, the others FFTW.
  LowPassFilter f;
  for (std::size_t n : {4u, 8u, 64u, 512u, 1024u, 1000u, 2048u})
    for (bool gaussian : {false, true}) {
      UniformSignal s;
      s.step = 1.0 / static_cast<double>(n - 1);
      unsigned state = 12345u + static_cast<unsigned>(n);
      for (std::size_t i = 0; i < n; ++i) {
        state = state * 1103515245u + 12345u;
        s.values.push_back(std::sin(0.02 * static_cast<double>(i)) + (state >> 8) * (1.0 / 16777216.0) - 0.5);
      }
      const double cutoff = 8.0, kmax = 2.0 * static_cast<double>(n) * s.step * cutoff;
      std::vector<double> d(n, 0.0);
      for (std::size_t k = 0; k < n; ++k) {
        double sum = 0;
        for (std::size_t j = 0; j < n; ++j)
          sum += s.values[j] * std::cos(M_PI * static_cast<double>(k * (2 * j + 1)) / (2.0 * static_cast<double>(n)));
        double w = 1;
        if (k > 0) w = gaussian ? std::exp(-0.5 * (k / kmax) * (k / kmax)) : (k > kmax + 1e-9 ? 0.0 : 1.0);
        d[k] = 2 * sum * w;
      }
      const UniformSignal out = gaussian ? f.apply_gaussian(s, cutoff) : f.apply(s, cutoff);
      REQUIRE(out.values.size() == n);
      double worst = 0;
      for (std::size_t i = 0; i < n; ++i) {
        double sum = d[0];
        for (std::size_t k = 1; k < n; ++k)
          sum += 2 * d[k] * std::cos(M_PI * static_cast<double>(k * (2 * i + 1)) / (2.0 * static_cast<double>(n)));
        worst = std::max(worst, std::abs(out.values[i] - sum / (2.0 * static_cast<double>(n))));
      }
      INFO("n = " << n << (gaussian ? " gaussian" : " ideal"));
      CHECK(worst < 1e-12);
    }
}

TEST_CASE("negative minima: known minima of a synthetic signal", "[skeleton][filter]") {
  // Minima of cos(2 pi 2 x) - 0.2 on [0, 1]: x = 0.25 and 0.75 (value -1.2).
  auto s = sample(1.0, 401, [](double x) { return std::cos(2 * M_PI * 2 * x) - 0.2; });
  auto m = negative_minima(s, 0.1);
  REQUIRE(m.size() == 2);
  CHECK(s.position(m[0]) == Approx(0.25).margin(0.003));
  CHECK(s.position(m[1]) == Approx(0.75).margin(0.003));
  // Delta larger than their spacing keeps only one (the deeper one when they differ).
  auto d = sample(1.0, 401, [](double x) { return std::cos(2 * M_PI * 2 * x) - 0.2 + 0.1 * x; });
  auto one = negative_minima(d, 0.6);
  REQUIRE(one.size() == 1);
  CHECK(d.position(one[0]) == Approx(0.25).margin(0.01));
}

TEST_CASE("negative minima: positive minima, endpoints and flat signals are not constrictions", "[skeleton][filter]") {
  auto pos = sample(1.0, 201, [](double x) { return std::cos(2 * M_PI * 2 * x) + 1.5; });
  CHECK(negative_minima(pos, 0.1).empty());
  auto ramp = sample(1.0, 201, [](double x) { return x - 2.0; });  // minimum at the first sample only
  CHECK(negative_minima(ramp, 0.1).empty());
  auto flat = sample(1.0, 50, [](double) { return -1.0; });
  CHECK(negative_minima(flat, 0.1).empty());
  // A plateau minimum counts once, at its middle.
  UniformSignal p;
  p.step = 0.1;
  p.values = {0, -1, -2, -2, -2, -1, 0};
  auto m = negative_minima(p, 0.0);
  REQUIRE(m.size() == 1);
  CHECK(m[0] == 3);
}

TEST_CASE("filter + minima: noisy signal with two dips", "[skeleton][filter]") {
  // Two Gaussian dips at 0.3 and 0.7 plus high-frequency noise (60 cycles per unit).
  auto s = sample(1.0, 500, [](double x) {
    return 0.2 - std::exp(-std::pow((x - 0.3) / 0.05, 2)) - 0.8 * std::exp(-std::pow((x - 0.7) / 0.05, 2)) +
           0.3 * std::sin(2 * M_PI * 60 * x);
  });
  auto raw = negative_minima(s, 0.0);
  CHECK(raw.size() > 10);  // the noise alone makes many minima
  auto m = negative_minima(low_pass(s, 8.0), 0.1);
  REQUIRE(m.size() == 2);
  CHECK(s.position(m[0]) == Approx(0.3).margin(0.02));
  CHECK(s.position(m[1]) == Approx(0.7).margin(0.02));
}

TEST_CASE("resample: box means on a uniform grid, empty cells interpolated", "[skeleton][filter]") {
  std::vector<double> x = {0.0, 0.5, 0.5, 1.0, 0.9, NAN};
  std::vector<double> y = {0.0, 1.0, 3.0, 4.0, 4.0, 7.0};
  UniformSignal u = resample_uniform(x, y, 5);  // grid 0, .25, .5, .75, 1
  REQUIRE(u.values.size() == 5);
  CHECK(u.start == 0.0);
  CHECK(u.step == Approx(0.25));
  CHECK(u.values[0] == 0.0);
  CHECK(u.values[1] == Approx(1.0));  // interpolated between 0 and 2
  CHECK(u.values[2] == Approx(2.0));  // mean of 1 and 3
  CHECK(u.values[4] == Approx(4.0));
  CHECK_THROWS_AS(resample_uniform(x, {1.0}, 5), InvalidInputError);
  CHECK(resample_uniform({}, {}, 3).values.empty());
  CHECK(resample_uniform({0.3, 0.3}, {1.0, 2.0}, 8).values == std::vector<double>{1.5});
}

TEST_CASE("constriction minima: positive dips count when deep enough (min_depth)", "[skeleton][filter]") {
  // Minima of cos(2 pi 2 x) + 1.5 at 0.25 and 0.75 (value 0.5): no negative minimum, but
  // each lies 1 + cos(0.6 pi) ~ 0.69 below the highest value within +-0.1.
  auto pos = sample(1.0, 401, [](double x) { return std::cos(2 * M_PI * 2 * x) + 1.5; });
  CHECK(negative_minima(pos, 0.1).empty());
  const std::size_t i = 100;  // x = 0.25
  // Highest value within 0.1 on either side: cos(2 pi 2 0.15) + 1.5.
  CHECK(dip_depth(pos, i, 0.1) == Approx(std::cos(2 * M_PI * 2 * 0.15) + 1.5 - 0.5).margin(1e-9));
  auto m = constriction_minima(pos, pos, 0.1, 0.05, 0.1);
  REQUIRE(m.size() == 2);
  CHECK(pos.position(m[0]) == Approx(0.25).margin(0.003));
  CHECK(pos.position(m[1]) == Approx(0.75).margin(0.003));
  CHECK(constriction_minima(pos, pos, 0.1, 2.0, 0.1).empty());   // not that deep
  CHECK(constriction_minima(pos, pos, 0.1, 0.0, 0.1).empty());   // min_depth <= 0: thesis criterion only
  CHECK(constriction_minima(pos, pos, 0.6, 0.05, 0.1).size() == 1);  // Delta thins them together
  // A ramp and a bump have no dip.
  auto ramp = sample(1.0, 201, [](double x) { return x + 2.0; });
  CHECK(constriction_minima(ramp, ramp, 0.1, 1e-6, 0.1).empty());
  CHECK(dip_depth(ramp, 100, 0.1) < 0);
  // Negative minima are kept whatever their depth, as in the thesis.
  auto neg = sample(1.0, 401, [](double x) { return 0.01 * std::cos(2 * M_PI * 2 * x) - 0.2; });
  CHECK(constriction_minima(neg, neg, 0.1, 0.05, 0.1).size() == 2);
  // ... unless min_persistence asks for more depth: these dips are 0.01 (1 + cos(0.6 pi)) ~ 0.0069 deep.
  CHECK(constriction_minima(neg, neg, 0.1, 0.0, 0.1, 0.005).size() == 2);
  CHECK(constriction_minima(neg, neg, 0.1, 0.0, 0.1, 0.01).empty());
}

TEST_CASE("gaussian low-pass: no ringing next to a deep dip", "[skeleton][filter]") {
  // A narrow deep dip: the ideal filter rings (extra local minima beside it), the Gaussian does not.
  auto s = sample(1.0, 512, [](double x) { return 0.5 - 1.5 * std::exp(-std::pow((x - 0.4) / 0.02, 2)); });
  LowPassFilter f;
  auto count_minima = [](const UniformSignal& u) {
    int n = 0;
    for (std::size_t i = 1; i + 1 < u.values.size(); ++i)
      n += u.values[i] < u.values[i - 1] - 1e-9 && u.values[i] < u.values[i + 1] - 1e-9;  // above round-off
    return n;
  };
  auto ideal = f.apply(s, 8.0), gauss = f.apply_gaussian(s, 8.0);
  CHECK(count_minima(ideal) > 1);
  CHECK(count_minima(gauss) == 1);
  // The mean is kept, and the dip stays in place.
  double mi = 0, mg = 0;
  for (std::size_t i = 0; i < s.values.size(); ++i) mi += s.values[i], mg += gauss.values[i];
  CHECK(mg == Approx(mi).epsilon(1e-9));
  CHECK(std::min_element(gauss.values.begin(), gauss.values.end()) - gauss.values.begin() == Approx(0.4 * 511).margin(1.5));
  // With min_depth the ringing of the ideal filter makes no extra constriction.
  CHECK(constriction_minima(ideal, gauss, 0.1, 0.05, 0.1).size() == 1);
}

TEST_CASE("shortest contours: prominent perimeter minima, relative to the perimeter, Delta apart", "[skeleton][filter]") {
  // Perimeter 1 + 0.1 cos(2 pi 2 x): minima at x = 0.25 and 0.75 (0.9), prominence 0.2 = 22 % of 0.9.
  auto s = sample(1.0, 401, [](double x) { return 1.0 + 0.1 * std::cos(2 * M_PI * 2 * x); });
  auto m = shortest_contour_minima(s, 0.1, 0.05);
  REQUIRE(m.size() == 2);
  CHECK(s.position(m[0]) == Approx(0.25).margin(0.003));
  CHECK(s.position(m[1]) == Approx(0.75).margin(0.003));
  CHECK(prominence(s.values, m[0]) == Approx(0.2).margin(1e-3));
  // Too shallow for 30 %: none; Delta wider than their spacing: the shorter one only.
  CHECK(shortest_contour_minima(s, 0.1, 0.3).empty());
  auto d = sample(1.0, 401, [](double x) { return 1.0 + 0.1 * std::cos(2 * M_PI * 2 * x) + 0.02 * x; });
  auto one = shortest_contour_minima(d, 0.6, 0.05);
  REQUIRE(one.size() == 1);
  CHECK(d.position(one[0]) == Approx(0.25).margin(0.01));
  // A monotone perimeter (a cone) has no interior minimum.
  auto cone = sample(1.0, 201, [](double x) { return 0.1 + x; });
  CHECK(shortest_contour_minima(cone, 0.1, 0.0).empty());
}
