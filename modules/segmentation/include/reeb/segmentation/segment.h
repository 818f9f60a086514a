#pragma once
/// \file
/// Topology-driven hierarchical segmentation (thesis §8.2, SPEC.md §6):
/// curvature-weighted Morse function f_δκ, its enhanced Reeb graph, segment
/// boundaries (saddle contours and constrictions, closed polygons of mesh
/// edges), the segmentation abstract graph with its core segment and merging
/// rules, and the hierarchy of face labellings from coarsest to finest.

#include <array>
#include <limits>
#include <vector>

#include "reeb/mesh/mesh.h"
#include "reeb/mesh/progress.h"
#include "reeb/morse/morse.h"
#include "reeb/reebgraph/reeb_graph.h"
#include "reeb/segmentation/metric.h"
#include "reeb/skeleton/skeleton.h"

namespace reeb::segmentation {

/// Parameters of segment_mesh().
struct SegmentParams {
  CurvatureMetricParams metric;   ///< eq. 8.1 (ω0 = 0.05)
  morse::MorseParams morse;       ///< feature vertices and flood (its initial_edge_length is set by segment_mesh)
  double g0 = -0.2;               ///< ĝ0: a tube next to the core merges when ĝ(B_o) < ĝ0 < ĝ(B_i) (thesis: -0.2)
  double delta = 0.1;             ///< Δ: a tube next to the core merges when f_I(B_o) - f_I(B_i) < Δ (thesis: 0.1)
  bool constrictions = true;      ///< add the constrictions of f_δκ (concavity boundaries); false = topological only
  skeleton::SkeletonParams skeleton;  ///< constriction detection (f_τ = 8, Δ = 0.1), via skeleton::compute_skeleton
  /// Ours, not the thesis: a boundary whose ĝ (mean curvature index along it) is above this value
  /// is not concave (a level ring through a convex body) and is dropped: the pieces on its two sides
  /// become one before the abstract graph is built. +infinity keeps every boundary (thesis §8.2.2).
  double max_boundary_g = std::numeric_limits<double>::infinity();
  /// Ours, not the thesis: a constriction whose concavity across it (Boundary::cross) is above
  /// this value is dropped in the same way (saddle contours are always kept: their Boundary::cross
  /// is large on the contours that split limbs). -0.3: tuned on the odd PSB ids (docs/segmentation.md);
  /// +infinity keeps every constriction (thesis §8.2.2).
  double max_boundary_cross = -0.3;
  ProgressCallback progress;      ///< stage names "segmentation: ..."
};

/// Kind of a node of the segmentation abstract graph, by its degree (§8.2.2).
enum class NodeKind { extremity, tubular, junction };

/// "extremity", "tubular", "junction".
const char* to_string(NodeKind kind);

/// One segment boundary: a closed polygon of mesh edges (a contour of f_δκ).
struct Boundary {
  int vertex = -1;                          ///< the vertex whose contour it is
  bool topological = false;                 ///< saddle contour (true) or constriction (false)
  double f_initial = 0;                     ///< f_I at `vertex` (geodesic position)
  double g = 0;                             ///< ĝ: length-weighted mean curvature index along the polygon (eq. 6.4)
  /// Curvature across the polygon, dimensionless: length-weighted mean over its edges of the
  /// signed dihedral angle (concave < 0, outward orientation) over the mean height of the two
  /// faces, times the polygon's perimeter / 2π. A ring through a convex or cylindrical body
  /// gives >= 0; a neck of radius r whose profile bends with radius ρ gives about -r/ρ.
  double cross = 0;
  bool kept = true;                         ///< false when dropped as not concave (SegmentParams::max_boundary_g, max_boundary_cross)
  std::vector<std::array<int, 2>> edges;    ///< polygon edges (vertex index pairs)
};

/// A node of the (simplified) segmentation abstract graph.
struct SegmentNode {
  NodeKind kind = NodeKind::extremity;
  bool core = false;                ///< part of a core segment
  std::vector<int> neighbors;       ///< adjacent nodes (sorted)
  std::vector<int> parts;           ///< the connected pieces (fine nodes) merged into it
  double f_min = 0, f_max = 0;      ///< range of f_I over its vertices
  int order = 0;                    ///< lowest sweep rank (morse order) of its vertices
  int faces = 0;                    ///< number of faces
};

/// One level of the hierarchy.
struct SegmentationLevel {
  int segments = 0;                 ///< number of segments
  std::vector<int> face_labels;     ///< #F: segment of each face, 0..segments-1
  std::vector<int> node_labels;     ///< per abstract-graph node: the segment of its first face
  std::vector<int> parents;         ///< per segment: its segment in the level above (-1 for the coarsest level)
};

/// Wall-clock seconds of each stage.
struct SegmentTimings {
  double curvature = 0, morse = 0, reeb = 0, boundaries = 0, graph = 0, hierarchy = 0, total = 0;
};

/// Result of segment_mesh().
struct SegmentationResult {
  std::vector<Boundary> boundaries;          ///< topological boundaries first, then constrictions
  std::vector<int> fine_face_node;           ///< #F: connected piece (before dropping and merging) of each face
  int fine_nodes = 0;                        ///< number of connected pieces cut by all the boundaries (kept or not)
  std::vector<int> face_node;                ///< #F: simplified abstract-graph node of each face
  std::vector<SegmentNode> nodes;            ///< simplified abstract graph
  std::vector<int> cores;                    ///< core node of each mesh component
  int constrictions = 0;                     ///< concavity boundaries (constriction joints of f_δκ)
  int merged_by_concavity = 0;               ///< tubes merged into a core by the ĝ0 rule
  int merged_by_length = 0;                  ///< tubes merged into a core by the Δ rule
  std::vector<SegmentationLevel> levels;     ///< coarsest (0) to finest (last); each refines the previous
  int features = 0;                          ///< feature vertices of f_δκ
  SegmentTimings timings;
};

/// Segments `mesh` (closed, each component orientable) as in thesis §8.2:
/// curvature (reeb::compute_curvature, when attr::curvature_index is absent),
/// f_δκ = compute_morse_function with the eq. 8.1 metric for f_I, the Reeb
/// graph of f_δκ, boundaries = contours of every saddle vertex (extract_contour)
/// and of every constriction joint of skeleton::compute_skeleton run on f_δκ's
/// graph (when params.constrictions), pieces = the parts of the Reeb charts
/// between boundaries (each face goes to the part holding most of its area,
/// from reebgraph::compute_reeb_charts cut at the constriction levels; stray
/// groups of faces join their neighbours, so each part is one connected
/// piece), the abstract graph, the core (junction
/// area holding each component's minimum; the minimum's piece when it is no
/// junction), the two merging rules iterated until stable, and the hierarchy:
/// coarsest = each core plus each connected remainder; a segment is then split
/// at the first junction area met when sweeping its nodes by increasing f, or
/// into its nodes when it holds none; finest = one segment per node.
/// Publishes the morse, reebgraph and skeleton properties (of f_δκ), attr::segment_node,
/// attr::segment_coarsest, attr::segment_finest and one face property per
/// level named level_attribute_name(k). Complexity: O(N log N) plus the
/// contour sizes (O(N + K) for the charts, K = size of the critical contours);
/// the graph steps are linear in the number of pieces.
/// Throws InvalidInputError for meshes the Reeb graph rejects (boundary, non-manifold).
SegmentationResult segment_mesh(Mesh& mesh, const SegmentParams& params = {});

/// The level reebtool uses when none is asked for: the finest level (one
/// segment per node of the simplified abstract graph), the decomposition the
/// thesis calls the result of §8.2.2 and shows in its experiments (Fig. 8.5,
/// 8.8). On the 38 PSB meshes it is also the better of the two ends of the
/// hierarchy (docs/segmentation.md, "Default level"). O(1).
int default_level(const SegmentationResult& result);

/// Name of the face property holding the labels of hierarchy level k ("segmentation:level_<k>").
std::string level_attribute_name(int k);

}  // namespace reeb::segmentation
