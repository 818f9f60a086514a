#pragma once
// Test helpers for the Reeb graph: a brute-force oracle (Algorithm 3 written
// plainly, SPEC.md §4 contours built explicitly from the sweep order),
// generated surfaces of any genus, functions, and structural checks.

#include <array>
#include <map>
#include <random>
#include <set>
#include <vector>

#include "reeb/mesh/mesh.h"

namespace reeb::test {

/// A closed surface of genus g: the boundary of a voxel plate with g square
/// holes, each voxel face split into s x s quads (two triangles each), and the
/// vertices jittered by `jitter` (fraction of a voxel) with `seed`.
Mesh genus_plate(int g, int s = 2, double jitter = 0.1, unsigned seed = 1);

/// Two components: icosphere(1) at the origin and a torus (R 2, r 0.5, 12 x 8) at x = 5.
Mesh sphere_and_torus();

/// f = height along a random direction (seed) plus a tiny random term: injective in practice.
std::vector<double> random_height(const Mesh& mesh, unsigned seed);
/// f = a random permutation of 0..N-1.
std::vector<double> random_permutation(const Mesh& mesh, unsigned seed);

/// Algorithm 1 of the thesis: the visit rank / N of a priority flood by
/// increasing f0 from each component's lowest vertex (one minimum per component).
std::vector<double> flood(const Mesh& mesh, const std::vector<double>& f0);

/// Sweep order: rank of each vertex (increasing f, ties by index).
std::vector<int> sweep_rank(const std::vector<double>& f);

/// The contour of one vertex, built by brute force.
struct OracleContour {
  std::vector<int> vertices;                        // sorted, distinct
  std::multiset<std::pair<int, int>> edges;         // polygon edges (min, max), with multiplicity
  double perimeter = 0;
  Vec3 weighted_mid = Vec3(0, 0, 0);                // sum |bc| (b + c)
  std::vector<double> field_sum;
};

/// Oracle for the whole sweep: every vertex's contour and its arc label
/// (-1 for critical vertices), from explicit connectivity at every step. O(N (E + F)).
struct Oracle {
  std::vector<OracleContour> contour;
  std::vector<int> arc_label;   // regular vertices: arc label, critical: -1
  std::vector<int> lower_comps, upper_comps;  // link components of each vertex
};
Oracle run_oracle(const Mesh& mesh, const std::vector<double>& f, const std::vector<const std::vector<double>*>& fields);

/// Euler characteristic V - E + F of the complex made of the given faces.
int euler_of_faces(const Mesh& mesh, const std::vector<int>& faces);
/// Euler characteristic of the faces as a surface: a vertex where the faces
/// form k separate fans (a pinch) counts k times.
int surface_euler_of_faces(const Mesh& mesh, const std::vector<int>& faces);

}  // namespace reeb::test
