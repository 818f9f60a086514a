#include <cmath>
#include <string>

#include "reeb/mesh/big_vector.h"
#include "reeb/mesh/errors.h"
#include "reeb/morse/morse.h"

namespace reeb::morse {

CriticalPoints classify_critical(const geodesics::GeodesicSolver& adj, const std::vector<double>& f) {
  const int nv = adj.num_vertices();
  if (static_cast<int>(f.size()) != nv)
    throw InvalidInputError("classify_critical: function has " + std::to_string(f.size()) +
                            " values for " + std::to_string(nv) + " vertices");
  for (int v = 0; v < nv; ++v)
    if (!std::isfinite(f[v]))
      throw InvalidInputError("classify_critical: value of vertex " + std::to_string(v) + " is not finite");
  CriticalPoints cp;
  detail::assign_huge(cp.type, nv, CriticalType::regular);
  detail::assign_huge(cp.multiplicity, nv, 0);
  for (int v = 0; v < nv; ++v) {
    const int b = adj.begin(v), e = adj.end(v);
    const int deg = e - b;
    if (deg == 0) continue;
    int lower = 0, lower_edges = 0;
    for (int k = b; k < e; ++k) {
      const int n = adj.neighbor(k);
      const bool lo = below(f, n, v);
      lower += lo;
      // Link edge between consecutive neighbours (the face on the left of slot k).
      const int kn = k + 1 < e ? k + 1 : b;
      const int m = adj.neighbor(kn);
      if (adj.left_vertex(k) == m && m != n) {
        if (lo && below(f, m, v)) ++lower_edges;
      }
    }
    if (lower == 0) {
      cp.type[v] = CriticalType::minimum;
      ++cp.minima;
    } else if (lower == deg) {
      cp.type[v] = CriticalType::maximum;
      ++cp.maxima;
    } else {
      // The lower (upper) link is a forest of paths when it is not the whole ring.
      const int lower_components = lower - lower_edges;
      if (lower_components >= 2) {
        cp.type[v] = CriticalType::saddle;
        cp.multiplicity[v] = lower_components - 1;
        cp.saddles += lower_components - 1;
      }
    }
  }
  return cp;
}

CriticalPoints classify_critical(const Mesh& mesh, const std::vector<double>& f) {
  if (f.size() != mesh.n_vertices())
    throw InvalidInputError("classify_critical: function has " + std::to_string(f.size()) +
                            " values for " + std::to_string(mesh.n_vertices()) + " vertices");
  geodesics::GeodesicParams gp;
  gp.method = geodesics::Method::dijkstra;
  geodesics::GeodesicSolver adj(mesh, gp);
  return classify_critical(adj, f);
}

}  // namespace reeb::morse
