#include "reeb/skeleton/denoise.h"

#include <string>

#include "reeb/mesh/curvature.h"
#include "reeb/mesh/errors.h"

namespace reeb::skeleton {

std::vector<double> denoised_curvature_index(const Mesh& mesh, int passes) {
  if (passes < 0)
    throw InvalidInputError("denoised_curvature_index: passes must be >= 0 (got " + std::to_string(passes) + ")");
  if (passes == 0) return curvature(mesh).index;
  const std::size_t nv = mesh.n_vertices();
  // Flat neighbour lists (CSR) and positions, copied out of OpenMesh once.
  std::vector<int> start(nv + 1, 0), nb;
  nb.reserve(2 * mesh.n_edges());
  std::vector<Vec3> x(nv), y(nv);
  for (auto v : mesh.vertices()) {
    x[v.idx()] = mesh.point(v);
    for (auto w : mesh.vv_range(v)) nb.push_back(w.idx());
    start[v.idx() + 1] = static_cast<int>(nb.size());
  }
  for (int pass = 0; pass < 2 * passes; ++pass) {
    const double lambda = pass % 2 == 0 ? 0.5 : -0.53;
    for (std::size_t v = 0; v < nv; ++v) {
      const int b = start[v], e = start[v + 1];
      if (b == e) {
        y[v] = x[v];
        continue;
      }
      Vec3 c(0, 0, 0);
      for (int k = b; k < e; ++k) c += x[nb[k]];
      y[v] = x[v] + lambda * (c / static_cast<double>(e - b) - x[v]);
    }
    x.swap(y);
  }
  Mesh copy = mesh;
  for (auto v : copy.vertices()) copy.set_point(v, x[v.idx()]);
  return curvature(copy).index;
}

}  // namespace reeb::skeleton
