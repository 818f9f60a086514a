// bench_pipeline: time and peak memory of every stage of the skeleton
// pipeline (load, cap, curvature, Morse function, Reeb graph with contour
// summaries, skeleton, keep_inside) and end to end, on meshes given on the
// command line.
//
//   bench_pipeline [--repeats R] [--json OUT.json] [--cli-heap] MESH...
//   bench_pipeline --generate humanoid:10000,100000,1000000,4000000 --dir DIR ...
//
// With --generate, humanoids of about the given triangle counts are
// generated (reeb::shapes), written to DIR as OFF and then measured like any
// other file, so "load" is a real file load. Each stage records wall time
// (median_s, the table) and process CPU time (cpu_median_s, which a loaded
// machine disturbs less). Prints one Markdown row per mesh
// and writes every figure as JSON. Times are medians over R recorded runs (R
// defaults to 5 after one unrecorded warm-up run up to 1.1M triangles, and to
// 3 without warm-up above, so that every size of the growth series is a
// median of at least 3); peak memory is the process's peak resident set
// during the stage (VmHWM, reset before each stage). --cli-heap first
// prepares malloc as `reebtool skeleton` does (apps/reebtool/heap.cpp, sized
// for the largest mesh measured); without it the process keeps glibc's
// defaults.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <sys/resource.h>

#include <nlohmann/json.hpp>

#include "reeb/mesh/attributes.h"
#include "reeb/mesh/cap.h"
#include "reeb/mesh/curvature.h"
#include "reeb/mesh/io.h"
#include "reeb/morse/morse.h"
#include "reeb/reebgraph/reeb_graph.h"
#include "reeb/shapes/shapes.h"
#include "reeb/skeleton/inside.h"
#include "reeb/skeleton/skeleton.h"

#include "bench_support.h"
#include "generated_series.h"
#include "heap.h"  // apps/reebtool: reebtool::prepare_heap

namespace fs = std::filesystem;
using json = nlohmann::json;
using Clock = std::chrono::steady_clock;

namespace {

struct StageStats {
  std::vector<double> seconds;      // wall clock
  std::vector<double> cpu_seconds;  // process CPU time (user + system, page faults included)
  std::vector<double> faults;       // page faults (minor + major) during the stage
  double peak_mb = 0;
};

double page_faults() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return static_cast<double>(ru.ru_minflt + ru.ru_majflt);
}

/// Runs the staged pipeline once, adding each stage's time to `stats`.
void run_once(const std::string& path, std::map<std::string, StageStats>& stats,
              std::map<std::string, std::vector<double>>& morse_steps, std::size_t& faces) {
  auto stage = [&](const std::string& name, const std::function<void()>& fn) {
    reeb::bench::reset_peak_rss();
    const double c0 = reeb::bench::process_cpu_seconds(), f0 = page_faults();
    auto t0 = Clock::now();
    fn();
    stats[name].seconds.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
    stats[name].cpu_seconds.push_back(reeb::bench::process_cpu_seconds() - c0);
    stats[name].faults.push_back(page_faults() - f0);
    stats[name].peak_mb = std::max(stats[name].peak_mb, reeb::bench::peak_rss_mb());
  };
  reeb::morse::MorseResult morse;
  reeb::reebgraph::ReebGraph graph;
  std::vector<double> index;
  // reeb::Mesh (OpenMesh) has no move assignment: `mesh = load_mesh(path)`
  // would deep-copy every array (a third of the 4M load). Construct in place.
  std::unique_ptr<reeb::Mesh> loaded;
  stage("load", [&] { loaded.reset(new reeb::Mesh(reeb::load_mesh(path))); });
  reeb::Mesh& mesh = *loaded;
  faces = mesh.n_faces();
  stage("cap", [&] { reeb::cap_boundaries(mesh); });
  stage("curvature", [&] {
    reeb::compute_curvature(mesh);
    auto ci = reeb::require(mesh, reeb::attr::curvature_index);
    index.resize(mesh.n_vertices());
    for (auto v : mesh.vertices()) index[v.idx()] = ci[v];
  });
  stage("morse", [&] { morse = reeb::morse::compute_morse_function(mesh); });
  morse_steps["diameter"].push_back(morse.timings.diameter);
  morse_steps["extrema"].push_back(morse.timings.extrema);
  morse_steps["intersection"].push_back(morse.timings.intersection);
  morse_steps["initial"].push_back(morse.timings.initial);
  morse_steps["flood"].push_back(morse.timings.flood);
  stage("reeb", [&] {
    reeb::reebgraph::ReebParams rp;
    rp.fields = {&index};
    graph = reeb::reebgraph::compute_reeb_graph(mesh, morse.f, rp);
  });
  reeb::skeleton::ControlSkeleton skeleton;
  stage("skeleton", [&] { skeleton = reeb::skeleton::compute_skeleton(mesh, graph); });
  // extract_skeleton (end to end) also moves outside joints and polyline
  // points inside (PipelineParams::keep_inside, on by default): timed apart.
  stage("inside", [&] { reeb::skeleton::keep_inside(mesh, skeleton); });

  // End to end through the public one-call pipeline, load included.
  stage("end_to_end", [&] {
    reeb::Mesh m = reeb::load_mesh(path);
    reeb::skeleton::extract_skeleton(m);
  });
}

}  // namespace

