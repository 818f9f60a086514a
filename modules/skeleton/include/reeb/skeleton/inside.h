#pragma once
/// \file
/// Keeping a skeleton inside its shape. Contour barycenters (thesis §6.2.1)
/// leave the solid wherever a contour is far from convex: the hollow of a cup
/// or a spool, the inside of a bent thin handle, a figure-eight contour whose
/// barycenter falls between its two lobes. `keep_inside` moves every joint and
/// polyline point that lies outside a closed surface to the middle of the
/// local thickness next to it; points already inside are left untouched.
///
/// `SurfaceIndex` is the spatial index it uses: a uniform grid over the
/// triangles, with winding-number inside tests (signed ray crossings) and ray
/// casts.

#include <array>
#include <cstdint>
#include <limits>
#include <vector>

#include "reeb/mesh/mesh.h"
#include "reeb/skeleton/skeleton.h"

namespace reeb::skeleton {

/// Uniform grid over the triangles of a closed mesh (about one cell per
/// triangle, each triangle listed in every cell its bounding box touches).
/// Queries are const but not thread-safe (they share a visit stamp). The index
/// reads the mesh's point array: it must not outlive `mesh` nor see it edited.
class SurfaceIndex {
 public:
  /// Indexes the non-deleted faces of `mesh`. O(F) time and memory for
  /// well-shaped meshes. Throws InvalidInputError when the mesh has no face.
  explicit SurfaceIndex(const Mesh& mesh);
  SurfaceIndex(Mesh&&) = delete;  ///< the index would outlive a temporary mesh

  /// What the index reads from a mesh besides its point array: the corner vertex indices of the
  /// non-deleted faces and the bounding box of the non-deleted vertices.
  struct Faces {
    const Vec3* points = nullptr;                   ///< the mesh's point array
    std::vector<std::array<int, 3>> triangles;      ///< one per non-deleted face
    Vec3 lo{0, 0, 0}, hi{0, 0, 0};                  ///< bounding box of the non-deleted vertices
  };
  /// Gathers Faces from `mesh` (O(V + F), on the calling thread). Throws InvalidInputError when the
  /// mesh has no face.
  static Faces gather(const Mesh& mesh);
  /// Builds the index from gathered faces, reading nothing of the mesh but its point array, so it may
  /// run on another thread while the mesh gets new properties (its positions and connectivity must not
  /// change). SurfaceIndex(mesh) is SurfaceIndex(gather(mesh)), bit for bit. Throws InvalidInputError
  /// when there is no triangle.
  explicit SurfaceIndex(Faces faces);

  /// Result of a ray or segment query.
  struct Crossings {
    int count = 0;            ///< surface crossings (each triangle counted once)
    int winding = 0;          ///< signed crossings: +1 per exit from the solid, -1 per entry
    bool degenerate = false;  ///< a hit was within 1e-9 (barycentric) of an edge: the count may be off
    bool origin_on_surface = false;  ///< the start point lies on a triangle (within 1e-12 diagonals)
  };

  /// Triangles crossed by the segment a -> b (a itself excluded).
  Crossings crossings(const Vec3& a, const Vec3& b) const;

  /// True when `p` is strictly inside the closed surface: its winding number
  /// (below) is positive. Unlike the parity of the crossings, this reads a
  /// pocket where a self-intersecting surface folds through itself (winding
  /// number -1 or 0, odd or even) as outside, as the generalized winding
  /// number of winding_number.h does. Cost: the cells along one ray,
  /// O(F^(1/3)) for well-shaped meshes.
  bool inside(const Vec3& p) const { return side(p) > 0; }

  /// +1 inside (winding number > 0), -1 outside, 0 on the surface (within
  /// 1e-12 diagonals of a triangle).
  int side(const Vec3& p) const;

