// bench_features_eval: feature vertices against ground-truth tips (issue 4,
// item 3). For every shape family, 10 random poses with +-0.5 % noise (of the
// bounding-box diagonal): the fraction of cases whose feature count equals
// the number of true tips, and the fraction whose features all lie within 5 %
// of the diagonal of a true tip (with the right count). Swept over the
// persistence threshold tau and the witness fraction.
//   bench_features_eval [--quick] [--shapes-only] [--defaults] [--dijkstra]
//                       [--poses FIRST-LAST] [--only FAMILY] [--setting TAU,MATCH] [--verbose] [--no-fill]
// --no-fill: MorseParams::fill_pits = false (f_I straight from the search, no flood repair: the code before them).
// --poses restricts the shapes module's poses (0-based, e.g. 0-4 to tune, 5-9 to
// check); --only keeps the families whose name contains FAMILY; --verbose
// prints, for every failing case, the missed tips and the extra features with
// the nearest persistent extrema of f1 and f2 (distance / diameter, persistence / diameter).
// Families: spheres and ellipsoids (2 features expected), "bump stars" built
// here (icosphere with k radial protrusions, tips known), and, when the shapes
// module exists, its stars k = 2..12, hands, humanoids and quadrupeds, and the
// hands, humanoids and quadrupeds of bench_skeleton_eval ("skel ..." families:
// noise seed = pose seed, where the "shapes ..." families use seed 100 + pose).

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "reeb/morse/morse.h"
#include "reeb/shapes/primitives.h"
#if __has_include("reeb/shapes/shapes.h")
#include "reeb/shapes/shapes.h"
#define REEB_HAVE_SHAPES 1
#endif

using namespace reeb;