int main(int argc, char** argv) {
  int repeats = 0;
  bool cli_heap = false;
  std::string json_out, dir = "bench-meshes";
  std::vector<std::string> gen_specs;
  std::vector<std::string> meshes;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::cerr << "bench_pipeline: " << a << " needs a value\n";
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--repeats") repeats = std::stoi(next());
    else if (a == "--json") json_out = next();
    else if (a == "--generate") gen_specs.push_back(next());
    else if (a == "--dir") dir = next();
    else if (a == "--cli-heap") cli_heap = true;
    else if (a == "--help" || a == "-h") {
      std::cout << "usage: bench_pipeline [--repeats R] [--json OUT] [--cli-heap] [--generate KIND:N1,N2,... (repeatable) --dir DIR] MESH...\n"
                   "  sizes below the kind's smallest resolution are generated at that resolution\n"
                   "  --cli-heap: prepare malloc as `reebtool skeleton` does (apps/reebtool/heap.h)\n";
      return 0;
    } else meshes.push_back(a);
  }

  json results = json::array();
  std::vector<std::string> generated;
  std::map<std::string, std::string> family;  // generated path -> kind
  for (const auto& gen_spec : gen_specs) {
    try {
      for (const auto& g : reeb::bench::generate_series(gen_spec, dir, /*reuse_existing=*/false, std::cerr)) {
        generated.push_back(g.path);
        family[g.path] = g.kind;
      }
    } catch (const std::invalid_argument& e) {  // malformed spec: a usage error
      std::cerr << "bench_pipeline: --generate " << gen_spec << ": " << e.what() << '\n';
      return 2;
    } catch (const std::exception& e) {
      std::cerr << "bench_pipeline: --generate " << gen_spec << ": " << e.what() << '\n';
      return 1;
    }
  }
  meshes.insert(meshes.begin(), generated.begin(), generated.end());
  if (cli_heap && !meshes.empty()) {
    auto size = [](const std::string& m) {
      std::error_code ec;
      const auto b = fs::file_size(m, ec);
      return ec ? std::uintmax_t(0) : b;
    };
    std::string largest = meshes.front();
    for (const auto& m : meshes)
      if (size(m) > size(largest)) largest = m;
    reebtool::prepare_heap(largest);
  }

  std::printf("| mesh | triangles | load | cap | curvature | morse | reeb | skeleton | inside | end to end | Mtri/s (e2e) | peak MB |\n");
  std::printf("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  for (const auto& path : meshes) {
    std::map<std::string, StageStats> stats;
    std::map<std::string, std::vector<double>> morse_steps;
    std::size_t faces = 0;
    try {
      // Up to 1.1M triangles a first, unrecorded run warms the file cache
      // and the allocator. Larger meshes were just written by --generate (or
      // read by the caller): their 3 recorded runs are the whole cost, and
      // the median of 3 discards one cold or disturbed run.
      run_once(path, stats, morse_steps, faces);
      const bool big = faces > 1100000;
      const int r = repeats > 0 ? repeats : big ? 3 : 5;
      if (!big || repeats > 0) {
        stats.clear();
        morse_steps.clear();
      }
      for (int k = big && repeats <= 0 ? 1 : 0; k < r; ++k) run_once(path, stats, morse_steps, faces);
    } catch (const std::exception& e) {
      std::cerr << "bench_pipeline: " << path << ": " << e.what() << '\n';
      continue;
    }
    json row;
    row["mesh"] = path;
    row["generated"] = family.count(path) > 0;
    if (family.count(path)) row["family"] = family[path];
    row["triangles"] = faces;
    row["heap"] = cli_heap ? "cli" : "glibc default";
    double peak = 0;
    for (auto& [name, s] : stats) {
      row["stages"][name] = {{"median_s", reeb::bench::median(s.seconds)},
                             {"cpu_median_s", reeb::bench::median(s.cpu_seconds)},
                             {"runs", s.seconds.size()},
                             {"wall_s", s.seconds},
                             {"cpu_s", s.cpu_seconds},
                             {"page_faults", reeb::bench::median(s.faults)},
                             {"peak_rss_mb", s.peak_mb}};
      peak = std::max(peak, s.peak_mb);
    }
    for (auto& [name, s] : morse_steps) row["morse_steps"][name] = reeb::bench::median(s);
    row["peak_rss_mb"] = peak;
    const double e2e = reeb::bench::median(stats["end_to_end"].seconds);
    row["triangles_per_second"] = faces / e2e;
    results.push_back(row);
    auto ms = [&](const char* s) { return 1000.0 * reeb::bench::median(stats[s].seconds); };
    std::printf("| %s | %zu | %.1f ms | %.1f ms | %.1f ms | %.1f ms | %.1f ms | %.1f ms | %.1f ms | %.1f ms | %.2f | %.0f |\n",
                fs::path(path).filename().c_str(), faces, ms("load"), ms("cap"), ms("curvature"), ms("morse"),
                ms("reeb"), ms("skeleton"), ms("inside"), ms("end_to_end"), faces / e2e / 1e6, peak);
    std::fflush(stdout);
  }
  if (!json_out.empty()) {
    std::ofstream out(json_out);
    out << results.dump(2) << '\n';
  }
  return 0;
}
