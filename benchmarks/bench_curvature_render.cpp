// Timing of reeb::curvature and reeb::render::render on icospheres of growing
// size (up to 1.3M triangles) and on the shared meshes, plus the largest
// Gauss-Bonnet error over the closed shared meshes.
//   bench_curvature_render [DATA_DIR]   (default ../shared/data)
#include <sys/resource.h>

#include <algorithm>
#include <array>
#include <ctime>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <unordered_map>
#include <vector>

#include "reeb/mesh/curvature.h"
#include "reeb/mesh/io.h"
#include "reeb/render/render.h"

namespace {

// Process CPU time: the machine is shared, so wall time says little.
double now() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

double peak_mb() {
  rusage r{};
  getrusage(RUSAGE_SELF, &r);
  return r.ru_maxrss / 1024.0;
}

reeb::Mesh icosphere(int levels) {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<reeb::Vec3> pts = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                                 {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  std::vector<std::array<int, 3>> tris = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},  {0, 7, 10}, {0, 10, 11},
                                          {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                          {3, 9, 4},  {3, 4, 2},  {3, 2, 6},  {3, 6, 8},  {3, 8, 9},
                                          {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},  {9, 8, 1}};
  for (auto& p : pts) p.normalize();
  for (int l = 0; l < levels; ++l) {
    std::unordered_map<long long, int> mid;
    auto midpoint = [&](int a, int b) {
      const long long key = static_cast<long long>(std::min(a, b)) << 32 | std::max(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      pts.push_back((pts[a] + pts[b]).normalized());
      return mid[key] = static_cast<int>(pts.size()) - 1;
    };
    std::vector<std::array<int, 3>> next;
    next.reserve(tris.size() * 4);
    for (auto& f : tris) {
      int a = midpoint(f[0], f[1]), b = midpoint(f[1], f[2]), c = midpoint(f[2], f[0]);
      next.push_back({f[0], a, c});
      next.push_back({f[1], b, a});
      next.push_back({f[2], c, b});
      next.push_back({a, b, c});
    }
    tris.swap(next);
  }
  reeb::Mesh m;
  m.reserve(pts.size(), pts.size() + tris.size(), tris.size());
  for (auto& p : pts) m.add_vertex(p);
  for (auto& f : tris) m.add_face(reeb::VertexHandle(f[0]), reeb::VertexHandle(f[1]), reeb::VertexHandle(f[2]));
  return m;
}

void run(const std::string& name, const reeb::Mesh& mesh) {
  double t0 = now();
  const reeb::Curvature c = reeb::curvature(mesh);
  const double t_curv = now() - t0;
  reeb::render::RenderParams rp;
  rp.vertex_colors = reeb::render::colors_from_scalar(c.index, -1, 1, true);
  t0 = now();
  const reeb::render::Image img = reeb::render::render(mesh, rp);
  const double t_render = now() - t0;
  std::printf("%-28s %9zu %9zu   curvature %7.3f s   render 800x800 (2x2 AA) %7.3f s   (CPU time)   peak %7.1f MB\n", name.c_str(),
              mesh.n_vertices(), mesh.n_faces(), t_curv, t_render, peak_mb());
  (void)img;
}

}  // namespace

int main(int argc, char** argv) {
  namespace fs = std::filesystem;
  const std::string data = argc > 1 ? argv[1] : "../shared/data";
  std::printf("%-28s %9s %9s\n", "mesh", "vertices", "faces");
  for (int level : {5, 6, 7, 8}) run("icosphere level " + std::to_string(level), icosphere(level));

  std::vector<std::string> files;
  for (const char* sub : {"/cgal", "/psb/off"})
    if (fs::is_directory(data + sub))
      for (const auto& e : fs::directory_iterator(data + sub))
        if (e.path().extension() == ".off") files.push_back(e.path().string());
  std::sort(files.begin(), files.end());
  double worst = 0;
  std::string worst_file;
  int closed = 0;
  for (const auto& f : files) {
    reeb::Mesh m = reeb::load_mesh(f);
    bool is_closed = true;
    for (auto v : m.vertices()) is_closed = is_closed && !m.is_boundary(v);
    if (!is_closed) continue;
    ++closed;
    const double chi = double(m.n_vertices()) - double(m.n_edges()) + double(m.n_faces());
    const double err = std::abs(reeb::total_angle_defect(m) - 2 * M_PI * chi);
    if (err > worst) {
      worst = err;
      worst_file = f;
    }
    if (f.find("/cgal/") != std::string::npos) run(fs::path(f).filename().string(), m);
  }
  std::printf("Gauss-Bonnet: %d closed meshes, largest |sum of angle defects - 2 pi chi| = %.3g (%s)\n", closed, worst,
              worst_file.c_str());
  return 0;
}
