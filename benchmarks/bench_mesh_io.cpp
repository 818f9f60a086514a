// bench_mesh_io: CPU time and peak memory of load_mesh (OFF text, binary PLY,
// .om), validate_mesh and save_mesh on tori of growing size, up to 4M
// triangles.
//   bench_mesh_io [--small]
// Files are written to a temporary folder and removed afterwards.

// GCC 12 flags OpenMesh's default-constructed VectorT in PropertyT::push_back (a false positive in a system header).
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <sys/resource.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <string>
#include <vector>

#include "reeb/mesh/io.h"
#include "bench_support.h"
#include "reeb/mesh/validate.h"

using namespace reeb;
namespace fs = std::filesystem;

namespace {

/// n x n torus written straight to an OFF file (2 n^2 triangles).
void write_torus_off(const std::string& path, int n) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) return;
  std::fprintf(f, "OFF\n%d %d 0\n", n * n, 2 * n * n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const double u = 2 * M_PI * i / n, v = 2 * M_PI * j / n;
      std::fprintf(f, "%.9g %.9g %.9g\n", (2 + 0.5 * std::cos(v)) * std::cos(u), (2 + 0.5 * std::cos(v)) * std::sin(u),
                   0.5 * std::sin(v));
    }
  auto id = [n](int i, int j) { return ((i + n) % n) * n + (j + n) % n; };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      std::fprintf(f, "3 %d %d %d\n3 %d %d %d\n", id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j), id(i + 1, j + 1),
                   id(i, j + 1));
  std::fclose(f);
}

}  // namespace

int main(int argc, char** argv) {
  const bool small = argc > 1 && std::strcmp(argv[1], "--small") == 0;
  std::vector<int> sizes = {250, 500, 1000, 1415};
  if (small) sizes = {100, 250};
  const fs::path dir = fs::temp_directory_path() / ("reeb_bench_mesh_io_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::printf("%10s %10s %9s %10s %10s %10s %10s %10s %10s %8s\n", "triangles", "vertices", "off_MB", "load_off_s",
              "validate_s", "save_ply_s", "load_ply_s", "save_om_s", "load_om_s", "peak_MB");
  for (int n : sizes) {
    const std::string off = (dir / "torus.off").string(), ply = (dir / "torus.ply").string(),
                      om = (dir / "torus.om").string();
    write_torus_off(off, n);
    const double off_mb = static_cast<double>(fs::file_size(off)) / 1e6;
    double t = reeb::bench::process_cpu_seconds();
    Mesh m = load_mesh(off);
    const double t_load = reeb::bench::process_cpu_seconds() - t;
    t = reeb::bench::process_cpu_seconds();
    const ValidationReport v = validate_mesh(m);
    const double t_validate = reeb::bench::process_cpu_seconds() - t;
    t = reeb::bench::process_cpu_seconds();
    save_mesh(m, ply);
    const double t_save_ply = reeb::bench::process_cpu_seconds() - t;
    t = reeb::bench::process_cpu_seconds();
    Mesh p = load_mesh(ply);
    const double t_load_ply = reeb::bench::process_cpu_seconds() - t;
    t = reeb::bench::process_cpu_seconds();
    save_mesh(m, om);
    const double t_save_om = reeb::bench::process_cpu_seconds() - t;
    t = reeb::bench::process_cpu_seconds();
    Mesh o = load_mesh(om);
    const double t_load_om = reeb::bench::process_cpu_seconds() - t;
    if (v.genus != 1 || p.n_faces() != m.n_faces() || o.n_faces() != m.n_faces())
      std::fprintf(stderr, "bench_mesh_io: unexpected result at n = %d\n", n);
    std::printf("%10zu %10zu %9.1f %10.2f %10.2f %10.2f %10.2f %10.2f %10.2f %8.0f\n", m.n_faces(), m.n_vertices(),
                off_mb, t_load, t_validate, t_save_ply, t_load_ply, t_save_om, t_load_om, reeb::bench::peak_rss_mb());
    std::fflush(stdout);
  }
  fs::remove_all(dir);
  return 0;
}
