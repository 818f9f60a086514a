// Retrieval evaluation (issue 10):
//  A. eq. 7.3 on every Reeb pattern of every mesh in ../shared/data;
//  B. leave-one-out on the 38 PSB meshes (19 classes x 2): NN, FT, ST, DCG
//     for Reeb pattern unfolding and for the D2 baseline; indexing throughput
//     through the SQLite index on --jobs threads;
//  C. query time against a collection of 400 signatures (reeb::shapes when
//     the module exists, else the PSB signatures repeated);
//  D. partial-matching benchmark with graded relevance on reeb::shapes
//     (NDCG curves, gain of eq. 7.21 over D2) when reeb::shapes exists.
// Usage: bench_retrieval_eval [--data DIR] [--jobs N] [--collection N] [--skip-check] [--json FILE]
//                             [--area exact|piece_bins|face_bins] [--alpha A] [--confusion]
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "reeb/mesh/cap.h"
#include "reeb/mesh/io.h"
#include "reeb/morse/morse.h"
#include "reeb/reebgraph/reeb_graph.h"
#include "reeb/retrieval/evaluation.h"
#include "reeb/retrieval/index.h"
#include "reeb/retrieval/query.h"
#include "reeb/retrieval/signature.h"
#if __has_include("reeb/shapes/shapes.h")
#include "reeb/shapes/shapes.h"
#include "retrieval_collection.h"
#define REEB_HAVE_SHAPES 1
#endif

namespace fs = std::filesystem;
using namespace reeb;
using namespace reeb::retrieval;
using json = nlohmann::json;
using Clock = std::chrono::steady_clock;

namespace {

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// PSB ids by category (MANIFEST.md): 1-20 human, 21-40 cup, ... (20 per class, 261-280 absent).
int psb_class(int id) { return (id - 1) / 20; }
const char* const kPsbClassNames[] = {"human", "cup",   "glasses", "airplane", "ant",       "chair", "octopus",
                                      "table", "teddy", "hand",    "plier",    "fish",      "bird",  "spring",
                                      "armadillo", "bust", "mech",  "bearing",  "vase",      "fourleg"};

ChartArea parse_area(const std::string& s) {
  if (s == "exact") return ChartArea::exact;
  if (s == "piece_bins") return ChartArea::piece_bins;
  if (s == "face_bins") return ChartArea::face_bins;
  throw std::runtime_error("--area: exact, piece_bins or face_bins, not " + s);
}

json check_eq73(const std::string& data) {
  std::vector<std::string> files;
  for (const char* sub : {"cgal", "psb/off"})
    if (fs::is_directory(data + "/" + sub))
      for (auto& p : collect_mesh_files({data + "/" + sub})) files.push_back(p);
  for (const char* f : {"anim/horse-gallop", "anim/cylinder-all/cylinder.obj"}) {
    std::string p = data + "/" + f;
    if (fs::is_directory(p)) {
      auto all = collect_mesh_files({p});
      if (!all.empty()) files.push_back(all.front());
    } else if (fs::exists(p)) {
      files.push_back(p);
    }
  }
  json out = json::array();
  int meshes = 0, patterns = 0, holds = 0, failed = 0;
  for (auto& path : files) {
    json row;
    row["path"] = path;
    try {
      auto t0 = Clock::now();
      Mesh mesh = load_mesh(path);
      cap_boundaries(mesh);
      morse::compute_morse_function(mesh);
      auto graph = reebgraph::compute_reeb_graph(mesh);
      SignatureParams sp;
      sp.d2 = false;
      auto sig = signature_from_graph(mesh, graph, sp);
      auto checks = check_structural_signatures(mesh, graph, sig);
      int ok = 0;
      for (auto& c : checks) ok += c.holds;
      json bad = json::array();
      for (auto& c : checks)
        if (!c.holds)
          bad.push_back({{"root", c.root}, {"n_disk", c.n_disk}, {"n_annulus", c.n_annulus},
                         {"surface_genus", c.surface_genus}, {"boundary_loops", c.boundary_loops},
                         {"loop_edges", c.loop_edges}, {"pinches", c.pinched_vertices}});
      row["charts"] = sig.charts.size();
      row["loops"] = sig.loops;
      row["patterns"] = checks.size();
      row["holds"] = ok;
      row["violations"] = bad;
      row["seconds"] = seconds_since(t0);
      ++meshes;
      patterns += static_cast<int>(checks.size());
      holds += ok;
      std::printf("eq7.3 %-48s charts %4zu patterns %4zu holds %4d  (%.2f s)\n", fs::path(path).filename().c_str(),
                  sig.charts.size(), checks.size(), ok, row["seconds"].get<double>());
    } catch (const std::exception& e) {
      row["error"] = e.what();
      ++failed;
      std::printf("eq7.3 %-48s FAILED: %s\n", fs::path(path).filename().c_str(), e.what());
    }
    out.push_back(row);
  }
  std::printf("eq7.3: %d meshes, %d patterns, %d satisfy eq. 7.3, %d meshes failed\n", meshes, patterns, holds, failed);
  return {{"meshes", meshes}, {"patterns", patterns}, {"holds", holds}, {"failed", failed}, {"rows", out}};
}

json measures_json(const ClassifiedMeasures& m) {
  return {{"nearest_neighbor", m.nearest_neighbor}, {"first_tier", m.first_tier}, {"second_tier", m.second_tier},
          {"dcg", m.dcg}, {"queries", m.queries}};
}

}  // namespace

