#pragma once
/// \file
/// The Morse function of the thesis (§4.2.2, §5.2; SPEC.md §3): PL critical
/// vertices by link components, feature vertices (eq. 5.5) with an optional
/// persistence filter, the initial function f_I (eq. 5.6-5.7) and the
/// minimum-cancelling flood of Algorithm 1 giving the injective function f.

#include <vector>

#include "reeb/geodesics/geodesics.h"
#include "reeb/mesh/mesh.h"
#include "reeb/mesh/progress.h"

namespace reeb::morse {

/// Critical type of a vertex (same integers as attr::morse_critical).
enum class CriticalType : int { regular = 0, minimum = 1, maximum = 2, saddle = 3 };

/// Classification of every vertex of a function.
struct CriticalPoints {
  std::vector<CriticalType> type;  ///< #V
  std::vector<int> multiplicity;   ///< #V: simple saddles a saddle unfolds into (lower link components - 1); 0 otherwise
  int minima = 0;                  ///< number of minima
  int maxima = 0;                  ///< number of maxima
  int saddles = 0;                 ///< number of saddles counted with multiplicity
};

/// Strict order of a function made injective by vertex index:
/// a is below b iff (f[a], a) < (f[b], b).
inline bool below(const std::vector<double>& f, int a, int b) {
  return f[a] < f[b] || (f[a] == f[b] && a < b);
}

/// Classifies every vertex of `f` (#V values, finite) by counting the
/// connected components of its lower and upper links (thesis §4.2.2), ties
/// broken by vertex index (see below()). Interior vertex: minimum when no
/// neighbour is lower, maximum when none is higher, saddle of multiplicity
/// L - 1 when the lower link has L >= 2 components, regular otherwise.
/// Boundary vertex (its link is a path): same rules, with the multiplicity
/// taken from the lower link (the change of the sub-level set), so that
/// #min - #saddles + #max(interior) = χ also holds with boundary; a boundary
/// vertex whose neighbours are all lower is still reported as a maximum.
/// Isolated vertices (no incident face) are regular.
/// On a closed mesh #min - #saddles + #max = χ = 2 - 2g per component.
/// Reads connectivity only. O(V + E). Throws InvalidInputError on a size
/// mismatch or a non-finite value.
CriticalPoints classify_critical(const Mesh& mesh, const std::vector<double>& f);

/// Same, on the flat adjacency of a solver built for `mesh` (no rebuild).
CriticalPoints classify_critical(const geodesics::GeodesicSolver& adjacency, const std::vector<double>& f);

/// Persistence of every extremum of `f` restricted to the vertex set `vertices`
/// (one component): for maxima, the 0-dimensional persistence of super-level
/// sets (union-find sweep downwards, elder rule, ties by vertex index); for
/// minima, the same on sub-level sets. The global extrema get +inf.
/// Returns (vertex, persistence) pairs, maxima first then minima. O(V + k log k).
struct Extremum {
  int vertex;
  bool maximum;
  double persistence;
};
std::vector<Extremum> extrema_persistence(const geodesics::GeodesicSolver& adjacency, const std::vector<double>& f,
                                          const std::vector<int>& vertices);

/// Parameters of compute_morse_function().
struct MorseParams {
  /// ε of eq. 5.5 (thesis: 0.05): features are farther than ε apart (third condition), normalized by the diameter.
  double epsilon = 0.05;
  /// Normalized radius of the first two conditions of eq. 5.5 (an F1 and an F2 extremum within it);
  /// 0 = ε, the thesis' literal method. 0.08 measured best on generated shapes: on blunt noisy tips the
  /// maxima of f1 and f2 sit on different sides of the cap, up to ~0.06 · diameter apart (docs/morse.md).
  /// Features are then kept max(ε, match_epsilon) apart, so that one tip's pair gives one feature.
  double match_epsilon = 0.08;
  /// τ: an extremum of f1 / f2 takes part in the intersection only when its persistence exceeds
  /// τ · diameter (SPEC.md §3 "robustness"); 0 = the thesis' literal method. Default from measurements (docs/morse.md).
  double persistence = 0.05;
  /// Witness threshold, as a fraction of τ: a candidate (an extremum of f1 or f2 above τ) is kept when
  /// extrema of f1 and of f2 above witness · τ lie within ε of it. 1 = both sides filtered alike.
  double witness = 1.0;
  /// Geodesic method used for f0, f1, f2, the intersection and f_I.
  geodesics::Method method = geodesics::Method::fast_marching;
  /// Edge metric of the f_I search only (eq. 5.6), e.g. the curvature-weighted metric of
  /// eq. 8.1 that the segmentation uses for f_δκ (§8.2.2); features are still found with
  /// `method`. Empty = f_I uses the same geodesics as the other steps.
  geodesics::EdgeLength initial_edge_length;
  /// Threads for the independent steps (the two double sweeps of the diameter, the extrema of f1
  /// and f2): 1 = sequential, 2 = the most the algorithm can use (capped by the hardware). The
  /// result is the same for every value (tested); only wall time changes.
  int threads = 2;
  /// Second double sweep of the diameter (geodesics::approximate_diameters, `refine`): finds the long
  /// axis where the thesis' sweep from the centroid stops on a short one (ellipsoids). false = the
  /// thesis' single double sweep; the retrieval signature uses false (docs/retrieval.md: on near-isotropic
  /// shapes the choice between the two diameters flips the features of similar shapes).
  bool second_diameter_sweep = true;
  /// Fill the pits of the discrete distance to the features before f_I (beyond the thesis, which
  /// assumes exact geodesics): fast marching on rough, noisy meshes leaves a few local minima of that
  /// distance 0.5-1 % of the diagonal from a feature, each an extra maximum of f (an extra Reeb graph
  /// leaf and skeleton extremity). Filled, the maxima of f are exactly the features (docs/morse.md).
  /// false = f_I straight from the search.
  bool fill_pits = true;
  /// Classify the critical points of the final f (MorseResult::critical, attr::morse_critical,
  /// attr::morse_saddle_multiplicity). false skips that step: `critical` stays empty and the two
  /// attributes are not published; the skeleton pipeline, whose Reeb graph finds the critical
  /// points itself in its sweep, uses false. f, f_I, the order and the features do not depend on it.
  bool classify = true;
  /// Progress callback (stage name, fraction).
  ProgressCallback progress;
};

/// Per-component results.
struct ComponentMorse {
  geodesics::Diameter diameter;   ///< v0, v1, v2, δ(v1, v2), vertex list
  std::vector<int> features;      ///< feature vertices of the component (v1 and v2 first)
  int minimum = -1;               ///< the only minimum of f in the component (argmin f_I)
  int f1_extrema = 0;             ///< #F1 before / after the persistence filter
  int f1_kept = 0;
  int f2_extrema = 0;
  int f2_kept = 0;
  /// Vertices whose distance to the features was raised because they sat in
  /// a spurious pit of the discrete distance (a local minimum that is not a
  /// feature, see compute_morse_function); 0 on most meshes.
  int filled_vertices = 0;
};

/// Seconds spent in each step of compute_morse_function(): MorseResult::timings holds the CPU time of
/// all threads of the step (calling thread + helpers), MorseResult::wall the elapsed time.
struct MorseTimings {
  double setup = 0;         ///< adjacency, components
  double diameter = 0;      ///< f0, f1, f2 searches
  double extrema = 0;       ///< persistence of the extrema of f1, f2 and the match-radius searches from their witnesses
  double intersection = 0;  ///< F1 ∩ε F2 and the features' blocking searches
  double initial = 0;       ///< f_I (multi-source search)
  double flood = 0;         ///< Algorithm 1
  double classify = 0;      ///< critical points of f
};

/// Result of compute_morse_function().
struct MorseResult {
  std::vector<VertexHandle> features;        ///< all feature vertices, component by component
  double diameter = 0;                       ///< largest component diameter δ(v1, v2)
  std::vector<ComponentMorse> components;    ///< one per connected component
  CriticalPoints critical;                   ///< critical points of the final f
  std::vector<double> f_initial;             ///< #V: f_I in [0, 1] per component
  std::vector<double> f;                     ///< #V: rank / #V
  std::vector<int> order;                    ///< #V: flood rank of each vertex
  MorseTimings timings;                      ///< CPU seconds per step, all threads
  MorseTimings wall;                         ///< wall-clock seconds per step
};

/// Computes the Morse function of thesis Algorithm 2 on every connected
/// component: diameter v1, v2 (eq. 5.1-5.3), extrema F1, F2 of f1, f2
/// (persistence-filtered when params.persistence > 0), feature vertices
/// F = F1 ∩ε F2 (eq. 5.5; v1 and v2 always included; greedy in order of
/// decreasing f1 + f2, with bounded-radius searches: never quadratic; two
/// features are farther apart than max(ε, match_epsilon) and never adjacent,
/// so that every feature is a maximum of f),
/// f_I = 1 - δ_n(·, nearest feature) normalized to [0, 1] per component
/// (eq. 5.6-5.7; with params.fill_pits the local minima of the discrete
/// distance that are not features are first filled by a priority flood from
/// the features, so that the maxima of f are exactly the features), and the f_I-driven flood of Algorithm 1 from argmin f_I of
/// each component: f(v) = rank / #V, injective, one minimum per component.
/// Publishes attr::morse_f_initial, morse_f, morse_order, morse_critical,
/// morse_saddle_multiplicity (these two when params.classify), morse_feature. Expects a closed mesh (cap
/// boundaries first); open meshes work with the boundary rules of
/// classify_critical(). O(V log V). Throws InvalidInputError on an empty
/// mesh, non-finite coordinates or ε, τ outside [0, 1].
MorseResult compute_morse_function(Mesh& mesh, const MorseParams& params = {});

}  // namespace reeb::morse
