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

using namespace reeb;
using namespace reeb::geodesics;

namespace {

double cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// nx x ny grid over [0, w] x [0, 1]; `skew` shears every other row so that
// triangles get an obtuse angle (skew = 0: right isosceles triangles).
Mesh grid(int nx, int ny, double w, double skew) {
  Mesh m;
  std::vector<VertexHandle> vh;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i)
      vh.push_back(m.add_vertex(Vec3(w * (i + (j % 2) * skew) / (nx - 1), double(j) / (ny - 1), 0)));
  for (int j = 0; j + 1 < ny; ++j)
    for (int i = 0; i + 1 < nx; ++i) {
      auto a = vh[j * nx + i], b = vh[j * nx + i + 1], c = vh[(j + 1) * nx + i + 1], d = vh[(j + 1) * nx + i];
      m.add_face(a, b, c);
      m.add_face(a, c, d);
    }
  return m;
}

Mesh icosphere(int levels) {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Vec3> pts = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                           {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  std::vector<std::array<int, 3>> tris = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},  {0, 7, 10}, {0, 10, 11},
                                          {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                          {3, 9, 4},  {3, 4, 2},  {3, 2, 6},  {3, 6, 8},  {3, 8, 9},
                                          {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},  {9, 8, 1}};
  for (auto& p : pts) p.normalize();
  for (int l = 0; l < levels; ++l) {
    std::map<std::pair<int, int>, int> mid;
    auto midpoint = [&](int a, int b) {
      auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      pts.push_back((pts[a] + pts[b]).normalized());
      return mid[key] = static_cast<int>(pts.size()) - 1;
    };
    std::vector<std::array<int, 3>> next;
    for (auto& f : tris) {
      int a = midpoint(f[0], f[1]), b = midpoint(f[1], f[2]), c = midpoint(f[2], f[0]);
      next.push_back({f[0], a, c});
      next.push_back({f[1], b, a});
      next.push_back({f[2], c, b});
      next.push_back({a, b, c});
    }
    tris.swap(next);
  }
  Mesh m;
  std::vector<VertexHandle> vh;
  for (auto& p : pts) vh.push_back(m.add_vertex(p));
  for (auto& f : tris) m.add_face(vh[f[0]], vh[f[1]], vh[f[2]]);
  return m;
}

void measure(const std::string& name, const Mesh& m, int src, const std::function<double(const Vec3&)>& exact,
             double min_dist) {
  for (Method method : {Method::dijkstra, Method::fast_marching}) {
    GeodesicParams p;
    p.method = method;
    GeodesicSolver solver(m, p);
    std::vector<double> times;
    for (int rep = 0; rep < 5; ++rep) {
      const double t0 = cpu_seconds();
      solver.solve({src});
      times.push_back(cpu_seconds() - t0);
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
      Mesh m = grid(n, n, 1.0, skew);
      const int src = (n / 2) * n + n / 2;
      const Vec3 c = m.point(VertexHandle(src));
      measure("grid " + std::to_string(n) + "^2" + (skew > 0 ? " sheared (obtuse)" : ""), m, src,
              [c](const Vec3& p) { return (p - c).norm(); }, 0.05);
    }
  }
  for (int level : small ? std::vector<int>{5} : std::vector<int>{5, 6, 7, 8}) {
    Mesh m = icosphere(level);
    const Vec3 s = m.point(VertexHandle(0));
    measure("icosphere(" + std::to_string(level) + ")", m, 0,
            [s](const Vec3& p) { return std::acos(std::clamp(p.normalized() | s, -1.0, 1.0)); }, 0.05);
  }
  return 0;
}
