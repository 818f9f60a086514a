#include <catch2/catch.hpp>

#include <vector>

#include "reeb/mesh/errors.h"
#include "reeb/skeleton/filter.h"

using namespace reeb;
using namespace reeb::skeleton;

TEST_CASE("resample_arc: density per unit, clamped to the sample count, power of two", "[skeleton]") {
  std::vector<double> pos, val;
  for (int i = 0; i < 100; ++i) pos.push_back(0.5 + 0.01 * i), val.push_back(i % 2);
  // round(0.99 * 64) = 63 -> 64 samples.
  UniformSignal s = resample_arc(pos, val, 64);
  CHECK(s.values.size() == 64);
  CHECK(s.start == Approx(0.5));
  CHECK(s.length() == Approx(0.99));
  // round(0.99 * 512) = 507, clamped to the 100 samples, rounded up to 128 (as the skeleton has always done).
  CHECK(resample_arc(pos, val, 512).values.size() == 128);
  // Two samples stay two; one position gives one sample.
  CHECK(resample_arc({0.0, 1.0}, {1.0, 3.0}, 512).values.size() == 2);
  CHECK(resample_arc({0.2}, {5.0}, 512).values.size() == 1);
  CHECK(resample_arc({}, {}, 512).values.empty());
  CHECK_THROWS_AS(resample_arc(pos, val, 0.0), InvalidInputError);
  CHECK_THROWS_AS(resample_arc({0.0, 1.0}, {1.0}, 8.0), InvalidInputError);
}
