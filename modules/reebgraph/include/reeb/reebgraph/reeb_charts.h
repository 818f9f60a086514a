#pragma once
/// \file
/// Exact Reeb charts (thesis §7.2.1, Def. 88; SPEC.md §4): the chart of an
/// arc is its preimage under the quotient map, i.e. the surface cut along the
/// critical contours (the level-set component through each saddle vertex).
/// Every triangle crossed by critical contours is split into pieces along
/// the contour segments (the PL level lines of f), so that every piece lies
/// in exactly one chart. Areas, Euler characteristics and boundary loops are
/// computed on this refinement without building a refined mesh.

#include <array>
#include <cstddef>
#include <vector>

#include "reeb/mesh/mesh.h"
#include "reeb/mesh/progress.h"
#include "reeb/reebgraph/reeb_graph.h"

namespace reeb::reebgraph {

/// Topology and area of a Reeb chart or of a union of charts, on the
/// refinement: its closure, cut open along critical contours that bound it
/// and at the saddle vertices where it touches itself (a vertex where the
/// set forms k separate fans counts k times).
struct ChartTopology {
  long long vertices = 0;  ///< V: mesh vertices, contour points on edges, fans at saddle vertices
  long long edges = 0;     ///< E: pieces of mesh edges and contour segments
  long long faces = 0;     ///< F: pieces of triangles
  int euler = 0;           ///< V - E + F
  int boundary_loops = 0;  ///< closed boundary curves (along critical contours)
  int genus = 0;           ///< (2 - euler - boundary_loops) / 2 (set when that is a non-negative integer, else -1)
  double area = 0;         ///< exact area (sum of the piece areas)
};

/// Parameters of compute_reeb_charts.
struct ChartParams {
  ProgressCallback progress;  ///< optional progress callback (stage "reeb charts")
};

/// The refinement of the mesh along the critical contours, and every chart's topology.
///
/// Pieces of face `t` are `face_offset[t] .. face_offset[t+1]-1`, in
/// increasing f; piece j and j+1 are separated by the critical contour of
/// the saddle vertex `cut_vertex[face_offset[t] - t + j]` (its level line
/// f = f(s) inside the face). Cut points of mesh edge `e` (crossings of
/// critical contours, increasing f) are `edge_cut_vertex[edge_offset[e] ..
/// edge_offset[e+1]-1]`.
struct ReebCharts {
  std::vector<ChartTopology> charts;  ///< per chart (= arc id); zero-length arcs have no piece
  std::vector<int> rank;              ///< #V: sweep rank (increasing f, ties by index)
  std::vector<int> face_offset;       ///< #F + 1
  std::vector<int> piece_chart;       ///< chart of every piece
  std::vector<double> piece_area;     ///< area of every piece
  std::vector<int> cut_vertex;        ///< per face cut (#pieces - #F): saddle vertex of the contour
  std::vector<int> edge_offset;       ///< #E + 1
  std::vector<int> edge_cut_vertex;   ///< per edge cut: saddle vertex of the contour
  long long contour_points = 0;       ///< edge crossings of all critical contours (= edge_cut_vertex.size())

  int pieces(int face) const { return face_offset[face + 1] - face_offset[face]; }
  /// Heap bytes held by this structure.
  std::size_t bytes() const;
};

/// Computes the exact Reeb charts of `graph` (computed by compute_reeb_graph
/// from the same mesh and f): walks the critical contour of every saddle
/// vertex (the curves through its lower edges just before it is swept),
/// records where they cross mesh edges, splits every face along those level
/// lines, labels every piece with its arc (from the corners: the arc of a
/// regular vertex, the extremum's arc, the wedges of saddle vertices recorded
/// by the sweep; pieces without a corner through shared edge pieces) and
/// computes per chart V, E, F, Euler characteristic, boundary loops, genus and
/// area. Reads the connectivity, positions and f. Throws InvalidInputError on a
/// mesh / f / graph mismatch and ComputationError if an internal invariant
/// fails (inconsistent labels, a boundary vertex of degree != 2).
/// Complexity: O(N + K) time and memory, K = total size of the critical
/// contours (the refinement's size). Thesis §7.2.1 (Def. 88, Property 11).
ReebCharts compute_reeb_charts(const Mesh& mesh, const std::vector<double>& f, const ReebGraph& graph,
                               const ChartParams& params = {});

/// Topology of unions of charts: group[c] (one entry per chart, -1 = in no
/// group) assigns charts to groups 0 .. ngroups-1; returns each group's
/// ChartTopology (pieces glued along mesh edges and along the critical
/// contours between charts of the same group; a saddle vertex whose wedges
/// all lie in the group is an interior vertex). Used for the charts
/// themselves (group = identity) and for Reeb patterns (eq. 7.3).
/// O(N + K) time, O(K + wedges) scratch memory.
std::vector<ChartTopology> chart_group_topology(const Mesh& mesh, const ReebGraph& graph, const ReebCharts& charts,
                                                const std::vector<int>& group, int ngroups);

/// A piece of a face as a convex polygon (3 to 5 corners), each corner given
/// by barycentric weights of the face's vertices `vertex` (the face's
/// vertices in OpenMesh order from halfedge_handle(face), to-vertices).
struct PiecePolygon {
  std::array<int, 3> vertex{};
  int size = 0;
  std::array<std::array<double, 3>, 5> weight{};
};

/// The polygon of piece `piece` (0-based within the face) of `face`: the
/// triangle clipped to f(cut below) <= f <= f(cut above) with f linear on the
/// face. O(1).
PiecePolygon piece_polygon(const Mesh& mesh, const std::vector<double>& f, const ReebCharts& charts, int face,
                           int piece);

}  // namespace reeb::reebgraph
