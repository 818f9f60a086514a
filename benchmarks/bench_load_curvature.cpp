// bench_load_curvature: the load and curvature stages of bench_pipeline alone
// (same generated series, same stage boundaries, same repeat counts), with
// the growth exponent of each stage per family (issue 7 item 2). Use it to
// measure the mesh module without running the whole pipeline.
//
//   bench_load_curvature [--repeats R] [--dir DIR] [--generate KIND:N1,N2,...]... [MESH...]
//
// Default series: humanoid 50k,100k,1M,4M and torus 10k,50k,100k,1M,4M
// triangles (scripts/bench.sh). Generated files are written to DIR (default
// bench-meshes) and reused when they already exist. Times are wall-clock
// medians over R runs after one warm-up run (R defaults to 5, 3 above 1M
// triangles, 1 above 3M, as bench_pipeline), with the thread CPU time
// beside them (what a loaded, shared machine still measures fairly); the
// exponents are given for both.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "reeb/mesh/attributes.h"
#include "reeb/mesh/cap.h"
#include "reeb/mesh/curvature.h"
#include "reeb/mesh/io.h"
#include "reeb/shapes/shapes.h"

#include "bench_support.h"
#include "generated_series.h"

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

const char* const kStages[] = {"load", "cap", "curvature", "load_cpu", "cap_cpu", "curvature_cpu"};

void run_once(const std::string& path, std::map<std::string, std::vector<double>>& times, std::size_t& faces) {
  auto stage = [&](const std::string& name, const std::function<void()>& fn) {
    auto t0 = Clock::now();
    const double c0 = reeb::bench::thread_cpu_seconds();
    fn();
    times[name].push_back(std::chrono::duration<double>(Clock::now() - t0).count());
    times[name + "_cpu"].push_back(reeb::bench::thread_cpu_seconds() - c0);
  };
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
}

/// Least-squares slope of log y on log x.
double slope(const std::vector<double>& x, const std::vector<double>& y) {
  const std::size_t n = x.size();
  if (n < 2) return 0;
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double a = std::log(x[i]), b = std::log(std::max(y[i], 1e-9));
    sx += a;
    sy += b;
    sxx += a * a;
    sxy += a * b;
  }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

}  // namespace

int main(int argc, char** argv) {
  int repeats = 0;
  std::string dir = "bench-meshes";
  std::vector<std::string> gen_specs, meshes;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::cerr << "bench_load_curvature: " << a << " needs a value\n";
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--repeats") repeats = std::stoi(next());
    else if (a == "--dir") dir = next();
    else if (a == "--generate") gen_specs.push_back(next());
    else if (a == "--help" || a == "-h") {
      std::cout << "usage: bench_load_curvature [--repeats R] [--dir DIR] [--generate KIND:N1,N2,...]... [MESH...]\n";
      return 0;
    } else meshes.push_back(a);
  }
  if (gen_specs.empty() && meshes.empty())
    gen_specs = {"humanoid:50000,100000,1000000,4000000", "torus:10000,50000,100000,1000000,4000000"};

  std::vector<std::pair<std::string, std::string>> files;  // (family, path)
  for (const auto& spec : gen_specs) {
    try {
      for (const auto& g : reeb::bench::generate_series(spec, dir, /*reuse_existing=*/true, std::cerr))
        files.emplace_back(g.kind, g.path);
    } catch (const std::invalid_argument& e) {  // malformed spec: a usage error
      std::cerr << "bench_load_curvature: --generate " << spec << ": " << e.what() << '\n';
      return 2;
    } catch (const std::exception& e) {
      std::cerr << "bench_load_curvature: --generate " << spec << ": " << e.what() << '\n';
      return 1;
    }
  }
  for (const auto& m : meshes) files.emplace_back("", m);

  std::printf("| mesh | triangles | load ms | cap ms | curvature ms | load CPU ms | curvature CPU ms | runs |\n"
              "|---|---:|---:|---:|---:|---:|---:|---:|\n");
  std::map<std::string, std::vector<double>> fam_n;
  std::map<std::string, std::map<std::string, std::vector<double>>> fam_t;
  for (const auto& [family, path] : files) {
    std::map<std::string, std::vector<double>> times;
    std::size_t faces = 0;
    try {
      run_once(path, times, faces);  // warms the file cache
      const int r = repeats > 0 ? repeats : (faces > 3000000 ? 1 : faces > 1000000 ? 3 : 5);
      times.clear();
      for (int k = 0; k < r; ++k) run_once(path, times, faces);
      std::printf("| %s | %zu | %.1f | %.1f | %.1f | %.1f | %.1f | %d |\n", fs::path(path).filename().c_str(), faces,
                  1000 * reeb::bench::median(times["load"]), 1000 * reeb::bench::median(times["cap"]),
                  1000 * reeb::bench::median(times["curvature"]), 1000 * reeb::bench::median(times["load_cpu"]),
                  1000 * reeb::bench::median(times["curvature_cpu"]), r);
      std::fflush(stdout);
    } catch (const std::exception& e) {
      std::cerr << "bench_load_curvature: " << path << ": " << e.what() << '\n';
      continue;
    }
    if (family.empty()) continue;
    fam_n[family].push_back(static_cast<double>(faces));
    for (const char* s : kStages) fam_t[family][s].push_back(reeb::bench::median(times[s]));
  }
  for (const auto& [family, n] : fam_n) {
    std::printf("\ngrowth exponent, %s series:", family.c_str());
    for (const char* s : kStages) std::printf(" %s %.2f", s, slope(n, fam_t[family][s]));
    std::printf(" (from %.0f to %.0f triangles)", n.front(), n.back());
    std::printf("\n");
  }
  return 0;
}
