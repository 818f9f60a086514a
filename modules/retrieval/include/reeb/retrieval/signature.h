#pragma once
/// \file
/// The Reeb-chart unfolding shape signature of thesis §7.2-7.3: the dual
/// Reeb graph (one node per Reeb chart, adjacency through shared Reeb graph
/// nodes), the stretching signature of every chart (eq. 7.1 disks, eq. 7.2
/// annuli) sampled at fixed ρ values and computed from f_I, and the Reeb
/// patterns with their structural signatures (n_D, n_A) (Def. 89-90). The
/// D2 histogram of the global baseline travels in the same record.

#include <cstdint>
#include <string>
#include <vector>

#include "reeb/mesh/mesh.h"
#include "reeb/mesh/progress.h"
#include "reeb/reebgraph/reeb_charts.h"
#include "reeb/reebgraph/reeb_graph.h"

namespace reeb::retrieval {

/// Version of the serialised signature (the index's format_version).
inline constexpr int kSignatureFormatVersion = 2;  // 2: exact Reeb charts (areas, A(ρ))

/// One node of the dual Reeb graph: a Reeb chart (= one Reeb graph arc).
struct ChartSignature {
  reebgraph::ChartType type = reebgraph::ChartType::annulus;
  int from = -1, to = -1;          ///< Reeb graph node ids of the lower / upper end
  bool from_extremum = false;      ///< lower end is a minimum
  bool to_extremum = false;        ///< upper end is a maximum
  double area = 0;                 ///< surface area of the chart's faces (mesh units)
  int faces = 0;                   ///< faces of the chart
  std::vector<float> stretch;      ///< λ(ρ_k), ρ_k = k / samples, k = 1..samples (eq. 7.1 / 7.2)
};

/// A Reeb pattern (Def. 89): the part of the surface above the lower
/// boundary of an annulus chart that has that boundary as its only boundary.
struct ReebPattern {
  int root = -1;                ///< the annulus chart that defines it
  std::vector<int> charts;      ///< charts in the pattern (root included), sorted
  int n_disk = 0;               ///< n_D: disk charts in the pattern
  int n_annulus = 0;            ///< n_A: annulus charts in the pattern (root included)
  int graph_genus = 0;          ///< loops of the pattern's sub-graph closed at its lower node
};

/// A shape signature (the index blob).
struct ShapeSignature {
  std::vector<ChartSignature> charts;          ///< dual graph nodes
  std::vector<std::vector<int>> adjacency;     ///< dual graph edges (sorted)
  std::vector<ReebPattern> patterns;           ///< one per annulus chart that defines a pattern
  std::vector<double> node_f;                  ///< f of every Reeb graph node (chart from / to index it)
  std::vector<double> d2;                      ///< D2 histogram (empty when not computed)
  int samples = 0;                             ///< ρ samples per chart
  // Summary of the mesh.
  int vertices = 0, faces = 0, components = 0, loops = 0, features = 0;
};

/// How A(ρ) (the chart area where ρ <= ρ_k, eq. 7.1-7.2) is measured.
enum class ChartArea {
  exact,        ///< exact charts, every piece clipped to the ρ slab (exact A(ρ))
  piece_bins,   ///< exact charts, every piece counted whole in the bin of its mean corner ρ
  face_bins,    ///< whole faces of ReebGraph::face_chart (graph computed with charts), bin of the mean vertex ρ
};

/// Parameters of compute_signature().
struct SignatureParams {
  int samples = 16;            ///< ρ values per stretching signature (ρ_k = k / samples)
  ChartArea area = ChartArea::exact;  ///< A(ρ) measure (ablation in docs/retrieval.md; the index stores `exact`)
  bool d2 = true;              ///< also compute the D2 histogram (default D2Params)
  ProgressCallback progress;   ///< stages of the morse / reeb graph computations
};

/// Signature of a mesh whose Reeb graph `graph` was computed from attr::morse_f
/// with charts. Reads attr::morse_f_initial (f_I: ρ of eq. 7.1-7.2 is the
/// normalised f_I difference to the chart's extremum / shortest boundary;
/// lengths are normalised by the geodesic length of the chart, L · Δf_I, L
/// being estimated per component as 1 / mean |∇f_I|, area-weighted).
/// Charts are the exact Reeb charts (reebgraph::compute_reeb_charts, computed
/// here from attr::morse_f): chart areas are exact, and A(ρ) is the exact area
/// of the chart where ρ <= ρ_k (f_I linear on every piece; each piece clipped
/// to the ρ slab; params.area selects the binned variants instead);
/// ChartSignature::faces counts the chart's pieces (whole faces for face_bins).
/// O(V + F + K + pieces · samples + sum of pattern sizes), K = contour size of the refinement.
ShapeSignature signature_from_graph(Mesh& mesh, const reebgraph::ReebGraph& graph, const SignatureParams& params = {});

/// Same, with the exact charts already computed (from attr::morse_f, which
/// must still be on the mesh: the pieces are clipped with it).
ShapeSignature signature_from_graph(Mesh& mesh, const reebgraph::ReebGraph& graph, const reebgraph::ReebCharts& charts,
                                    const SignatureParams& params = {});

/// Full pipeline on a closed mesh: morse function (default MorseParams),
/// Reeb graph with charts, signature_from_graph(), D2. Publishes what those
/// publish. Throws InvalidInputError for meshes they refuse.
ShapeSignature compute_signature(Mesh& mesh, const SignatureParams& params = {});

/// load_mesh(path), cap_boundaries() (holes closed by fans), then
/// compute_signature(); errors name the file.
ShapeSignature compute_signature_file(const std::string& path, const SignatureParams& params = {});

/// Reeb patterns of a dual graph (Def. 89) and their structural signatures:
/// for every annulus chart, the charts reached upwards through nodes of
/// f above its lower node; a pattern when no other chart crosses that level.
/// Nodes are ordered by f, ties (unfolded degenerate saddles) by the arc
/// directions. O(nodes log nodes + sum of pattern sizes).
std::vector<ReebPattern> find_patterns(const std::vector<ChartSignature>& charts, const std::vector<double>& node_f);

/// Check of eq. 7.3 for one pattern against the surface itself: the genus g
/// of the pattern's surface (the union of its exact Reeb charts: Euler
/// characteristic and boundary loops of the refinement, one boundary loop
/// expected) must satisfy n_D = n_A + 1 - 3g.
struct PatternCheck {
  int root = -1;
  int n_disk = 0, n_annulus = 0;
  int surface_genus = 0;   ///< from V - E + F of the pattern's exact charts and their boundary loops (-1: not an integer)
  int boundary_loops = 0;  ///< boundary loops of the pattern's surface (1 expected), pinches cut
  std::vector<int> loop_edges;  ///< unused since the exact charts (was: edges of each face-set boundary loop)
  int pinched_vertices = 0;  ///< unused since the exact charts (always 0)
  bool holds = false;      ///< n_D == n_A + 1 - 3 g and boundary_loops == 1
};

/// Checks eq. 7.3 on every pattern of `sig` on the exact Reeb charts of
/// `graph` (computed here from attr::morse_f). O(patterns · (N + K)).
std::vector<PatternCheck> check_structural_signatures(const Mesh& mesh, const reebgraph::ReebGraph& graph,
                                                      const ShapeSignature& sig);
/// Same with the exact charts already computed.
std::vector<PatternCheck> check_structural_signatures(const Mesh& mesh, const reebgraph::ReebGraph& graph,
                                                      const reebgraph::ReebCharts& charts, const ShapeSignature& sig);

/// Normalised L1 distance L_N1 between two stretching signatures of the same
/// length: sum |a - b| / sum (|a| + |b|), in [0, 1] (0 when both are zero).
double stretch_distance(const std::vector<float>& a, const std::vector<float>& b);

/// Serialises to the versioned blob stored in the index (little-endian).
std::vector<std::uint8_t> serialize(const ShapeSignature& sig);
/// Reads a blob written by serialize(); throws InvalidInputError on a wrong
/// magic, another format version, or a truncated / inconsistent blob.
ShapeSignature deserialize(const std::vector<std::uint8_t>& blob);

}  // namespace reeb::retrieval
