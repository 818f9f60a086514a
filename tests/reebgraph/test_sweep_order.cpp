// The sweep order (increasing f, ties by vertex index) on both of its paths:
// the sort of small inputs and the radix sort of large ones.
#include <catch2/catch.hpp>

#include <algorithm>
#include <numeric>
#include <random>
#include <vector>

#include "../../modules/reebgraph/src/sweep_util.h"

namespace {

std::vector<int> reference_order(const std::vector<double>& f) {
  std::vector<int> order(f.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return f[a] < f[b]; });
  return order;
}

}  // namespace

TEST_CASE("reebgraph: sweep order on both sides of the radix threshold", "[reebgraph]") {
  using reeb::reebgraph::detail::kSweepRadixMin;
  using reeb::reebgraph::detail::sweep_order;
  std::mt19937 rng(7);
  for (int n : {1, 2, 1000, kSweepRadixMin - 1, kSweepRadixMin, 3 * kSweepRadixMin}) {
    // Few distinct values (many ties), both signs, -0 and +0, wide exponents.
    std::vector<double> f(n);
    std::uniform_int_distribution<int> pick(0, 9);
    const double values[10] = {-1e300, -2.5, -1e-300, -0.0, 0.0, 1e-300, 0.125, 0.5, 3.0, 1e300};
    for (auto& x : f) x = values[pick(rng)];
    std::vector<int> order;
    sweep_order(f, order);
    CHECK(order == reference_order(f));
    // Distinct values in random index order.
    std::vector<int> perm(n);
    std::iota(perm.begin(), perm.end(), 0);
    std::shuffle(perm.begin(), perm.end(), rng);
    for (int i = 0; i < n; ++i) f[i] = static_cast<double>(perm[i]) / n;
    sweep_order(f, order);
    CHECK(order == reference_order(f));
  }
}
