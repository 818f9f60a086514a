#include "reeb/retrieval/d2.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "reeb/mesh/errors.h"

namespace reeb::retrieval {

namespace {

// splitmix64: a small, portable generator (same sequence on every platform).
struct SplitMix {
  std::uint64_t state;
  std::uint64_t next() {
    std::uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  double uniform() { return static_cast<double>(next() >> 11) * (1.0 / 9007199254740992.0); }
};

}  // namespace

std::vector<double> compute_d2(const Mesh& mesh, const D2Params& params) {
  if (params.bins < 1 || params.pairs < 1 || !(params.range_over_mean > 0))
    throw InvalidInputError("compute_d2: bins and pairs must be >= 1 and range_over_mean > 0");
  // Flat triangle list with cumulative areas.
  std::vector<Vec3> tri;
  std::vector<double> cumulative;
  tri.reserve(mesh.n_faces() * 3);
  cumulative.reserve(mesh.n_faces());
  double total = 0;
  for (auto f : mesh.faces()) {
    if (mesh.status(f).deleted()) continue;
    Vec3 p[3];
    int k = 0;
    for (auto v : mesh.fv_range(f)) {
      if (k < 3) p[k] = mesh.point(v);
      ++k;
    }
    if (k != 3) continue;
    double a = 0.5 * ((p[1] - p[0]) % (p[2] - p[0])).norm();
    if (!std::isfinite(a)) throw InvalidInputError("compute_d2: mesh has non-finite coordinates");
    if (a <= 0) continue;
    total += a;
    tri.insert(tri.end(), p, p + 3);
    cumulative.push_back(total);
  }
  if (cumulative.empty() || !(total > 0)) throw InvalidInputError("compute_d2: mesh has no face of positive area");

  // Face lookup: upper_bound over the cumulative areas, narrowed by a bucket
  // table (bucket k covers r in [k h, (k+1) h), h = total / buckets) so that a
  // sample costs O(1) expected instead of a cache-missing binary search over
  // every face; the face found is the same as with the full search.
  const std::size_t buckets = cumulative.size();
  const double h = total / static_cast<double>(buckets);
  std::vector<std::size_t> first(buckets + 1);
  for (std::size_t k = 0, i = 0; k <= buckets; ++k) {
    const double r = static_cast<double>(k) * h;
    while (i < cumulative.size() && !(r < cumulative[i])) ++i;
    first[k] = i;  // upper_bound(cumulative, k h)
  }
  auto face_of = [&](double r) {
    auto k = static_cast<std::size_t>(r / h);
    auto lo = cumulative.begin(), hi = cumulative.end();
    if (k < buckets && static_cast<double>(k) * h <= r && r < static_cast<double>(k + 1) * h) {
      lo = cumulative.begin() + static_cast<std::ptrdiff_t>(first[k]);
      hi = cumulative.begin() + static_cast<std::ptrdiff_t>(std::min(first[k + 1] + 1, cumulative.size()));
    }
    return static_cast<std::size_t>(std::upper_bound(lo, hi, r) - cumulative.begin());
  };
  SplitMix rng{params.seed};
  auto sample = [&]() {
    double r = rng.uniform() * total;
    std::size_t i = std::min(face_of(r), cumulative.size() - 1);
    double s = std::sqrt(rng.uniform()), t = rng.uniform();
    const Vec3& a = tri[3 * i];
    const Vec3& b = tri[3 * i + 1];
    const Vec3& c = tri[3 * i + 2];
    return a * (1 - s) + b * (s * (1 - t)) + c * (s * t);
  };
  std::vector<double> dist(static_cast<std::size_t>(params.pairs));
  double sum = 0;
  for (auto& d : dist) {
    d = (sample() - sample()).norm();
    sum += d;
  }
  double mean = sum / static_cast<double>(dist.size());
  std::vector<double> hist(static_cast<std::size_t>(params.bins), 0.0);
  if (!(mean > 0)) {  // every sample on one point: all mass in the first bin
    hist[0] = 1;
    return hist;
  }
  const double scale = params.bins / (params.range_over_mean * mean);
  const double w = 1.0 / static_cast<double>(dist.size());
  for (double d : dist) {
    int b = std::min(params.bins - 1, static_cast<int>(d * scale));
    hist[static_cast<std::size_t>(b)] += w;
  }
  return hist;
}

double d2_distance(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size())
    throw InvalidInputError("d2_distance: histograms of different sizes (" + std::to_string(a.size()) + " and " +
                            std::to_string(b.size()) + ")");
  double s = 0;
  for (std::size_t i = 0; i < a.size(); ++i) s += std::abs(a[i] - b[i]);
  return s;
}

}  // namespace reeb::retrieval
