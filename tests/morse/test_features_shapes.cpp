// Issue 4 item 3, small versions: feature vertices against the ground-truth
// tips of generated shapes (the full table is benchmarks/bench_features_eval).
#include <algorithm>
#include <vector>

#include <catch2/catch.hpp>

#if __has_include("reeb/shapes/shapes.h")
#include "reeb/geodesics/geodesics.h"
#include "reeb/morse/morse.h"
#include "reeb/shapes/shapes.h"

using namespace reeb;

namespace {

// Number of features, and whether each lies within 5 % of the bbox diagonal of a true tip.
void check_features(const shapes::ShapeParams& sp) {
  shapes::Shape s = shapes::generate_shape(sp);
  Vec3 lo(1e300, 1e300, 1e300), hi(-1e300, -1e300, -1e300);
  for (auto v : s.mesh.vertices()) {
    lo.minimize(s.mesh.point(v));
    hi.maximize(s.mesh.point(v));
  }
  const double diag = (hi - lo).norm();
  const morse::MorseResult r = morse::compute_morse_function(s.mesh);
  const std::size_t expected = s.truth.tips.empty() ? 2 : s.truth.tips.size();
  INFO("kind " << static_cast<int>(sp.kind) << " arms " << sp.arms << " pose " << *sp.random_pose);
  CHECK(r.features.size() == expected);
  if (sp.kind == shapes::Kind::sphere || sp.kind == shapes::Kind::ellipsoid) return;  // count only
  for (auto f : r.features) {
    double best = 1e300;
    for (const auto& t : s.truth.tips) best = std::min(best, (s.mesh.point(f) - t).norm());
    CHECK(best <= 0.05 * diag);
  }
}

shapes::ShapeParams params(shapes::Kind kind, int arms, std::uint64_t pose, int resolution = 0) {
  shapes::ShapeParams sp;
  sp.kind = kind;
  sp.arms = arms;
  sp.random_pose = pose;
  sp.noise = 0.005;
  sp.seed = 100 + pose;
  sp.resolution = resolution;
  return sp;
}

}  // namespace

TEST_CASE("features: a coarse noisy 4-arm star (resolution 68) has 4 features at its tips", "[morse][shapes]") {
  check_features(params(shapes::Kind::star, 4, 1, 68));
}

// Number of maxima of f that are not features.
int non_feature_maxima(const morse::MorseResult& r) {
  std::vector<char> feature(r.f.size(), 0);
  for (auto f : r.features) feature[f.idx()] = 1;
  int n = 0;
  for (std::size_t v = 0; v < r.f.size(); ++v)
    n += r.critical.type[v] == morse::CriticalType::maximum && !feature[v];
  return n;
}

TEST_CASE("features: pits of the fast-marching distance are filled, so the maxima of f are the features",
          "[morse][shapes]") {
  // A coarse noisy humanoid (20k vertices) where the distance to the features
  // has a local minimum next to a tip that is no feature: left alone it is a
  // sixth maximum of f (an extra Reeb leaf and skeleton extremity).
  shapes::ShapeParams sp;
  sp.kind = shapes::Kind::humanoid;
  sp.resolution = 91;
  sp.random_pose = 4;
  sp.seed = 4;
  sp.noise = 0.005;
  shapes::Shape s = shapes::generate_shape(sp);
  morse::MorseParams raw;
  raw.fill_pits = false;
  const morse::MorseResult r0 = morse::compute_morse_function(s.mesh, raw);
  const morse::MorseResult r = morse::compute_morse_function(s.mesh);
  // The case must exercise the rule (if the generator changes, pick another pose).
  REQUIRE(r0.features.size() == 5);
  REQUIRE(non_feature_maxima(r0) >= 1);
  CHECK(r0.components[0].filled_vertices == 0);
  // Same features; f has exactly them as maxima, one minimum.
  CHECK(r.features == r0.features);
  CHECK(non_feature_maxima(r) == 0);
  CHECK(r.critical.maxima == 5);
  CHECK(r.critical.minima == 1);
  CHECK(r.critical.minima - r.critical.saddles + r.critical.maxima == 2);
  // Only the filled vertices change f_I, and only upwards in distance (down in f_I), by little.
  const int filled = r.components[0].filled_vertices;
  CHECK(filled >= 1);
  int changed = 0;
  for (std::size_t v = 0; v < r.f_initial.size(); ++v)
    if (r.f_initial[v] != r0.f_initial[v]) {
      ++changed;
      CHECK(r.f_initial[v] < r0.f_initial[v]);
      CHECK(r0.f_initial[v] - r.f_initial[v] < 0.05);
    }
  CHECK(changed == filled);
}

