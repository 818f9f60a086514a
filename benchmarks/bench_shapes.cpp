// Generation time and triangle count per resolution for reeb::shapes
// (issue 3 item 5). Plain std::chrono harness; prints a Markdown table.
//   bench_shapes            the default sweep (up to ~1M triangles)
//   bench_shapes --full     adds the 2M-4M triangle rows
// Wall time depends on machine load; CPU time (std::clock) is the process's own.

#include <chrono>
#include <cstdio>
#include <ctime>
#include <string>
#include <vector>

#include "reeb/shapes/shapes.h"

using namespace reeb::shapes;

int main(int argc, char** argv) {
  bool full = argc > 1 && std::string(argv[1]) == "--full";
  struct Row {
    Kind kind;
    std::vector<int> resolutions;
  };
  std::vector<Row> rows = {
      {Kind::sphere, {6, 16, 64, 128, 192}},
      {Kind::ellipsoid, {8, 64, 265}},
      {Kind::torus, {10, 32, 128}},
      {Kind::genus, {96, 192}},
      {Kind::star, {70, 140, 280}},
      {Kind::hand, {114, 228, 456}},
      {Kind::humanoid, {91, 182, 364, 560}},
      {Kind::quadruped, {116, 232, 464}},
  };
  if (full) {
    rows[0].resolutions.push_back(270);
    rows[0].resolutions.push_back(380);
    rows[6].resolutions.push_back(800);
  }
  std::printf("| kind | resolution | vertices | triangles | triangles / N^2 | wall s | CPU s |\n");
  std::printf("|---|---:|---:|---:|---:|---:|---:|\n");
  for (const Row& row : rows)
    for (int n : row.resolutions) {
      ShapeParams p;
      p.kind = row.kind;
      p.resolution = n;
      p.genus = 5;
      auto w0 = std::chrono::steady_clock::now();
      std::clock_t c0 = std::clock();
      Shape s = generate_shape(p);
      double cpu = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
      double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
      std::printf("| %s%s | %d | %zu | %zu | %.1f | %.2f | %.2f |\n", kind_name(row.kind).c_str(),
                  row.kind == Kind::genus ? " (g=5)" : "", n, s.mesh.n_vertices(), s.mesh.n_faces(),
                  static_cast<double>(s.mesh.n_faces()) / (static_cast<double>(n) * n), wall, cpu);
      std::fflush(stdout);
    }
  return 0;
}
