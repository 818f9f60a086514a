#include "reeb/segmentation/metric.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <string>

#include "reeb/mesh/errors.h"

namespace reeb::segmentation {

std::vector<double> curvature_edge_weights(const Mesh& mesh, const std::vector<double>& kappa,
                                           const CurvatureMetricParams& params) {
  if (kappa.size() != mesh.n_vertices())
    throw InvalidInputError("curvature metric: " + std::to_string(kappa.size()) +
                            " curvature-index values for " + std::to_string(mesh.n_vertices()) + " vertices");
  if (!(params.omega0 >= 0) || !std::isfinite(params.omega0))
    throw InvalidInputError("curvature metric: omega0 must be a finite value >= 0");
  for (double k : kappa)
    if (!std::isfinite(k)) throw InvalidInputError("curvature metric: non-finite curvature index");
  const std::size_t ne = mesh.n_edges();
  std::vector<double> length(ne, 0.0), dk(ne, 0.0);
  std::vector<char> concave(ne, 0);
  double sum_len = 0, sum_dk = 0;
  for (auto e : mesh.edges()) {
    auto h = mesh.halfedge_handle(e, 0);
    const int a = mesh.from_vertex_handle(h).idx(), b = mesh.to_vertex_handle(h).idx();
    const double len = (mesh.point(VertexHandle(a)) - mesh.point(VertexHandle(b))).norm();
    if (!std::isfinite(len)) throw InvalidInputError("curvature metric: non-finite vertex coordinates");
    length[e.idx()] = len;
    dk[e.idx()] = std::abs(kappa[a] - kappa[b]);
    concave[e.idx()] = kappa[a] < 0 && kappa[b] < 0;
    sum_len += len;
    sum_dk += dk[e.idx()];
  }
  if (ne == 0 || !(sum_len > 0)) throw InvalidInputError("curvature metric: the mesh has no edge of non-zero length");
  const double mean_len = sum_len / ne;
  const double mean_dk = sum_dk / ne;
  // Weights are rounded to multiples of 2^-24 (6e-8 of the mean edge) plus a
  // perturbation of at most 2^-24 that depends only on the edge index (a
  // multiplicative hash, in units of 2^-40). The values then have 40
  // fractional bits, so sums along Dijkstra paths are exact (while a path stays
  // below 2^12 mean edges): a rigid copy of the mesh gets the same f_I bit for
  // bit (the coordinates' rounding no longer decides ties), and the index
  // perturbation makes distances along different paths generically distinct,
  // so symmetric meshes get simple saddles (simulation of simplicity) instead
  // of exact ties.
  constexpr double grid = 16777216.0;  // 2^24
  constexpr double fine = 1099511627776.0;  // 2^40
  std::vector<double> w(ne);
  for (std::size_t i = 0; i < ne; ++i) {
    double x = length[i] / mean_len;
    if (concave[i] && mean_dk > 0) x += params.omega0 * dk[i] / mean_dk;
    if (!(x > 0)) {
      w[i] = 0;
      continue;
    }
    const std::uint32_t h = static_cast<std::uint32_t>(i) * 2654435761u;
    w[i] = std::max(std::round(x * grid), 1.0) / grid + static_cast<double>(h >> 16) / fine;
  }
  return w;
}

geodesics::EdgeLength curvature_edge_length(const Mesh& mesh, const std::vector<double>& kappa,
                                            const CurvatureMetricParams& params) {
  auto w = std::make_shared<const std::vector<double>>(curvature_edge_weights(mesh, kappa, params));
  return [w](const Mesh& m, HalfedgeHandle h) { return (*w)[m.edge_handle(h).idx()]; };
}

}  // namespace reeb::segmentation
