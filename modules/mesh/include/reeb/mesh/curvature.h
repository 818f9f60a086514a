#pragma once
/// \file
/// Discrete curvature of triangle meshes (SPEC.md §1, thesis §4.2.1 Def. 70-72
/// and §6.2.2 eq. 6.1-6.3): Meyer et al. mixed Voronoi areas, cotangent mean
/// curvature signed by the outward normal, angle-defect Gaussian curvature,
/// principal curvatures and the curvature index of Koenderink and van Doorn.

#include <memory>
#include <vector>

#include "reeb/mesh/mesh.h"

namespace reeb {

/// Tunables of compute_curvature(). Defaults reproduce the thesis (no smoothing:
/// §6.2.2 filters the contour measure g instead, with an FFT low-pass).
struct CurvatureParams {
  /// Laplacian passes applied to H and K before k1, k2 and the curvature index
  /// are derived (each pass: x <- (1-w) x + w * area-weighted mean of the neighbours).
  int smoothing_passes = 0;
  /// Weight w of one smoothing pass, in (0, 1].
  double smoothing_weight = 0.5;
  /// Orient each connected component outward (sign of its enclosed volume) before
  /// signing H, so that convex regions are positive whatever the file's orientation.
  bool orient_outward = true;
  /// false: |H| is the norm of the mean-curvature normal (thesis eq. 4.20) and the
  /// vertex normal only gives its sign; true: H is the projection of the
  /// mean-curvature normal on the vertex normal (smoother across inflections).
  bool project_on_normal = false;
  /// Cotangents are clamped to [-max_cotangent, max_cotangent] (an angle of about
  /// 1 degree) so that needle and zero-area triangles cannot blow up H.
  double max_cotangent = 57.29;
};

/// Per-vertex curvature quantities as flat arrays (#V each, vertex index order).
struct Curvature {
  std::vector<double> mean;          ///< signed mean curvature H (> 0 on convex regions)
  std::vector<double> gaussian;      ///< Gaussian curvature K (angle defect per unit mixed area)
  std::vector<double> mixed_area;    ///< Meyer et al. mixed Voronoi area (sums to the surface area)
  std::vector<double> k1;            ///< maximal principal curvature H + sqrt(max(H^2 - K, 0))
  std::vector<double> k2;            ///< minimal principal curvature H - sqrt(max(H^2 - K, 0))
  std::vector<double> index;         ///< curvature index (2/pi) atan(H / sqrt(H^2 - K)) in [-1, 1]
  std::vector<double> angle_defect;  ///< 2 pi (pi on boundary vertices) minus the sum of incident angles
  int filled_vertices = 0;           ///< boundary / zero-area vertices given their neighbours' mean H and K
};

/// Computes every curvature quantity of `mesh` without modifying it.
///
/// Per face (one pass, flat arrays): corner angles (robust atan2; a zero-length
/// edge gives the limit angles 0, pi/2, pi/2), clamped cotangents, Meyer et al.
/// mixed areas (Voronoi area for non-obtuse triangles, area/2 at an obtuse corner,
/// area/4 at the other two), the cotangent Laplacian of the positions and the
/// area-weighted vertex normal. H = -(Laplacian . n)/(4A) signed (see
/// CurvatureParams::project_on_normal), K = angle_defect / A.
/// Boundary vertices and vertices whose mixed area vanishes (only degenerate
/// faces around them) take the mean H and K of their valid neighbours (0 when
/// there are none). k1, k2 clamp H^2 - K at 0; the curvature index is +-1 at
/// umbilics (H^2 = K, H != 0) and 0 where H = K = 0 (thesis eq. 6.1 with the
/// limit value at umbilics). Never produces NaN or infinity on finite input.
/// Isolated vertices get 0 everywhere.
/// Complexity O(V + F). Thesis §4.2.1 (Def. 70-72) and §6.2.2 (eq. 6.1-6.3).
/// Throws InvalidInputError on non-finite coordinates or bad parameters.
Curvature curvature(const Mesh& mesh, const CurvatureParams& params = {});

/// Computes curvature(mesh, params) and publishes it on the mesh:
/// attr::mean_curvature, attr::gaussian_curvature, attr::mixed_area, attr::k1,
/// attr::k2, attr::curvature_index (all VertexAttribute<double>).
/// Complexity O(V + F). Thesis §4.2.1 and §6.2.2.
void compute_curvature(Mesh& mesh, const CurvatureParams& params = {});

/// compute_curvature() in three steps, so that the computation can run on
/// another thread while this one works on the same mesh (the skeleton
/// pipeline overlaps it with the Morse stage). The constructor reads the
/// faces and checks the input (throws as compute_curvature does); run()
/// computes, reading only the mesh's positions (through the array of
/// Mesh::points()) and, for boundary or degenerate vertices, its edges:
/// meanwhile others may read the mesh or add and write properties other than
/// the positions and the connectivity, which must not change. publish() runs
/// run() if it has not run yet, then publishes as compute_curvature does; call
/// it on the mesh the job was made for, after run() has returned.
/// Same results as compute_curvature, bit for bit.
class CurvatureJob {
 public:
  explicit CurvatureJob(const Mesh& mesh, const CurvatureParams& params = {});
  ~CurvatureJob();
  CurvatureJob(const CurvatureJob&) = delete;
  CurvatureJob& operator=(const CurvatureJob&) = delete;
  void run();
  void publish(Mesh& mesh);

 private:
  struct State;
  std::unique_ptr<State> state_;
};

/// Raw angle defect of every vertex (#V): 2 pi minus the sum of the incident
/// triangle angles, pi minus that sum on boundary vertices, 0 on isolated
/// vertices. By the discrete Gauss-Bonnet theorem the sum over a mesh equals
/// 2 pi chi (chi = V - E + F, isolated vertices excluded). Reads positions
/// only. O(V + F). Thesis §4.2.1 Def. 71 (numerator of eq. 4.21).
std::vector<double> angle_defects(const Mesh& mesh);

/// Sum of angle_defects(mesh), accumulated with compensated (Kahan) summation.
double total_angle_defect(const Mesh& mesh);

}  // namespace reeb
