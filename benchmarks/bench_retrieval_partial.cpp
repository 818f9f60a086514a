// Partial-matching benchmark on generated shapes (issue 10, item 2), with the
// diagnostics used to find why Reeb pattern unfolding lost to D2:
//  - collection: humanoids, hands, quadrupeds, stars, tori in random poses
//    (--per-kind N each, reeb::shapes at half its default resolution);
//  - queries in new random poses: hand, quadruped, humanoid and the centaur
//    (a humanoid torso on a quadruped body, thesis Fig. 7.16), --queries Q each;
//  - grades: highly relevant = same kind; marginally = shares a part
//    (hand <-> humanoid, humanoid <-> quadruped; centaur -> humanoid and quadruped);
//  - per query kind: mean NDCG for Reeb pattern unfolding, its variants and D2,
//    and what the top 10 results are made of;
//  - per kind: chart / pattern counts (the spread of the dual graphs).
// Signatures are cached in --cache FILE (tagged with the signature format and
// --area; delete it after changing the signature code within one format).
// Usage: bench_retrieval_partial [--per-kind N] [--queries Q] [--jobs J] [--cache FILE] [--json FILE]
//                                [--area exact|piece_bins|face_bins] [--profile]
// --profile: time the signature stages on one shape per kind and exit.
#include <time.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "reeb/morse/morse.h"
#include "reeb/reebgraph/reeb_graph.h"
#include "reeb/retrieval/d2.h"
#include "reeb/retrieval/evaluation.h"
#include "reeb/retrieval/hungarian.h"
#include "reeb/retrieval/query.h"
#include "reeb/retrieval/signature.h"
#include "reeb/shapes/shapes.h"
#include "retrieval_collection.h"

using namespace reeb;
using namespace reeb::retrieval;
using shapes::Kind;
using json = nlohmann::json;
using Clock = std::chrono::steady_clock;

namespace {

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

using bench::RetrievalItem;
using bench::make_items;
using bench::partial_grade;

// Variant rankings used for the diagnosis.
using Scorer = std::function<double(const ShapeSignature&, const ShapeSignature&)>;

// Bag of charts: Hungarian on chart similarity (same type) over all charts, no structure.
double bag_score(const ShapeSignature& q, const ShapeSignature& t, double alpha) {
  const int r = static_cast<int>(q.charts.size()), c = static_cast<int>(t.charts.size());
  if (r == 0 || c == 0) return 0;
  std::vector<double> s(static_cast<std::size_t>(r) * static_cast<std::size_t>(c));
  for (int i = 0; i < r; ++i)
    for (int j = 0; j < c; ++j) {
      const auto &a = q.charts[static_cast<std::size_t>(i)], &b = t.charts[static_cast<std::size_t>(j)];
      s[static_cast<std::size_t>(i * c + j)] =
          a.type == b.type ? std::pow(std::max(0.0, 1 - stretch_distance(a.stretch, b.stretch)), alpha) : 0.0;
    }
  auto asg = solve_assignment(s, r, c, true);
  double sum = 0;
  for (int i = 0; i < r; ++i) {
    int j = asg.row_to_col[static_cast<std::size_t>(i)];
    if (j >= 0) sum += s[static_cast<std::size_t>(i * c + j)];
  }
  return sum / r;
}


// CPU seconds of the calling thread (the machine is shared: wall time varies with the load).
double thread_cpu() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// Where the signature time goes: one shape per kind, stage by stage, in CPU
// seconds of this thread (the Morse stages as reported by MorseTimings).
void profile(const std::vector<Kind>& kinds, const SignatureParams& sp) {
  std::printf("%-10s %7s %8s %8s %8s %8s %8s %8s %8s %8s\n", "kind", "verts", "generate", "m.diam", "m.extr",
              "m.init", "m.flood", "m.total", "reeb", "sig+d2");
  for (Kind k : kinds) {
    shapes::ShapeParams p;
    p.kind = k;
    p.random_pose = 4242;
    p.resolution = std::max(shapes::min_resolution(p), shapes::default_resolution(p.kind) / 2);
    double t0 = thread_cpu();
    auto shape = shapes::generate_shape(p);
    double gen = thread_cpu() - t0;
    t0 = thread_cpu();
    auto mr = morse::compute_morse_function(shape.mesh);
    double morse_s = thread_cpu() - t0;
    t0 = thread_cpu();
    reebgraph::ReebParams rp;
    rp.charts = true;
    auto graph = reebgraph::compute_reeb_graph(shape.mesh, rp);
    double reeb_s = thread_cpu() - t0;
    t0 = thread_cpu();
    auto sig = signature_from_graph(shape.mesh, graph, sp);
    sig.d2 = compute_d2(shape.mesh);
    double sig_s = thread_cpu() - t0;
    const auto& t = mr.timings;
    std::printf("%-10s %7zu %8.3f %8.3f %8.3f %8.3f %8.3f %8.3f %8.3f %8.3f\n", shapes::kind_name(k).c_str(),
                shape.mesh.n_vertices(), gen, t.diameter, t.extrema + t.intersection, t.initial, t.flood, morse_s, reeb_s,
                sig_s);
  }
}

}  // namespace