  /// Winding number of the surface around `p`: the signed crossings of a ray
  /// to outside the grid (exits minus entries, the orientation read from the
  /// sign of the enclosed volume, so 1 inside a simple closed surface either
  /// way it is oriented), retried in other directions when a ray grazes an
  /// edge (median of three when every direction grazes). 0, with
  /// *on_surface set, when `p` lies on a triangle.
  int winding(const Vec3& p, bool* on_surface = nullptr) const;

  /// Most hits first_hits reports.
  static constexpr int kMaxHits = 4;

  /// The first k (at most kMaxHits) surface crossings along the ray origin +
  /// t dir (unit `dir`), t > 0, in increasing t, hits closer than 1e-9
  /// diagonals merged (a ray through an edge). Returns how many were found and
  /// fills t_out[0..k-1] (infinity past them); 0 when the first hit lies
  /// beyond `max_first` (the walk stops there).
  int first_hits(const Vec3& origin, const Vec3& dir, int k, double* t_out,
                 double max_first = std::numeric_limits<double>::infinity()) const;

  /// first_hits with k = 2.
  int first_two_hits(const Vec3& origin, const Vec3& dir, double& t_first, double& t_second,
                     double max_first = std::numeric_limits<double>::infinity()) const {
    double t[2];
    const int n = first_hits(origin, dir, 2, t, max_first);
    t_first = t[0];
    t_second = t[1];
    return n;
  }

  /// Bounding-box diagonal of the indexed triangles.
  double diagonal() const { return (hi_ - lo_).norm(); }

 private:
  template <class Visit>
  void traverse(const Vec3& origin, const Vec3& dir, double t_max, Visit&& visit) const;
  // Tests every triangle along the ray once: on_hit(hit, t, grazing); stops
  // after a cell when done(t_exit) says so.
  template <class OnHit, class Done>
  void walk(const Vec3& origin, const Vec3& dir, double t_max, OnHit&& on_hit, Done&& done) const;
  int cell_index(int x, int y, int z) const { return (z * dims_[1] + y) * dims_[0] + x; }
  int clamp_cell(double coordinate, int axis) const;
  Crossings ray_crossings(const Vec3& origin, const Vec3& dir, double t_max) const;

  const Vec3* pos_ = nullptr;          // the mesh's points
  int orientation_ = 1;                // +1 when the faces face outward (positive enclosed volume)
  std::vector<std::array<int, 3>> tri_;  // corner vertex indices of each triangle
  std::vector<int> cell_start_, cell_tri_;  // CSR: triangles of each cell
  Vec3 lo_, hi_, cell_;
  int dims_[3] = {1, 1, 1};
  mutable std::vector<std::uint32_t> stamp_;
  mutable std::uint32_t query_ = 0;
};

/// What keep_inside did.
struct InsideRepair {
  int joints_moved = 0;   ///< joints that were outside and now lie inside
  int points_moved = 0;   ///< interior polyline points likewise (a polyline's ends are its joints and follow them)
  int unresolved = 0;     ///< outside points for which no inside position was found (left as they were)
};

/// Moves every joint position and bone polyline point of `skeleton` that lies
/// outside the closed surface `mesh` to the middle of the local thickness next
/// to it: of 14 ray directions (to the faces and corners of a cube) the one
/// that enters the solid soonest, halfway between where it enters and where it
/// leaves (the next direction when that midpoint fails the inside test).
/// Points inside are untouched, so shapes whose contour barycenters stay
/// inside keep the thesis' skeleton exactly. Inside tests along a polyline
/// follow the crossings of its consecutive segments (a fresh ray only where a
/// segment grazes an edge), so the cost is one ray per joint and per bone plus
/// the cells along the polylines, plus 14 rays per moved point. `mesh` must be
/// closed (the pipeline passes its capped copy).
InsideRepair keep_inside(const Mesh& mesh, ControlSkeleton& skeleton);

/// keep_inside with an index of the closed surface built beforehand (the pipeline builds it on a
/// second thread); same result as keep_inside(mesh, skeleton) with SurfaceIndex(mesh).
InsideRepair keep_inside(const SurfaceIndex& index, ControlSkeleton& skeleton);

}  // namespace reeb::skeleton
