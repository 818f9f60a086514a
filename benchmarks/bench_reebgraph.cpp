// bench_reebgraph: Reeb graph + every vertex's contour summaries (one field)
// from a given f, on generated tori of 10k to 2.5M triangles, single thread.
// Reports the median thread CPU time (and wall time), triangles per second, the fitted growth exponent
// and the graph's own memory in bytes per vertex.
//
//   bench_reebgraph [--max-triangles N] [--repeats R] [--noise A]
//
// f = height along a generic direction (+ noise of amplitude A times the
// edge length, which adds critical points: A = 0 gives the 4 of a torus).

// OpenMesh::PropertyT<Vec3d>::push_back value-initializes a VectorT that has
// no constructor; GCC flags it once it is inlined here (add_vertex).
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <random>
#include <string>
#include <vector>

#include "reeb/mesh/mesh.h"
#include "reeb/reebgraph/reeb_graph.h"
#include "bench_support.h"
#include "reeb/shapes/primitives.h"

using namespace reeb;
using namespace reeb::reebgraph;

namespace {

std::size_t graph_bytes(const ReebGraph& g) {
  std::size_t b = sizeof(ReebGraph);
  b += g.nodes.capacity() * sizeof(Node);
  for (auto& n : g.nodes) b += n.arcs.capacity() * sizeof(int);
  b += g.arcs.capacity() * sizeof(Arc);
  for (auto& a : g.arcs) b += a.vertices.capacity() * sizeof(int);
  b += (g.vertex_arc.capacity() + g.vertex_node.capacity() + g.contour_size.capacity() + g.face_chart.capacity() +
        g.vertex_chart.capacity()) *
       sizeof(int);
  b += g.contour_barycenter.capacity() * sizeof(Vec3) + g.contour_perimeter.capacity() * sizeof(double);
  for (auto& f : g.contour_field_sum) b += f.capacity() * sizeof(double);
  for (auto& a : g.chart_adjacency) b += a.capacity() * sizeof(int) + sizeof(a);
  return b;
}

}  // namespace

int main(int argc, char** argv) {
  std::size_t max_tri = 2600000;
  int repeats = 5;
  double noise = 0;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--max-triangles")) max_tri = std::strtoull(argv[i + 1], nullptr, 10);
    if (!std::strcmp(argv[i], "--repeats")) repeats = std::atoi(argv[i + 1]);
    if (!std::strcmp(argv[i], "--noise")) noise = std::atof(argv[i + 1]);
  }
  std::printf("# bench_reebgraph: tori, f = generic height%s, 1 field, charts on, single thread, median of %d\n",
              noise > 0 ? " + noise" : "", repeats);
  std::printf("%10s %10s %6s %6s %10s %10s %10s %12s %10s %10s\n", "triangles", "vertices", "nodes", "loops",
              "cpu_med_s", "cpu_min_s", "wall_med_s", "Mtri_per_s", "B/vertex", "exponent");
  double prev_t = 0, prev_n = 0;
  for (int nu = 100; 2.0 * nu * (nu * 0.5) <= double(max_tri) * 1.0001; nu *= 2) {
    const int nv = nu / 2;
    Mesh m = shapes::uv_torus(2.0, 0.7, nu, nv);
    const std::size_t nt = m.n_faces(), nvx = m.n_vertices();
    const Vec3 dir = Vec3(0.31, 0.52, 0.79).normalized();
    std::mt19937 rng(7);
    const double h = 2 * M_PI * 2.7 / nu;  // ~ edge length
    std::uniform_real_distribution<double> u(-noise * h, noise * h);
    std::vector<double> f(nvx), field(nvx);
    for (auto v : m.vertices()) {
      f[v.idx()] = dot(m.point(v), dir) + (noise > 0 ? u(rng) : 0.0);
      field[v.idx()] = std::sin(m.point(v)[0]);
    }
    ReebParams p;
    p.fields = {&field};
    std::vector<double> times, walls;
    std::size_t bytes = 0;
    int nodes = 0, loops = 0;
    for (int r = 0; r < repeats; ++r) {
      const double t0 = bench::wall_seconds(), c0 = bench::thread_cpu_seconds();
      ReebGraph g = compute_reeb_graph(m, f, p);
      times.push_back(bench::thread_cpu_seconds() - c0);
      walls.push_back(bench::wall_seconds() - t0);
      bytes = graph_bytes(g);
      nodes = int(g.nodes.size());
      loops = g.loops();
    }
    std::sort(times.begin(), times.end());
    std::sort(walls.begin(), walls.end());
    const double med = times[times.size() / 2];
    char expo[32] = "-";
    if (prev_t > 0) std::snprintf(expo, sizeof expo, "%.3f", std::log(med / prev_t) / std::log(double(nt) / prev_n));
    std::printf("%10zu %10zu %6d %6d %10.4f %10.4f %10.4f %12.3f %10.1f %10s\n", nt, nvx, nodes, loops, med,
                times.front(), walls[walls.size() / 2], nt / med / 1e6, double(bytes) / nvx, expo);
    std::fflush(stdout);
    prev_t = med;
    prev_n = double(nt);
  }
  return 0;
}
