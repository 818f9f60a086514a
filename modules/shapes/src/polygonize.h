#pragma once
// Internal: marching tetrahedra over a smooth union of primitives.

#include <array>
#include <vector>

#include "reeb/mesh/progress.h"
#include "sdf.h"

namespace reeb::shapes::detail {

struct PolygonizeResult {
  std::vector<Vec3> vertices;
  std::vector<std::array<int, 3>> faces;  ///< oriented outwards (counter-clockwise seen from outside)
  std::vector<int> face_part;             ///< part of the nearest primitive at the face centroid
};

/// Zero set of smooth_union(prims, blend) sampled on a cubic grid of spacing
/// `h` covering [lo, hi] (plus padding), each cube split into the six Kuhn
/// tetrahedra. Grid values are never zero and edge vertices sit at parameter
/// t in [0.05, 0.95] along their edge, so every triangle has positive area and
/// the result is a closed oriented 2-manifold (an isosurface of a PL function
/// on a simplicial complex). Only blocks near the surface are evaluated
/// (Lipschitz test) and only with the primitives that can reach them.
PolygonizeResult polygonize(const std::vector<Prim>& prims, double blend, Vec3 lo, Vec3 hi, double h,
                            const ProgressCallback& progress);

/// Smooth-union value and nearest part at p over all prims (slow path, for tests and skinning).
double field_value(const std::vector<Prim>& prims, double blend, const Vec3& p, int* nearest_part = nullptr);

}  // namespace reeb::shapes::detail