int main(int argc, char** argv) {
  std::string data = "../shared/data", json_out;
  int jobs = 2, collection = 400;
  bool skip_check = false, confusion = false;
  SignatureParams sig_params;
  SimilarityParams sim_params;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw std::runtime_error(a + " needs a value");
      return argv[++i];
    };
    if (a == "--data") data = value();
    else if (a == "--jobs") jobs = std::stoi(value());
    else if (a == "--collection") collection = std::stoi(value());
    else if (a == "--json") json_out = value();
    else if (a == "--skip-check") skip_check = true;
    else if (a == "--confusion") confusion = true;
    else if (a == "--alpha") sim_params.alpha = std::stod(value());
    else if (a == "--area") sig_params.area = parse_area(value());
    else {
      std::fprintf(stderr, "usage: %s [--data DIR] [--jobs N] [--collection N] [--skip-check] [--json FILE] [--area exact|piece_bins|face_bins] [--alpha A] [--confusion]\n", argv[0]);
      return 2;
    }
  }
  json report;
  report["jobs"] = jobs;
  report["area"] = sig_params.area == ChartArea::exact ? "exact" : sig_params.area == ChartArea::piece_bins ? "piece_bins" : "face_bins";

  // A. eq. 7.3
  if (!skip_check) report["eq_7_3"] = check_eq73(data);

  // B. PSB leave-one-out through the index.
  std::vector<ShapeSignature> psb_sigs;
  {
    std::string psb = data + "/psb/off";
    if (!fs::is_directory(psb)) {
      std::fprintf(stderr, "no %s: PSB evaluation skipped\n", psb.c_str());
    } else {
      std::string db = (fs::temp_directory_path() / ("bench_retrieval_" + std::to_string(::getpid()) + ".sqlite")).string();
      LoadedSignatures loaded;
      IndexReport rep;
      {
        ShapeIndex index(db);
        IndexParams params;
        params.jobs = jobs;
        params.format_version = kSignatureFormatVersion;
        params.signature = [&sig_params](const std::string& p) { return serialize(compute_signature_file(p, sig_params)); };
        rep = index_files(index, collect_mesh_files({psb}), params);
        loaded = load_signatures(index);
      }
      for (const char* suffix : {"", "-wal", "-shm"}) fs::remove(db + suffix);
      std::vector<int> labels;
      for (auto& p : loaded.paths) labels.push_back(psb_class(std::stoi(fs::path(p).stem().string())));
      json psbj;
      psbj["files"] = rep.files;
      psbj["indexed"] = rep.indexed;
      psbj["failed"] = rep.failed;
      psbj["index_seconds"] = rep.seconds;
      psbj["shapes_per_second"] = static_cast<double>(rep.files) / rep.seconds;
      for (auto& [path, err] : rep.failures) psbj["failures"].push_back({{"path", path}, {"error", err}});
      std::printf("PSB: %zu files indexed in %.2f s on %d threads (%.2f shapes/s), %zu failed\n", rep.files, rep.seconds,
                  jobs, static_cast<double>(rep.files) / rep.seconds, rep.failed);
      for (int variant = 0; variant < 3; ++variant) {
        Method method = variant == 2 ? Method::d2 : Method::reeb;
        SimilarityParams sp = sim_params;
        sp.restart = variant == 0;
        auto t0 = Clock::now();
        const auto rankings = leave_one_out(loaded.signatures, method, sp);
        auto m = classified_measures(rankings, labels);
        if (confusion && variant != 1) {  // per query: the class of its nearest neighbour, rank of its class mate
          for (std::size_t q = 0; q < rankings.size(); ++q) {
            const auto& r = rankings[q];
            std::size_t mate = 0;
            while (mate < r.size() && labels[static_cast<std::size_t>(r[mate])] != labels[q]) ++mate;
            const int nn = r.empty() ? -1 : r.front();
            const auto& sq = loaded.signatures[q];
            std::printf("  %-5s %-9s %4s -> NN %-9s %s (class mate at rank %2zu)  features %2d loops %d charts %2zu patterns %2zu\n",
                        method == Method::reeb ? "reeb" : "d2", kPsbClassNames[labels[q]],
                        fs::path(loaded.paths[q]).stem().c_str(),
                        nn < 0 ? "-" : kPsbClassNames[labels[static_cast<std::size_t>(nn)]],
                        nn >= 0 && labels[static_cast<std::size_t>(nn)] == labels[q] ? "ok  " : "MISS", mate + 1, sq.features,
                        sq.loops, sq.charts.size(), sq.patterns.size());
          }
        }
        const char* name = variant == 0 ? "reeb" : variant == 1 ? "reeb_norestart" : "d2";
        psbj[name] = measures_json(m);
        psbj[name]["seconds"] = seconds_since(t0);
        std::printf("PSB leave-one-out %-14s: NN %.3f  FT %.3f  ST %.3f  DCG %.3f  (%d queries)\n", name,
                    m.nearest_neighbor, m.first_tier, m.second_tier, m.dcg, m.queries);
      }
      report["psb"] = psbj;
      psb_sigs = std::move(loaded.signatures);
    }
  }

  // C + D. Collection of `collection` shapes: query time and the partial-matching benchmark.
