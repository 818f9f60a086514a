// Issue 4 item 3, small versions: feature vertices against the ground-truth
// tips of generated shapes (the full table is benchmarks/bench_features_eval).
#include <catch2/catch.hpp>

#if __has_include("reeb/shapes/shapes.h")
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
