#pragma once
/// \file
/// Generalized winding number (Jacobson et al. 2013): the sum of the signed
/// solid angles of the triangles seen from a point, over 4 pi. About 1 inside
/// a closed, outward-oriented surface, 0 outside, 1/2 on it; robust to holes
/// and self-intersections. Used to check that skeletons lie inside shapes.

#include <vector>

#include "reeb/mesh/mesh.h"

namespace reeb::skeleton {

/// Flat copy of a mesh's triangles for repeated queries.
struct TriangleSoup {
  std::vector<Vec3> a, b, c;  ///< corners of each face, in face orientation
};

/// Copies the faces of `mesh`. O(F).
TriangleSoup triangle_soup(const Mesh& mesh);

/// Winding number of `triangles` around `p` (Van Oosterom-Strackee solid
/// angles). O(F) per query.
double winding_number(const TriangleSoup& triangles, const Vec3& p);

}  // namespace reeb::skeleton