int main(int argc, char** argv) {
  int per_kind = 40, queries_per_kind = 4, jobs = 2;
  std::string cache, json_out;
  bool profile_only = false;
  std::string dump;  // kind whose charts are printed (diagnosis)
  SignatureParams sig_params;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw std::runtime_error(a + " needs a value");
      return argv[++i];
    };
    if (a == "--per-kind") per_kind = std::stoi(value());
    else if (a == "--queries") queries_per_kind = std::stoi(value());
    else if (a == "--jobs") jobs = std::stoi(value());
    else if (a == "--cache") cache = value();
    else if (a == "--json") json_out = value();
    else if (a == "--profile") profile_only = true;
    else if (a == "--dump") dump = value();
    else if (a == "--area") {
      const std::string v = value();
      if (v == "exact") sig_params.area = ChartArea::exact;
      else if (v == "piece_bins") sig_params.area = ChartArea::piece_bins;
      else if (v == "face_bins") sig_params.area = ChartArea::face_bins;
      else throw std::runtime_error("--area: exact, piece_bins or face_bins");
    }
    else {
      std::fprintf(stderr, "usage: %s [--per-kind N] [--queries Q] [--jobs J] [--cache FILE] [--json FILE] [--area exact|piece_bins|face_bins] [--profile]\n", argv[0]);
      return 2;
    }
  }
  const std::vector<Kind> kinds = {Kind::humanoid, Kind::hand, Kind::quadruped, Kind::star, Kind::torus};
  const std::vector<Kind> query_kinds = {Kind::hand, Kind::quadruped, Kind::humanoid, Kind::centaur};
  if (profile_only) {
    auto k = kinds;
    k.push_back(Kind::centaur);
    profile(k, sig_params);
    return 0;
  }
  auto coll = make_items(kinds, per_kind, 1000);
  auto qs = make_items(query_kinds, queries_per_kind, 900000);
  if (!cache.empty()) {
    bench::load_cache(cache, sig_params, coll);
    bench::load_cache(cache, sig_params, qs);
  }
  std::size_t cached = 0;
  for (auto& it : coll) cached += it.ok;
  auto t0 = Clock::now();
  bench::compute_items(coll, jobs, sig_params);
  double coll_seconds = seconds_since(t0);
  bench::compute_items(qs, jobs, sig_params);
  if (!cache.empty()) bench::save_cache(cache, sig_params, {&coll, &qs});
  json report;
  std::size_t computed = 0;
  double sig_seconds = 0;
  for (auto& it : coll)
    if (it.seconds > 0) {
      ++computed;
      sig_seconds += it.seconds;
    }
  if (computed > 0) {
    std::printf("collection: %zu signatures computed in %.1f s on %d threads (%.2f shapes/s; %.2f s per shape on one)\n",
                computed, coll_seconds, jobs, computed / coll_seconds, sig_seconds / computed);
    report["shapes_per_second"] = computed / coll_seconds;
  }
  if (!dump.empty()) {  // the charts of the first two shapes of one kind
    int shown = 0;
    for (auto& it : coll) {
      if (!it.ok || shapes::kind_name(it.kind) != dump || shown++ >= 2) continue;
      double total = 0;
      for (auto& c : it.sig.charts) total += c.area;
      std::printf("%s seed %llu: %zu charts\n", dump.c_str(), static_cast<unsigned long long>(it.seed), it.sig.charts.size());
      for (std::size_t i = 0; i < it.sig.charts.size(); ++i) {
        auto& c = it.sig.charts[i];
        std::printf("  %2zu %s %2d->%2d area %.3f faces %5d  l:", i, c.type == reebgraph::ChartType::disk ? "D" : "A", c.from,
                    c.to, c.area / total, c.faces);
        for (float x : c.stretch) std::printf(" %.2f", x);
        std::printf("\n");
      }
    }
    return 0;
  }
  std::vector<ShapeSignature> sigs;
  std::vector<Kind> sig_kind;
  for (auto& it : coll)
    if (it.ok) {
      sigs.push_back(it.sig);
      sig_kind.push_back(it.kind);
    }
  std::printf("collection: %zu of %zu shapes (%zu from the cache)\n", sigs.size(), coll.size(), cached);

  // Dual graph statistics per kind.
  std::vector<Kind> all = kinds;
  all.push_back(Kind::centaur);
  json stats;
  for (Kind k : all) {
    std::map<int, int> charts_hist;
    std::map<std::string, int> pattern_hist;
    int n = 0;
    auto add = [&](const ShapeSignature& s) {
      ++n;
      charts_hist[static_cast<int>(s.charts.size())]++;
      std::vector<std::string> ps;
      for (auto& p : s.patterns) ps.push_back("(" + std::to_string(p.n_disk) + "," + std::to_string(p.n_annulus) + ")");
      std::sort(ps.begin(), ps.end());
      std::string key;
      for (auto& p : ps) key += p;
      pattern_hist[key]++;
    };
    for (auto& it : coll)
      if (it.ok && it.kind == k) add(it.sig);
    for (auto& it : qs)
      if (it.ok && it.kind == k) add(it.sig);
    std::string line;
    for (auto& [c, m] : charts_hist) line += " " + std::to_string(c) + "x" + std::to_string(m);
    std::printf("%-10s %3d shapes, charts:%s\n", shapes::kind_name(k).c_str(), n, line.c_str());
    std::vector<std::pair<int, std::string>> top;
    for (auto& [p, m] : pattern_hist) top.push_back({m, p});
    std::sort(top.rbegin(), top.rend());
    for (std::size_t i = 0; i < std::min<std::size_t>(3, top.size()); ++i)
      std::printf("           patterns %s: %d\n", top[i].second.empty() ? "(none)" : top[i].second.c_str(), top[i].first);
    stats[shapes::kind_name(k)] = {{"shapes", n}, {"charts", charts_hist}};
  }
  report["dual_graphs"] = stats;

  // Methods.
  SimilarityParams base;
  std::vector<std::pair<std::string, Scorer>> methods = {
      {"reeb", [&](const ShapeSignature& q, const ShapeSignature& t) { return score_pair(q, t, Method::reeb, base).score; }},
      {"reeb_norestart", [&](const ShapeSignature& q, const ShapeSignature& t) {
         SimilarityParams p = base;
         p.restart = false;
         return partial_similarity(q, t, p).score;
       }},
      {"d2", [&](const ShapeSignature& q, const ShapeSignature& t) { return score_pair(q, t, Method::d2, base).score; }},
      {"bag", [&](const ShapeSignature& q, const ShapeSignature& t) { return bag_score(q, t, base.alpha); }},
      {"reeb_S1", [&](const ShapeSignature& q, const ShapeSignature& t) {
         // S_1 of thesis Fig. 7.20: size of the common sub-graph (geometry ignored in the score)
         auto s = partial_similarity(q, t, base);
         return static_cast<double>(s.matches.size()) / static_cast<double>(std::max<std::size_t>(1, q.charts.size()));
       }},
  };
  // Why a query kind ranks a target kind where it does: matched fraction of the
  // query charts, mean chart similarity (1 - L_N1) of the matches, score.
  std::printf("\nreeb explained (query kind -> target kind: matched fraction, mean 1 - L_N1, mean score):\n");
  for (Kind qk : query_kinds)
    for (Kind tk : kinds) {
      double frac = 0, simsum = 0, score = 0;
      int n = 0, m = 0;
      for (auto& q : qs)
        if (q.ok && q.kind == qk)
          for (std::size_t i = 0; i < sigs.size(); ++i)
            if (sig_kind[i] == tk) {
              auto r = partial_similarity(q.sig, sigs[i], base);
              frac += static_cast<double>(r.matches.size()) / static_cast<double>(q.sig.charts.size());
              for (auto& c : r.matches) simsum += c.similarity;
              m += static_cast<int>(r.matches.size());
              score += r.score;
              ++n;
            }
      if (n > 0)
        std::printf("  %-10s -> %-10s %.2f  %.3f  %.3f\n", shapes::kind_name(qk).c_str(), shapes::kind_name(tk).c_str(),
                    frac / n, m > 0 ? simsum / m : 0.0, score / n);
    }
  std::map<std::string, std::map<std::string, std::vector<std::vector<double>>>> curves;  // method -> qkind -> curves
  std::map<std::string, std::map<std::string, std::map<std::string, int>>> top10;       // method -> qkind -> kind -> n
  std::vector<double> times;
  for (auto& q : qs) {
    if (!q.ok) continue;
    std::string qk = shapes::kind_name(q.kind);
    for (auto& [name, scorer] : methods) {
      const auto r = bench::graded_ranking(
          sigs.size(), [&, &scorer = scorer](std::size_t i) { return scorer(q.sig, sigs[i]); },
          [&](std::size_t i) { return partial_grade(q.kind, sig_kind[i]); });
      if (name == "reeb") times.push_back(r.seconds);
      curves[name][qk].push_back(r.ndcg);
      curves[name]["all"].push_back(r.ndcg);
      for (std::size_t k = 0; k < std::min<std::size_t>(10, r.order.size()); ++k)
        top10[name][qk][shapes::kind_name(sig_kind[r.order[k]])]++;
    }
  }
  auto mean = [](const std::vector<double>& v) {
    double s = 0;
    for (double x : v) s += x;
    return v.empty() ? 0.0 : s / static_cast<double>(v.size());
  };
  std::printf("\nmean NDCG over all ranks (and @10) per query kind:\n%-10s", "");
  for (auto& [name, s] : methods) std::printf(" %16s", name.substr(0, 16).c_str());
  std::printf("\n");
  for (std::string qk : {"hand", "quadruped", "humanoid", "centaur", "all"}) {
    std::printf("%-10s", qk.c_str());
    for (auto& [name, s] : methods) {
      auto c = mean_curve(curves[name][qk]);
      if (c.empty()) continue;
      std::printf("    %.3f (%.3f)", mean(c), c[std::min<std::size_t>(9, c.size() - 1)]);
      report["ndcg"][name][qk] = {{"mean", mean(c)}, {"at10", c[std::min<std::size_t>(9, c.size() - 1)]}};
    }
    std::printf("\n");
  }
  for (auto& [name, s] : methods) {
    if (name == "d2") continue;
    auto a = mean_curve(curves[name]["all"]), b = mean_curve(curves["d2"]["all"]);
    std::printf("gain of %s over D2 (eq. 7.21): %+.1f%%", name.c_str(), 100 * ndcg_gain(a, b));
    report["gain_over_d2"][name] = ndcg_gain(a, b);
    for (std::string qk : {"hand", "quadruped", "humanoid", "centaur"}) {
      auto x = mean_curve(curves[name][qk]), y = mean_curve(curves["d2"][qk]);
      if (!x.empty()) std::printf("  %s %+.1f%%", qk.c_str(), 100 * ndcg_gain(x, y));
    }
    std::printf("\n");
  }
  for (int k : {1, 5, 10, 20, 50, 100}) {
    auto a = mean_curve(curves["reeb"]["all"]), b = mean_curve(curves["d2"]["all"]);
    if (k <= static_cast<int>(a.size()))
      std::printf("NDCG@%-3d reeb %.3f  d2 %.3f\n", k, a[static_cast<std::size_t>(k - 1)], b[static_cast<std::size_t>(k - 1)]);
  }
  report["ndcg_curve_reeb"] = mean_curve(curves["reeb"]["all"]);
  report["ndcg_curve_d2"] = mean_curve(curves["d2"]["all"]);
  std::printf("\ntop-10 composition (summed over the queries of a kind):\n");
  for (auto& [name, s] : methods)
    for (std::string qk : {"hand", "quadruped", "humanoid", "centaur"}) {
      std::printf("%-8s %-10s", name.c_str(), qk.c_str());
      for (Kind k : kinds) std::printf(" %s %2d", shapes::kind_name(k).c_str(), top10[name][qk][shapes::kind_name(k)]);
      std::printf("\n");
      report["top10"][name][qk] = top10[name][qk];
    }
  std::sort(times.begin(), times.end());
  if (!times.empty())
    std::printf("reeb ranking of %zu signatures: median %.4f s, max %.4f s\n", sigs.size(), times[times.size() / 2],
                times.back());
  if (!json_out.empty()) std::ofstream(json_out) << report.dump(2) << "\n";
  return 0;
}
