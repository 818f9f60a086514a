#pragma once
/// \file
/// The enhanced (contour-augmented) Reeb graph of an injective scalar field
/// on a closed orientable triangle mesh (thesis §5.3, Algorithm 3,
/// Definitions 81-87; SPEC.md §4), with per-vertex contour summaries in O(N)
/// memory, on-demand contour extraction and Reeb charts (§7.2.1).
///
/// Sweep order: increasing f, ties broken by vertex index. "Swept" below
/// means "earlier in that order".

#include <array>
#include <string>
#include <vector>

#include "reeb/mesh/mesh.h"
#include "reeb/mesh/progress.h"

namespace reeb::reebgraph {

/// Type of a graph node. Extrema have degree 1, saddles degree 3.
enum class NodeType { minimum, maximum, split_saddle, merge_saddle };
/// Topology of a Reeb chart (the surface piece of one arc).
enum class ChartType { disk, annulus };

/// "minimum", "maximum", "split_saddle", "merge_saddle".
const char* to_string(NodeType type);
/// "disk", "annulus".
const char* to_string(ChartType type);

/// A critical point of f. A degenerate (k-fold) saddle vertex gives k simple
/// saddle nodes at the same vertex joined by zero-length arcs.
struct Node {
  int id = -1;
  int vertex = -1;           ///< mesh vertex index
  NodeType type = NodeType::minimum;
  double f = 0;              ///< f at the vertex
  int component = -1;        ///< graph (= mesh) component, 0-based
  std::vector<int> arcs;     ///< incident arc ids: arcs arriving from below first, then arcs leaving upwards
};

/// A maximal chain of regular vertices between two nodes.
struct Arc {
  int id = -1;
  int from = -1, to = -1;        ///< node ids, from is the lower end (sweep order)
  std::vector<int> vertices;     ///< regular vertices of the arc in increasing f (may be empty)
  ChartType chart = ChartType::annulus;  ///< disk when one end is an extremum, annulus otherwise
};

/// Parameters of compute_reeb_graph.
struct ReebParams {
  /// Per-vertex scalar fields (#V each) whose length-weighted contour sums are
  /// kept (contour_field_sum[i] for fields[i]); the skeleton passes the curvature index.
  std::vector<const std::vector<double>*> fields;
  /// Compute the Reeb charts (face_chart, vertex_chart, chart_adjacency) and publish attr::reeb_chart.
  bool charts = true;
  /// Optional progress callback (stage "reeb graph").
  ProgressCallback progress;
};

/// The Reeb graph with its contour summaries and charts.
struct ReebGraph {
  std::vector<Node> nodes;
  std::vector<Arc> arcs;
  int components = 0;            ///< connected components of the mesh (= graph components)
  std::vector<int> vertex_arc;   ///< #V: arc of each regular vertex, -1 for vertices that are nodes
  std::vector<int> vertex_node;  ///< #V: (first) node of each critical vertex, -1 for regular vertices

  // Contour summaries for every vertex v: the contour through v just before v
  // is swept (SPEC.md §4 "precise contour definition"; for a merge saddle the
  // union of the two curves meeting at v).
  std::vector<int> contour_size;          ///< #V: number of distinct contour vertices (1 at a minimum or maximum)
  std::vector<Vec3> contour_barycenter;   ///< #V: length-weighted centroid of the contour polygon (position of v when the polygon is empty)
  std::vector<double> contour_perimeter;  ///< #V: polygon length (0 at extrema)
  /// [field][v]: sum over polygon edges bc of (x(b) + x(c)) * |bc|, for ReebParams::fields[field].
  std::vector<std::vector<double>> contour_field_sum;

  // Reeb charts (§7.2.1): chart id = arc id.
  /// #F: chart of each whole face (see compute_reeb_graph for the rule): an
  /// approximation where an arc's band is thinner than a triangle; the exact
  /// charts (faces split along critical contours) are compute_reeb_charts() in reeb_charts.h.
  std::vector<int> face_chart;
  std::vector<int> vertex_chart;  ///< #V: arc of a regular vertex; for a node vertex, its first incident arc
  /// Dual Reeb graph: for each chart (arc), the charts adjacent to it through a
  /// shared graph node (sorted, without duplicates).
  std::vector<std::vector<int>> chart_adjacency;

  // Wedges around saddle vertices (what compute_reeb_charts needs from the
  // sweep): for the k-th saddle vertex saddle_vertices[k] (in sweep order),
  // wedge_arc[wedge_offset[k] + i] is the arc of the wedge of the level set
  // at f(v) that contains the i-th edge around v (OpenMesh's rotation from
  // halfedge_handle(v), h -> next(opposite(h))): for a lower neighbour the
  // arc arriving from below through that lower-link run, for an upper
  // neighbour the arc leaving upwards through that upper block.
  std::vector<int> saddle_vertices;
  std::vector<int> wedge_offset;  ///< saddle_vertices.size() + 1 entries
  std::vector<int> wedge_arc;

  /// Independent loops: arcs - nodes + components (= genus on closed orientable meshes).
  int loops() const { return static_cast<int>(arcs.size()) - static_cast<int>(nodes.size()) + components; }
};

/// Computes the enhanced Reeb graph of the injective function `f` (#V values;
/// ties broken by vertex index) on the closed triangle mesh `mesh` (each
/// connected component a closed orientable manifold; cap holes first with
/// reeb::cap_boundaries). Nodes at critical vertices (degenerate saddles
/// unfolded), arcs as maximal chains of regular vertices, merge/split types,
/// contour summaries of every vertex maintained incrementally during the
/// sweep, and (params.charts) the Reeb charts: face (a, b, c) with
/// f(a) < f(b) < f(c) belongs to the arc of the level-set curve that contains
/// it just before its middle vertex b is swept.
/// Publishes attr::reeb_arc, attr::reeb_node (and attr::reeb_chart when params.charts).
/// Throws InvalidInputError on a mesh with boundary, a non-manifold or
/// non-orientable component, a size mismatch or a non-finite value.
/// Complexity: O(N log N) time in practice (O(degree) per regular vertex,
/// a walk of the smaller side at each split), O(N) memory. Thesis §5.3 (Algorithm 3).
ReebGraph compute_reeb_graph(Mesh& mesh, const std::vector<double>& f, const ReebParams& params = {});

/// Same, with f read from attr::morse_f (throws MissingAttributeError when absent).
ReebGraph compute_reeb_graph(Mesh& mesh, const ReebParams& params = {});

/// A discrete contour: distinct vertices (sorted by index) and the polygon
/// edges (one per cut triangle of the curve, in curve order; an edge may occur
/// twice when both of its triangles are cut on the same curve).
struct Contour {
  std::vector<int> vertices;
  std::vector<std::array<int, 2>> edges;
};

/// The contour of `v` (SPEC.md §4) extracted by walking its level-set curve(s)
/// from v's lower edges: time proportional to the contour's size plus
/// O(degree(v)^2). Reads only the mesh connectivity and f. Thesis Def. 83-84.
Contour extract_contour(const Mesh& mesh, const std::vector<double>& f, VertexHandle v);

}  // namespace reeb::reebgraph
