#pragma once
/// \file
/// The curvature-weighted edge metric of thesis §8.2.2 (eq. 8.1, after Katz
/// and Tal 2003), used to build the segmentation's Morse function f_δκ.

#include <vector>

#include "reeb/geodesics/geodesics.h"
#include "reeb/mesh/mesh.h"

namespace reeb::segmentation {

/// Parameters of the curvature-weighted metric.
struct CurvatureMetricParams {
  double omega0 = 0.05;  ///< ω0 of eq. 8.1: weight of the curvature term on concave edges (thesis: 0.05)
};

/// Per-edge lengths of eq. 8.1, indexed by edge index:
///   m(e) = d(v1, v2) / ē + ω |κ_I(v1) - κ_I(v2)| / mean|Δκ_I|,
/// with ω = ω0 when κ_I(v1) < 0 and κ_I(v2) < 0 (both ends concave), 0 otherwise;
/// ē is the mean edge length and mean|Δκ_I| the mean curvature-index difference
/// over the edges (the term is dropped when that mean is 0). Each m(e) is
/// rounded to a multiple of 2^-24 and perturbed by less than 2^-24 by a hash
/// of the edge index (change < 1.2e-7 of the mean edge): path sums are exact
/// (40 fractional bits), so a rigidly moved copy of the mesh gets the same
/// geodesic distances, and ties between paths are broken by the edge indices
/// (simulation of simplicity) instead of by coordinate rounding.
/// `curvature_index` has #V entries (e.g. attr::curvature_index). Throws
/// InvalidInputError on a size mismatch, a non-finite value, ω0 < 0 or a mesh
/// whose edges all have zero length. O(E).
std::vector<double> curvature_edge_weights(const Mesh& mesh, const std::vector<double>& curvature_index,
                                           const CurvatureMetricParams& params = {});

/// The same metric as a geodesics::EdgeLength hook (for GeodesicParams::edge_length
/// and morse::MorseParams::initial_edge_length): the weights are computed once and
/// looked up by edge index. The mesh must not change while the hook is used.
geodesics::EdgeLength curvature_edge_length(const Mesh& mesh, const std::vector<double>& curvature_index,
                                            const CurvatureMetricParams& params = {});

}  // namespace reeb::segmentation
