#pragma once
/// \file
/// Curvature index at the scale of the noise (beyond the thesis, §6.2.2 and
/// §6.3.3): the thesis computes the curvature index on the one-ring of every
/// vertex. When the vertices are moved by noise comparable to the edge length
/// (the issue's ±0.5 % of the diagonal is 0.7 mean edges on the generated
/// characters), that estimate is dominated by the noise: the contour mean g
/// shrinks towards 0, and whether a minimum of g_hat is negative (the thesis
/// criterion) then depends on the noise draw rather than on the shape.

#include <vector>

#include "reeb/mesh/mesh.h"

namespace reeb::skeleton {

/// Curvature index (eq. 6.1-6.3, reeb::curvature) of a copy of `mesh` whose
/// positions went through `passes` Taubin lambda|mu pairs (lambda = 0.5,
/// mu = -0.53, uniform umbrella weights: a low-pass on the surface that keeps
/// its size). `mesh` is not modified. passes = 0 gives the curvature index of
/// `mesh` itself. Returns #V values in vertex index order (isolated vertices 0).
/// Complexity O(passes (V + E)) plus one copy of the mesh.
/// Throws InvalidInputError when passes < 0 or on non-finite coordinates.
std::vector<double> denoised_curvature_index(const Mesh& mesh, int passes);

}  // namespace reeb::skeleton