namespace {

struct Case {
  std::string family;
  Mesh mesh;
  std::vector<Vec3> tips;
  int pose = -1;  // shapes module pose (0-based), -1 for the families built here
  std::vector<int> face_part;           // shapes module: part id per face (for --verbose)
  std::vector<std::string> part_names;  // shapes module: part names
};

// Name of the generated part a vertex lies on (its first face's part), "" if unknown.
std::string part_of(const Case& c, const Mesh& m, VertexHandle v) {
  for (auto f : m.vf_range(v))
    if (f.idx() < static_cast<int>(c.face_part.size())) {
      const int part = c.face_part[f.idx()];
      if (part >= 0 && part < static_cast<int>(c.part_names.size())) return c.part_names[part];
    }
  return "";
}

// Why a case failed: tips without a feature within 5 % of the diagonal, and
// features without a tip, with the nearest persistent extrema of f1 and f2.
void explain(const Case& c, const morse::MorseResult& r, double diag) {
  Mesh m = c.mesh;
  geodesics::GeodesicSolver solver(m);
  const geodesics::DiameterResult dr = geodesics::approximate_diameters(m, solver);
  const double D = r.diameter;
  std::vector<morse::Extremum> ext[2];
  for (int i = 0; i < 2; ++i)
    ext[i] = morse::extrema_persistence(solver, i == 0 ? dr.f1 : dr.f2, dr.components[0].vertices);
  auto nearest_extrema = [&](const Vec3& p) {
    std::string out;
    for (int i = 0; i < 2; ++i) {
      // The three extrema (maxima or minima) nearest to p, Euclidean.
      std::vector<std::pair<double, double>> best;
      for (const auto& e : ext[i]) {
        const double d = (m.point(VertexHandle(e.vertex)) - p).norm() / D;
        best.push_back({d, e.persistence / D});
      }
      std::sort(best.begin(), best.end());
      char buf[200];
      std::snprintf(buf, sizeof buf, " f%d:", i + 1);
      out += buf;
      for (std::size_t k = 0; k < best.size() && k < 2; ++k) {
        std::snprintf(buf, sizeof buf, " (%.3f, %.3f)", best[k].first, best[k].second);
        out += buf;
      }
      for (const auto& b : best)  // nearest extremum above tau = 0.05
        if (b.second > 0.05) {
          std::snprintf(buf, sizeof buf, " persistent (%.3f, %.3f)", b.first, b.second);
          out += buf;
          break;
        }
    }
    return out;
  };
  std::printf("  FAIL %s pose %d: %zu features for %zu tips\n", c.family.c_str(), c.pose, r.features.size(),
              c.tips.size());
  for (std::size_t t = 0; t < c.tips.size(); ++t) {
    double best = 1e300;
    for (auto f : r.features) best = std::min(best, (m.point(f) - c.tips[t]).norm());
    if (best > 0.05 * diag)
      std::printf("    missed tip %zu (nearest feature %.3f diag); extrema near it (dist/D, pers/D):%s\n", t,
                  best / diag, nearest_extrema(c.tips[t]).c_str());
  }
  std::vector<int> claimed(c.tips.size(), -1);
  for (auto f : r.features) {
    double best = 1e300;
    std::size_t tip = 0;
    for (std::size_t t = 0; t < c.tips.size(); ++t)
      if ((m.point(f) - c.tips[t]).norm() < best) {
        best = (m.point(f) - c.tips[t]).norm();
        tip = t;
      }
    if (best <= 0.05 * diag && claimed[tip] >= 0)
      std::printf("    second feature %d at tip %zu (%.3f diag from it, %.3f D from feature %d); extrema near it:%s\n",
                  f.idx(), tip, best / diag, (m.point(f) - m.point(VertexHandle(claimed[tip]))).norm() / D,
                  claimed[tip], nearest_extrema(m.point(f)).c_str());
    if (best <= 0.05 * diag) claimed[tip] = f.idx();
    if (best > 0.05 * diag)
      std::printf("    extra feature %d on part '%s' (nearest tip %.3f diag); extrema near it:%s\n", f.idx(),
                  part_of(c, m, f).c_str(), best / diag, nearest_extrema(m.point(f)).c_str());
  }
}

// Why f has other maxima than the features: each non-feature maximum of f with
// its f_I, the feature nearest to it and that distance (diagonals), its part.
void explain_maxima(const Case& c, const morse::MorseResult& r, double diag) {
  const Mesh& m = c.mesh;
  std::printf("  FAIL %s pose %d: f has %d maxima for %zu features\n", c.family.c_str(), c.pose, r.critical.maxima,
              r.features.size());
  std::vector<char> feature(m.n_vertices(), 0);
  for (auto f : r.features) feature[f.idx()] = 1;
  for (auto v : m.vertices()) {
    if (r.critical.type[v.idx()] != morse::CriticalType::maximum || feature[v.idx()]) continue;
    double best = 1e300;
    int nearest = -1;
    for (auto f : r.features)
      if ((m.point(f) - m.point(v)).norm() < best) best = (m.point(f) - m.point(v)).norm(), nearest = f.idx();
    std::printf("    maximum %d (no feature) on part '%s': f_I %.4f, nearest feature %d at %.4f diag\n", v.idx(),
                part_of(c, m, v).c_str(), r.f_initial[v.idx()], nearest, best / diag);
  }
}

double diagonal(const Mesh& m) {
  Vec3 lo(1e300, 1e300, 1e300), hi(-1e300, -1e300, -1e300);
  for (auto v : m.vertices()) {
    lo.minimize(m.point(v));
    hi.maximize(m.point(v));
  }
  return (hi - lo).norm();
}

void add_noise(Mesh& m, double fraction, std::mt19937_64& rng) {
  const double a = fraction * diagonal(m);
  std::uniform_real_distribution<double> u(-a, a);
  for (auto v : m.vertices()) m.set_point(v, m.point(v) + Vec3(u(rng), u(rng), u(rng)));
}

// Unit sphere pushed out along k random, well-separated directions: a bump
// of length L in [2, 3] and angular radius ~ 20 degrees. Tips = bump apexes.
Case bump_star(int k, std::mt19937_64& rng) {
  Case c;
  c.family = "bump star k=" + std::to_string(k);
  c.mesh = shapes::icosphere(5);
  std::normal_distribution<double> g(0, 1);
  std::uniform_real_distribution<double> u(2.0, 3.0);
  std::vector<Vec3> dirs;
  std::vector<double> len;
  const double min_angle = k <= 6 ? 0.9 : 0.6;  // radians
  while (static_cast<int>(dirs.size()) < k) {
    Vec3 d(g(rng), g(rng), g(rng));
    d.normalize();
    bool ok = true;
    for (auto& e : dirs) ok = ok && std::acos(std::clamp(d | e, -1.0, 1.0)) > min_angle;
    if (!ok) continue;
    dirs.push_back(d);
    len.push_back(u(rng));
  }
  for (auto v : c.mesh.vertices()) {
    const Vec3 p = c.mesh.point(v);
    double s = 1;
    for (int i = 0; i < k; ++i) s += len[i] * std::pow(std::max(0.0, p | dirs[i]), 40);
    c.mesh.set_point(v, p * s);
  }
  for (int i = 0; i < k; ++i) c.tips.push_back(dirs[i] * (1 + len[i]));
  return c;
}

// Sphere or ellipsoid: the 2 ends of the longest axis are the "tips" (2 features expected).
Case ellipsoid(double a, double b, double cc, std::mt19937_64& rng) {
  Case c;
  c.family = a == b && b == cc ? "sphere" : "ellipsoid";
  c.mesh = shapes::icosphere(5);
  std::uniform_real_distribution<double> u(-0.05, 0.05);  // a slightly different shape each pose
  const double sa = a * (1 + u(rng)), sb = b * (1 + u(rng)), sc = cc * (1 + u(rng));
  for (auto v : c.mesh.vertices()) {
    const Vec3 p = c.mesh.point(v);
    c.mesh.set_point(v, Vec3(sa * p[0], sb * p[1], sc * p[2]));
  }
  c.tips = {};  // count-only family: any 2 antipodal points are right on a sphere
  return c;
}

struct Score {
  int cases = 0, count_ok = 0, position_ok = 0, maxima_ok = 0;
};

}  // namespace