TEST_CASE("features: the flood order is repaired where it leaves a maximum far from every feature",
          "[morse][shapes]") {
  // bench_features_eval's sphere, pose 3: the flood of f_I alone gives a
  // third maximum of f 0.38 diagonals from both features, at f_I 0.03 (a
  // vertex whose only upper neighbour in f_I was reached first); no pit there.
  shapes::ShapeParams sp = params(shapes::Kind::sphere, 5, 4);
  sp.seed = 103;
  shapes::Shape s = shapes::generate_shape(sp);
  morse::MorseParams raw;
  raw.fill_pits = false;
  const morse::MorseResult r0 = morse::compute_morse_function(s.mesh, raw);
  const morse::MorseResult r = morse::compute_morse_function(s.mesh);
  REQUIRE(r0.features.size() == 2);
  int far_maxima = 0;  // non-feature maxima of the unrepaired f with f_I < 0.9 (not next to a tip)
  std::vector<char> feature(r0.f.size(), 0);
  for (auto f : r0.features) feature[f.idx()] = 1;
  for (std::size_t v = 0; v < r0.f.size(); ++v)
    far_maxima += r0.critical.type[v] == morse::CriticalType::maximum && !feature[v] && r0.f_initial[v] < 0.9;
  REQUIRE(far_maxima >= 1);
  CHECK(r.features == r0.features);
  CHECK(r.components[0].filled_vertices == 0);
  CHECK(non_feature_maxima(r) == 0);
  CHECK(r.critical.maxima == 2);
  CHECK(r.critical.minima == 1);
  CHECK(r.critical.minima - r.critical.saddles + r.critical.maxima == 2);
  // f is still a permutation rank / #V and the reported minimum is its minimum.
  std::vector<int> sorted = r.order;
  std::sort(sorted.begin(), sorted.end());
  for (std::size_t i = 0; i < sorted.size(); ++i) REQUIRE(sorted[i] == static_cast<int>(i));
  CHECK(r.order[r.components[0].minimum] == 0);
}

TEST_CASE("features: the extrema counts of f1 and f2 are those of full persistence sweeps", "[morse][shapes]") {
  // compute_morse_function skips the minima sweep of f1 / f2 when the field
  // has a single local minimum; the counts must stay those of both sweeps.
  // Star pose 1 has one minimum in both fields; star pose 2 and humanoid
  // pose 3 have two minima of f2 (noisy meshes; found by a scan).
  const struct {
    shapes::Kind kind;
    int resolution;
    std::uint64_t pose;
  } cases[] = {{shapes::Kind::star, 68, 1}, {shapes::Kind::star, 68, 2}, {shapes::Kind::humanoid, 91, 3}};
  int several = 0, single = 0;
  for (const auto& k : cases) {
    shapes::Shape s = shapes::generate_shape(params(k.kind, 4, k.pose, k.resolution));
    const morse::MorseParams mp;
    const morse::MorseResult r = morse::compute_morse_function(s.mesh, mp);
    geodesics::GeodesicSolver solver(s.mesh);
    const auto d = geodesics::approximate_diameters(s.mesh, solver, 1);
    REQUIRE(d.components.size() == r.components.size());
    for (std::size_t c = 0; c < d.components.size(); ++c) {
      const double diam = d.components[c].length;
      const std::vector<double>* fields[2] = {&d.f1, &d.f2};
      int all[2] = {0, 0}, kept[2] = {0, 0};
      for (int i = 0; i < 2; ++i) {
        int minima = 0;
        for (const auto& e : morse::extrema_persistence(solver, *fields[i], d.components[c].vertices)) {
          ++all[i];
          kept[i] += e.persistence > mp.persistence * diam;
          minima += !e.maximum;
        }
        ++(minima > 1 ? several : single);
      }
      INFO("kind " << static_cast<int>(k.kind) << " pose " << k.pose);
      const auto& cm = r.components[c];
      CHECK(cm.f1_extrema == all[0]);
      CHECK(cm.f1_kept == kept[0]);
      CHECK(cm.f2_extrema == all[1]);
      CHECK(cm.f2_kept == kept[1]);
    }
  }
  CHECK(several >= 1);  // both paths were taken
  CHECK(single >= 1);
}

TEST_CASE("features: the cases of bench_skeleton_eval have one maximum of f per tip", "[morse][shapes][slow]") {
  for (auto kind : {shapes::Kind::hand, shapes::Kind::humanoid, shapes::Kind::quadruped})
    for (std::uint64_t pose = 1; pose <= 10; ++pose) {
      shapes::ShapeParams sp;
      sp.kind = kind;
      sp.random_pose = pose;
      sp.seed = pose;
      sp.noise = 0.005;
      shapes::Shape s = shapes::generate_shape(sp);
      const morse::MorseResult r = morse::compute_morse_function(s.mesh);
      INFO("kind " << static_cast<int>(kind) << " pose " << pose);
      CHECK(r.features.size() == s.truth.tips.size());
      CHECK(static_cast<std::size_t>(r.critical.maxima) == s.truth.tips.size());
    }
}

TEST_CASE("features: stars, hands, humanoids, quadrupeds in random noisy poses", "[morse][shapes][slow]") {
  for (std::uint64_t pose = 1; pose <= 2; ++pose) {
    for (int k : {2, 3, 5, 8, 12}) check_features(params(shapes::Kind::star, k, pose));
    check_features(params(shapes::Kind::hand, 5, pose));
    check_features(params(shapes::Kind::humanoid, 5, pose));
    check_features(params(shapes::Kind::quadruped, 5, pose));
    check_features(params(shapes::Kind::sphere, 5, pose));
    check_features(params(shapes::Kind::ellipsoid, 5, pose));
  }
}
#endif
