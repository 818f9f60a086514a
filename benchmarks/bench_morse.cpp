// bench_morse: per-step timings of the Morse function (features + f),
// CPU (all threads) and wall time, median of repeated runs, on generated meshes of growing size
// and on any mesh files given on the command line.
//   bench_morse [--repeats N] [--threads T] [--dijkstra] [--small] [mesh files...]

#include <algorithm>
#include <array>
#include <ctime>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <map>
#include <string>
#include <vector>

#include "reeb/mesh/io.h"
#include "reeb/morse/morse.h"
#include "bench_support.h"
#include "reeb/shapes/primitives.h"

using namespace reeb;

namespace {

int g_threads = 2;

// FNV-1a over the bits of f_I, the flood order and the features: two builds
// that print the same value computed the same Morse function.
std::uint64_t fingerprint(const morse::MorseResult& r) {
  std::uint64_t h = 1469598103934665603ull;
  auto mix = [&h](const void* data, std::size_t n) {
    const auto* b = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < n; ++i) h = (h ^ b[i]) * 1099511628211ull;
  };
  mix(r.f_initial.data(), r.f_initial.size() * sizeof(double));
  mix(r.order.data(), r.order.size() * sizeof(int));
  for (auto v : r.features) {
    const int i = v.idx();
    mix(&i, sizeof i);
  }
  return h;
}

void run(const std::string& name, Mesh& mesh, int repeats, geodesics::Method method) {
  morse::MorseParams p;
  p.method = method;
  p.threads = g_threads;
  // Per step: CPU of all threads (MorseResult::timings), then wall (MorseResult::wall).
  std::vector<std::vector<double>> t(9), w(9);
  morse::MorseResult r;
  for (int i = 0; i < repeats; ++i) {
    const double start = bench::thread_cpu_seconds();
    const double wall_start = bench::wall_seconds();
    r = morse::compute_morse_function(mesh, p);
    const double wall = bench::wall_seconds() - wall_start;  // includes publishing the properties
    const double caller = bench::thread_cpu_seconds() - start;
    const auto& s = r.timings;
    const auto& ws = r.wall;
    const double steps[7] = {s.setup, s.diameter, s.extrema, s.intersection, s.initial, s.flood, s.classify};
    const double wsteps[7] = {ws.setup, ws.diameter, ws.extrema, ws.intersection, ws.initial, ws.flood, ws.classify};
    double cpu_sum = 0;
    for (int k = 0; k < 7; ++k) {
      t[k].push_back(1e3 * steps[k]);
      w[k].push_back(1e3 * wsteps[k]);
      cpu_sum += steps[k];
    }
    t[7].push_back(1e3 * cpu_sum);
    t[8].push_back(1e3 * caller);
    w[7].push_back(1e3 * wall);
  }
  auto row = [&](const char* what, const std::vector<std::vector<double>>& v, double total) {
    std::printf("%-28s %4s %9zu %9zu %4zu | %7.1f %8.1f %7.1f %7.1f %7.1f %7.1f %7.1f | %8.1f\n", name.c_str(), what,
                mesh.n_vertices(), mesh.n_faces(), r.features.size(), bench::median(v[0]), bench::median(v[1]),
                bench::median(v[2]), bench::median(v[3]), bench::median(v[4]), bench::median(v[5]),
                bench::median(v[6]), total);
  };
  row("cpu", t, bench::median(t[7]));
  row("wall", w, bench::median(w[7]));
  std::printf("%-28s calling thread CPU %.1f ms (all threads %.1f ms), wall %.1f ms\n", "", bench::median(t[8]),
              bench::median(t[7]), bench::median(w[7]));
  std::printf("%-28s result fingerprint %016llx (f_I, order, features: equal fingerprints = bit-identical)\n", "",
              static_cast<unsigned long long>(fingerprint(r)));
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  int repeats = 5;
  bool big = true;
  geodesics::Method method = geodesics::Method::fast_marching;
  std::vector<std::string> files;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--repeats") && i + 1 < argc)
      repeats = std::max(1, std::atoi(argv[++i]));
    else if (!std::strcmp(argv[i], "--dijkstra"))
      method = geodesics::Method::dijkstra;
    else if (!std::strcmp(argv[i], "--threads") && i + 1 < argc)
      g_threads = std::max(1, std::atoi(argv[++i]));
    else if (!std::strcmp(argv[i], "--small"))
      big = false;
    else
      files.push_back(argv[i]);
  }
  std::printf("method %s, %d thread(s), median of %d runs, milliseconds: CPU of all threads, then wall\n",
              method == geodesics::Method::dijkstra ? "dijkstra" : "fast marching", g_threads, repeats);
  std::printf("%-28s %4s %9s %9s %4s | %7s %8s %7s %7s %7s %7s %7s | %8s\n", "mesh", "", "vertices", "faces", "feat",
              "setup", "diameter", "extrema", "inters", "f_I", "flood", "classif", "total");
  try {
    if (files.empty()) {
      Mesh a = shapes::uv_torus(3.0, 1.0, 250, 100);
      run("torus 250x100", a, repeats, method);
      Mesh b = shapes::star_sphere(6, 6);
      run("star6 icosphere(6)", b, repeats, method);
      if (big) {
        Mesh c = shapes::star_sphere(8, 6);
        run("star6 icosphere(8)", c, std::max(1, repeats / 2), method);
        Mesh d = shapes::uv_torus(3.0, 1.0, 1000, 500);
        run("torus 1000x500", d, std::max(1, repeats / 2), method);
      }
    }
    for (const auto& f : files) {
      Mesh m = load_mesh(f);
      run(f.substr(f.find_last_of('/') + 1), m, repeats, method);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_morse: %s\n", e.what());
    return 1;
  }
  return 0;
}
