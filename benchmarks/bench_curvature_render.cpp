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
#include "bench_support.h"
#include "reeb/shapes/primitives.h"

namespace {

void run(const std::string& name, const reeb::Mesh& mesh) {
  double t0 = reeb::bench::process_cpu_seconds();
  const reeb::Curvature c = reeb::curvature(mesh);
  const double t_curv = reeb::bench::process_cpu_seconds() - t0;
  reeb::render::RenderParams rp;
  rp.vertex_colors = reeb::render::colors_from_scalar(c.index, -1, 1, true);
  t0 = reeb::bench::process_cpu_seconds();
  const reeb::render::Image img = reeb::render::render(mesh, rp);
  const double t_render = reeb::bench::process_cpu_seconds() - t0;
  std::printf("%-28s %9zu %9zu   curvature %7.3f s   render 800x800 (2x2 AA) %7.3f s   (CPU time)   peak %7.1f MB\n", name.c_str(),
              mesh.n_vertices(), mesh.n_faces(), t_curv, t_render, reeb::bench::peak_rss_mb());
  (void)img;
}

}  // namespace

int main(int argc, char** argv) {
  namespace fs = std::filesystem;
  const std::string data = argc > 1 ? argv[1] : "../shared/data";
  std::printf("%-28s %9s %9s\n", "mesh", "vertices", "faces");
  for (int level : {5, 6, 7, 8}) run("icosphere level " + std::to_string(level), reeb::shapes::icosphere(level));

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
