#include "reeb/segmentation/metric.h"

#include <cmath>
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
  std::vector<double> w(ne);
  for (std::size_t i = 0; i < ne; ++i) {
    w[i] = length[i] / mean_len;
    if (concave[i] && mean_dk > 0) w[i] += params.omega0 * dk[i] / mean_dk;
  }
  return w;
}

geodesics::EdgeLength curvature_edge_length(const Mesh& mesh, const std::vector<double>& kappa,
                                            const CurvatureMetricParams& params) {
  auto w = std::make_shared<const std::vector<double>>(curvature_edge_weights(mesh, kappa, params));
  return [w](const Mesh& m, HalfedgeHandle h) { return (*w)[m.edge_handle(h).idx()]; };
}

}  // namespace reeb::segmentation
