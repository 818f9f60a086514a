// bench_geodesics: accuracy (mean / max relative error against exact
// distances) and speed (median CPU time of one single-source search) of
// Dijkstra and fast marching on flat grids, anisotropic grids (obtuse
// triangles) and icospheres of growing size.
//   bench_geodesics [--small]

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "reeb/geodesics/geodesics.h"
#include "bench_support.h"
#include "reeb/shapes/primitives.h"

using namespace reeb;
using namespace reeb::geodesics;

namespace {

void measure(const std::string& name, const Mesh& m, int src, const std::function<double(const Vec3&)>& exact,
             double min_dist) {
  for (Method method : {Method::dijkstra, Method::fast_marching}) {
    GeodesicParams p;
    p.method = method;
    GeodesicSolver solver(m, p);
    std::vector<double> times;
    for (int rep = 0; rep < 5; ++rep) {
      const double t0 = bench::thread_cpu_seconds();
      solver.solve({src});
      times.push_back(bench::thread_cpu_seconds() - t0);
    }
    std::sort(times.begin(), times.end());
    double sum = 0, worst = 0;
    int n = 0;
    for (auto v : m.vertices()) {
      const double e = exact(m.point(v));
      if (e < min_dist) continue;
      const double rel = std::abs(solver.distances()[v.idx()] - e) / e;
      sum += rel;
      worst = std::max(worst, rel);
      ++n;
    }
    std::printf("%-30s %9zu %-13s %10.4f %% %10.4f %% %9.2f ms\n", name.c_str(), m.n_vertices(),
                method == Method::dijkstra ? "dijkstra" : "fast_marching", 100 * sum / n, 100 * worst,
                1e3 * times[2]);
    std::fflush(stdout);
  }
}

}  // namespace

int main(int argc, char** argv) {
  const bool small = argc > 1 && !std::strcmp(argv[1], "--small");
  std::printf("%-30s %9s %-13s %12s %12s %12s\n", "mesh", "vertices", "method", "mean rel err", "max rel err",
              "time/search");
  for (int n : small ? std::vector<int>{101} : std::vector<int>{101, 317, 1001}) {
    for (double skew : {0.0, 0.5}) {
      Mesh m = shapes::grid(n, n, 1.0, 1.0, skew);
      const int src = (n / 2) * n + n / 2;
      const Vec3 c = m.point(VertexHandle(src));
      measure("grid " + std::to_string(n) + "^2" + (skew > 0 ? " sheared (obtuse)" : ""), m, src,
              [c](const Vec3& p) { return (p - c).norm(); }, 0.05);
    }
  }
  for (int level : small ? std::vector<int>{5} : std::vector<int>{5, 6, 7, 8}) {
    Mesh m = shapes::icosphere(level);
    const Vec3 s = m.point(VertexHandle(0));
    measure("icosphere(" + std::to_string(level) + ")", m, 0,
            [s](const Vec3& p) { return std::acos(std::clamp(p.normalized() | s, -1.0, 1.0)); }, 0.05);
  }
  return 0;
}