int main(int argc, char** argv) {
  bool quick = false;
  geodesics::Method method = geodesics::Method::fast_marching;
  bool shapes_only = false, verbose = false, fill_pits = true;
  int first_pose = 0, last_pose = -1;
  std::string only;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--verbose")) verbose = true;
    if (!std::strcmp(argv[i], "--poses") && i + 1 < argc) std::sscanf(argv[i + 1], "%d-%d", &first_pose, &last_pose);
    if (!std::strcmp(argv[i], "--only") && i + 1 < argc) only = argv[i + 1];
    if (!std::strcmp(argv[i], "--shapes-only")) shapes_only = true;
    if (!std::strcmp(argv[i], "--quick")) quick = true;
    if (!std::strcmp(argv[i], "--dijkstra")) method = geodesics::Method::dijkstra;
    if (!std::strcmp(argv[i], "--no-fill")) fill_pits = false;
  }
  const int poses = quick ? 3 : 10;
  if (last_pose < 0) last_pose = poses - 1;
  std::mt19937_64 rng(2026);
  std::vector<Case> cases;
  for (int p = 0; p < poses && !shapes_only; ++p) {
    cases.push_back(ellipsoid(1, 1, 1, rng));
    cases.push_back(ellipsoid(2, 1, 0.7, rng));
    for (int k = 2; k <= 12; ++k) cases.push_back(bump_star(k, rng));
  }
#ifdef REEB_HAVE_SHAPES
  {
    using shapes::Kind;
    std::vector<std::pair<Kind, int>> kinds;
    kinds.push_back({Kind::sphere, 5});
    kinds.push_back({Kind::ellipsoid, 5});
    for (int k = 2; k <= 12; ++k) kinds.push_back({Kind::star, k});
    kinds.push_back({Kind::hand, 5});
    kinds.push_back({Kind::humanoid, 5});
    kinds.push_back({Kind::quadruped, 5});
    const char* names[] = {"sphere", "ellipsoid", "torus", "genus", "star", "hand", "humanoid", "quadruped"};
    // Generates the shape of `sp` as case `family`, pose `p`, unless --only excludes it.
    auto add_case = [&](const shapes::ShapeParams& sp, std::string family, int p) {
      if (!only.empty() && family.find(only) == std::string::npos) return;
      Case c;
      c.family = std::move(family);
      c.pose = p;
      shapes::Shape s = shapes::generate_shape(sp);
      c.mesh = std::move(s.mesh);
      c.tips = s.truth.tips;
      c.face_part = s.truth.face_part;
      c.part_names = s.truth.part_names;
      cases.push_back(std::move(c));
    };
    for (auto [kind, arms] : kinds)
      for (int p = first_pose; p <= last_pose; ++p) {
        shapes::ShapeParams sp;
        sp.kind = kind;
        sp.arms = arms;
        sp.random_pose = static_cast<std::uint64_t>(p + 1);
        sp.noise = 0.005;
        sp.seed = static_cast<std::uint64_t>(100 + p);
        add_case(sp,
                 std::string("shapes ") + names[static_cast<int>(kind)] +
                     (kind == Kind::star ? " k=" + std::to_string(arms) : ""),
                 p);
      }
    // The cases of bench_skeleton_eval (issue 6 item 3): same generator calls
    // (random_pose = seed = pose number 1..10, default resolution, noise
    // 0.005, arms unused by these kinds), so that the feature counts seen by the
    // skeleton pipeline are evaluated here too. Family "skel <kind>".
    for (Kind kind : {Kind::hand, Kind::humanoid, Kind::quadruped})
      for (int p = first_pose; p <= last_pose; ++p) {
        shapes::ShapeParams sp;
        sp.kind = kind;
        sp.random_pose = static_cast<std::uint64_t>(p + 1);
        sp.noise = 0.005;
        sp.seed = static_cast<std::uint64_t>(p + 1);
        add_case(sp, std::string("skel ") + names[static_cast<int>(kind)], p);
      }
  }
#else
  std::printf("note: the shapes module (reeb/shapes/shapes.h) is absent: only the families built here are evaluated\n");
