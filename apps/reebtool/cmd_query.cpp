// reebtool query MESH --db index.sqlite [--top K] [--json]: ranks the indexed
// shapes by partial similarity to MESH (thesis §7.4) or by the D2 baseline.
#include "command.h"
#include "common.h"

#include <chrono>
#include <cstdio>
#include <iostream>

#include "reeb/retrieval/query.h"

namespace {

struct Options {
  std::string mesh;
  std::string db;
  int top = 10;
  bool json = false;
  std::string method = "reeb";
  double alpha = 4;
};

reebtool::json summary(const reeb::retrieval::ShapeSignature& s) {
  int disks = 0;
  for (auto& c : s.charts) disks += c.type == reeb::reebgraph::ChartType::disk;
  reebtool::json j;
  j["vertices"] = s.vertices;
  j["faces"] = s.faces;
  j["components"] = s.components;
  j["loops"] = s.loops;
  j["features"] = s.features;
  j["charts"] = s.charts.size();
  j["disk_charts"] = disks;
  j["annulus_charts"] = static_cast<int>(s.charts.size()) - disks;
  auto& p = j["patterns"] = reebtool::json::array();
  for (auto& pat : s.patterns)
    p.push_back({{"root", pat.root}, {"n_disk", pat.n_disk}, {"n_annulus", pat.n_annulus}, {"genus", pat.graph_genus}});
  return j;
}

}  // namespace

namespace {
// A function, not a lambda in the macro: the body has unparenthesised commas.
reebtool::Runner setup_query(CLI::App& sub) {
  auto opts = std::make_shared<Options>();
  sub.add_option("mesh", opts->mesh, "Query mesh")->required();
  sub.add_option("--db", opts->db, "Index database (reebtool index)")->required();
  sub.add_option("--top", opts->top, "Results to show (0 = all)")->check(CLI::NonNegativeNumber);
  sub.add_flag("--json", opts->json, "JSON on stdout");
  sub.add_option("--method", opts->method, "reeb (partial similarity, §7.4) or d2 (global baseline)");
  sub.add_option("--alpha", opts->alpha, "alpha of eq. 7.20")->check(CLI::PositiveNumber);
  return [opts] {
    using namespace reeb::retrieval;
    using clock = std::chrono::steady_clock;
    Method method = parse_method(opts->method);
    ShapeIndex index(opts->db, ShapeIndex::Mode::read_only);
    auto t0 = clock::now();
    auto loaded = load_signatures(index);
    auto t1 = clock::now();
    SignatureParams sp;
    sp.progress = reebtool::make_progress();
    auto query = compute_signature_file(opts->mesh, sp);
    reebtool::end_progress();
    auto t2 = clock::now();
    SimilarityParams params;
    params.alpha = opts->alpha;
    auto ranked = rank(query, loaded.signatures, method, params);
    auto t3 = clock::now();
    auto secs = [](auto a, auto b) { return std::chrono::duration<double>(b - a).count(); };
    std::size_t n = opts->top == 0 ? ranked.size() : std::min<std::size_t>(ranked.size(), static_cast<std::size_t>(opts->top));
    if (loaded.stale) reebtool::note("note: " + std::to_string(loaded.stale) + " rows of an older signature format ignored (re-run reebtool index)");
    if (opts->json) {
      reebtool::json j;
      j["query"] = summary(query);
      j["query"]["path"] = opts->mesh;
      j["method"] = opts->method;
      j["indexed"] = loaded.signatures.size();
      j["failed_rows"] = loaded.failed;
      j["timing"] = {{"load_seconds", secs(t0, t1)}, {"signature_seconds", secs(t1, t2)}, {"match_seconds", secs(t2, t3)}};
      auto& res = j["results"] = reebtool::json::array();
      for (std::size_t i = 0; i < n; ++i) {
        const auto& r = ranked[i];
        reebtool::json m = reebtool::json::array();
        for (auto& c : r.similarity.matches) m.push_back({c.query, c.target});
        res.push_back({{"path", loaded.paths[r.index]}, {"score", r.similarity.score}, {"matches", m}});
      }
      reebtool::write_json(j, "-");
    } else {
      auto s = summary(query);
      std::cout << opts->mesh << ": " << s["charts"] << " charts (" << s["disk_charts"] << " disks, "
                << s["annulus_charts"] << " annuli), " << query.patterns.size() << " Reeb patterns, " << query.loops
                << " loops; " << loaded.signatures.size() << " indexed shapes ranked in " << secs(t2, t3) << " s\n";
      for (std::size_t i = 0; i < n; ++i) {
        const auto& r = ranked[i];
        std::printf("%4zu  %.4f  %3zu matches  %s\n", i + 1, r.similarity.score, r.similarity.matches.size(),
                    loaded.paths[r.index].c_str());
      }
    }
    return 0;
  };
}

}  // namespace

REEBTOOL_COMMAND("query", "Rank the indexed shapes by partial similarity to a mesh", setup_query);