#ifdef REEB_HAVE_SHAPES
  if (collection > 0) {
    using shapes::Kind;
    const std::vector<Kind> kinds = {Kind::humanoid, Kind::hand, Kind::quadruped, Kind::star, Kind::torus};
    auto t_gen = Clock::now();
    auto coll = bench::make_items(kinds, collection / static_cast<int>(kinds.size()), 1000);
    bench::compute_items(coll, jobs, sig_params);
    const double gen_seconds = seconds_since(t_gen);
    std::vector<ShapeSignature> sigs;
    std::vector<Kind> sig_kind;
    for (auto& g : coll)
      if (g.ok) {
        sigs.push_back(g.sig);
        sig_kind.push_back(g.kind);
      }
    const int generated = static_cast<int>(coll.size());
    json cj;
    cj["generated"] = generated;
    cj["signatures"] = sigs.size();
    cj["signature_seconds"] = gen_seconds;
    cj["shapes_per_second"] = generated / gen_seconds;
    std::printf("shapes: %zu/%d signatures in %.1f s on %d threads (%.2f shapes/s)\n", sigs.size(), generated,
                gen_seconds, jobs, generated / gen_seconds);
    // Queries: a hand, a quadruped, a humanoid in new random poses (graded as in bench_retrieval_partial).
    const std::vector<Kind> query_kinds = {Kind::hand, Kind::quadruped, Kind::humanoid};
    auto t_q = Clock::now();
    auto queries = bench::make_items(query_kinds, 3, 900000);
    bench::compute_items(queries, jobs, sig_params);
    const double qsec = seconds_since(t_q);
    std::map<std::string, std::vector<std::vector<double>>> curves;
    std::vector<double> match_times;
    for (auto& q : queries) {
      if (!q.ok) continue;
      for (auto method : {Method::reeb, Method::d2}) {
        const auto r = bench::graded_ranking(
            sigs.size(), [&](std::size_t i) { return score_pair(q.sig, sigs[i], method).score; },
            [&](std::size_t i) { return bench::partial_grade(q.kind, sig_kind[i]); });
        if (method == Method::reeb) match_times.push_back(r.seconds);
        curves[method == Method::reeb ? "reeb" : "d2"].push_back(r.ndcg);
      }
    }
    std::sort(match_times.begin(), match_times.end());
    if (!match_times.empty()) {
      cj["query_match_seconds_median"] = match_times[match_times.size() / 2];
      cj["query_match_seconds_max"] = match_times.back();
      std::printf("query against %zu signatures: median %.4f s, max %.4f s (matching only; query signature %.2f s each)\n",
                  sigs.size(), match_times[match_times.size() / 2], match_times.back(), qsec / 9);
    }
    cj["query_signature_seconds_mean"] = qsec / 9;
    // The same collection in a SQLite index: load + deserialise + rank, as `reebtool query` does.
    {
      std::string db = (fs::temp_directory_path() / ("bench_retrieval_c_" + std::to_string(::getpid()) + ".sqlite")).string();
      {
        ShapeIndex index(db);
        for (std::size_t i = 0; i < sigs.size(); ++i) {
          IndexEntry e;
          e.path = "generated/" + std::to_string(i);
          e.hash = "0";
          e.format_version = kSignatureFormatVersion;
          e.signature = serialize(sigs[i]);
          index.put(e);
        }
      }
      std::vector<double> full;
      for (auto& q : queries) {
        if (!q.ok) continue;
        auto t0 = Clock::now();
        ShapeIndex index(db, ShapeIndex::Mode::read_only);
        auto loaded = load_signatures(index);
        auto ranked = rank(q.sig, loaded.signatures, Method::reeb);
        full.push_back(seconds_since(t0));
      }
      for (const char* suffix : {"", "-wal", "-shm"}) fs::remove(db + suffix);
      std::sort(full.begin(), full.end());
      if (!full.empty()) {
        cj["query_open_load_rank_seconds_median"] = full[full.size() / 2];
        cj["query_open_load_rank_seconds_max"] = full.back();
        std::printf("query through the index (open + integrity check + load %zu blobs + rank): median %.4f s, max %.4f s\n",
                    sigs.size(), full[full.size() / 2], full.back());
      }
    }
    if (!curves["reeb"].empty() && !sigs.empty()) {
      auto reeb_curve = mean_curve(curves["reeb"]), d2_curve = mean_curve(curves["d2"]);
      double gain = ndcg_gain(reeb_curve, d2_curve);
      cj["ndcg_reeb"] = reeb_curve;
      cj["ndcg_d2"] = d2_curve;
      cj["gain_reeb_over_d2"] = gain;
      for (int k : {1, 5, 10, 20, 50, 100, 200, 400})
        if (k <= static_cast<int>(reeb_curve.size()))
          std::printf("NDCG@%-3d reeb %.3f  d2 %.3f\n", k, reeb_curve[static_cast<std::size_t>(k - 1)],
                      d2_curve[static_cast<std::size_t>(k - 1)]);
      std::printf("NDCG gain of Reeb pattern unfolding over D2 (eq. 7.21): %+.1f%%\n", 100 * gain);
    }
    cj["centaur_query"] = "see bench_retrieval_partial (centaur queries, per-kind NDCG and diagnosis)";
    report["collection"] = cj;
  }
#else
  if (!psb_sigs.empty()) {
    std::vector<ShapeSignature> sigs;
    while (static_cast<int>(sigs.size()) < collection) sigs.push_back(psb_sigs[sigs.size() % psb_sigs.size()]);
    std::vector<double> times;
    for (std::size_t q = 0; q < psb_sigs.size(); ++q) {
      auto t0 = Clock::now();
      auto r = rank(psb_sigs[q], sigs, Method::reeb);
      times.push_back(seconds_since(t0));
    }
    std::sort(times.begin(), times.end());
    report["collection"] = {{"note", "reeb::shapes absent: PSB signatures repeated to the collection size"},
                            {"signatures", sigs.size()},
                            {"query_match_seconds_median", times[times.size() / 2]},
                            {"query_match_seconds_max", times.back()}};
    std::printf("query against %zu signatures (PSB repeated): median %.4f s, max %.4f s (matching only)\n", sigs.size(),
                times[times.size() / 2], times.back());
  }
#endif
  if (!json_out.empty()) {
    std::ofstream out(json_out);
    out << report.dump(2) << "\n";
  }
  return 0;
}