#endif
  // Noise on every case except the shapes module's (it adds its own).
  for (auto& c : cases)
    if (c.family.rfind("shapes", 0) != 0 && c.family.rfind("skel", 0) != 0) add_noise(c.mesh, 0.005, rng);

  struct Setting {
    double tau, witness, match;  // match = match_epsilon (0 = epsilon, the thesis)
  };
  std::vector<Setting> settings = {{0, 1, 0}, {0.05, 1, 0}, {0.02, 1, 0.08}, {0.05, 1, 0.08}, {0.1, 1, 0.08}};
  if (quick) settings = {{0, 1, 0}, {0.05, 1, 0}, {0.05, 1, 0.08}};
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--defaults")) settings = {{0.05, 1, 0}, {0.05, 1, 0.08}};
    if (!std::strcmp(argv[i], "--setting") && i + 1 < argc) {  // one setting: TAU,MATCH
      Setting one{0.05, 1, 0};
      std::sscanf(argv[i + 1], "%lf,%lf", &one.tau, &one.match);
      settings = {one};
    }
  }
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  std::printf("method %s, %d poses per family, noise +-0.5%% of the bbox diagonal\n",
              method == geodesics::Method::dijkstra ? "dijkstra" : "fast marching", poses);
  std::printf("cell = exact-count %% / count-and-positions-within-5%% %% / maxima-of-f %% (mean #features, mean #maxima of f)\n");
  std::printf("maxima-of-f = cases whose f has exactly the expected number of maxima (what the Reeb graph and the skeleton see)\n");
  std::printf("%-26s", "family");
  for (auto s : settings) std::printf("  t=%.2f w=%.2f m=%.2f          ", s.tau, s.witness, s.match > 0 ? s.match : 0.05);
  std::printf("\n");
  std::map<std::string, std::vector<Score>> table;
  std::map<std::string, std::vector<double>> mean_features, mean_maxima;
  std::vector<std::string> order;
  std::vector<Score> total(settings.size());
  for (auto& c : cases) {
    if (!table.count(c.family)) {
      order.push_back(c.family);
      table[c.family].resize(settings.size());
      mean_features[c.family].assign(settings.size(), 0.0);
      mean_maxima[c.family].assign(settings.size(), 0.0);
    }
    const double diag = diagonal(c.mesh);
    const std::size_t expected = c.tips.empty() ? 2 : c.tips.size();
    for (std::size_t s = 0; s < settings.size(); ++s) {
      morse::MorseParams p;
      p.method = method;
      p.persistence = settings[s].tau;
      p.witness = settings[s].witness;
      p.match_epsilon = settings[s].match;
      p.fill_pits = fill_pits;
      const morse::MorseResult r = morse::compute_morse_function(c.mesh, p);
      Score& sc = table[c.family][s];
      ++sc.cases;
      ++total[s].cases;
      mean_features[c.family][s] += static_cast<double>(r.features.size());
      mean_maxima[c.family][s] += r.critical.maxima;
      const bool maxima_ok = static_cast<std::size_t>(r.critical.maxima) == expected;
      const bool count_ok = r.features.size() == expected;
      bool pos_ok = count_ok;
      if (count_ok && !c.tips.empty())
        for (auto f : r.features) {
          double best = 1e300;
          for (auto& t : c.tips) best = std::min(best, (c.mesh.point(f) - t).norm());
          pos_ok = pos_ok && best <= 0.05 * diag;
        }
      if (verbose && !pos_ok && !c.tips.empty()) explain(c, r, diag);
      if (verbose && !count_ok && c.tips.empty())
        std::printf("  FAIL %s: %zu features\n", c.family.c_str(), r.features.size());
      if (verbose && !maxima_ok) explain_maxima(c, r, diag);
      sc.count_ok += count_ok;
      sc.position_ok += pos_ok;
      sc.maxima_ok += maxima_ok;
      total[s].count_ok += count_ok;
      total[s].position_ok += pos_ok;
      total[s].maxima_ok += maxima_ok;
    }
  }
  for (auto& fam : order) {
    std::printf("%-26s", fam.c_str());
    for (std::size_t s = 0; s < settings.size(); ++s) {
      const Score& sc = table[fam][s];
      std::printf("  %4.0f / %4.0f / %4.0f (%4.1f, %4.1f)", 100.0 * sc.count_ok / sc.cases,
                  100.0 * sc.position_ok / sc.cases, 100.0 * sc.maxima_ok / sc.cases, mean_features[fam][s] / sc.cases,
                  mean_maxima[fam][s] / sc.cases);
    }
    std::printf("\n");
  }
  std::printf("%-26s", "ALL");
  for (std::size_t s = 0; s < settings.size(); ++s)
    std::printf("  %4.1f / %4.1f / %4.1f           ", 100.0 * total[s].count_ok / total[s].cases,
                100.0 * total[s].position_ok / total[s].cases, 100.0 * total[s].maxima_ok / total[s].cases);
  std::printf("\n");
  return 0;
}
