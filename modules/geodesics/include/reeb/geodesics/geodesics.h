#pragma once
/// \file
/// Shortest distances on a triangle mesh (SPEC.md §3 step 1, thesis §5.2.1):
/// multi-source Dijkstra on mesh edges (the thesis' method) and first-order
/// fast marching on triangles (more accurate), with the id of the nearest
/// source, an optional radius bound and a pluggable edge metric; plus the
/// approximate diameter endpoints v1, v2 of every connected component.

#include <functional>
#include <limits>
#include <memory>
#include <vector>

#include "reeb/mesh/big_vector.h"
#include "reeb/mesh/mesh.h"

namespace reeb::geodesics {

/// How distances are computed.
enum class Method {
  dijkstra,       ///< shortest paths along mesh edges (thesis §5.2.1 footnote); exact on the edge graph
  fast_marching   ///< fast marching on triangles (point-source update with unfolding, edge fallback at obtuse angles)
};

/// Length of the edge of halfedge `h` (must be finite and >= 0).
using EdgeLength = std::function<double(const Mesh&, HalfedgeHandle)>;

/// Parameters of a distance computation.
struct GeodesicParams {
  /// Method; fast marching is the default (mean relative error ~0.3-0.6 % against ~5-9 % for
  /// Dijkstra on spheres and grids, for ~2x the time; see docs/geodesics.md).
  Method method = Method::fast_marching;
  /// Vertices farther than this from every source are left unreached (distance inf).
  double radius = std::numeric_limits<double>::infinity();
  /// Custom edge metric (e.g. the curvature-weighted metric of thesis eq. 8.1). Empty = Euclidean.
  /// A custom metric has no meaning inside triangles: when it is set, Dijkstra is used whatever `method` says.
  EdgeLength edge_length;
};

/// Result of a search. Both arrays have #V entries.
struct DistanceField {
  std::vector<double> distance;     ///< distance to the nearest source; +inf where unreached
  std::vector<int> nearest_source;  ///< position in the `sources` list of the nearest source; -1 where unreached
};

/// Reusable solver: builds the flat adjacency (CSR, with the two opposite
/// vertices of every edge) and the edge lengths once; each `solve` then costs
/// O(k log k) for the k vertices it reaches, with no allocation after the
/// first calls (only the vertices touched by the previous search are reset),
/// which makes many small bounded-radius searches cheap.
/// The mesh must not change while the solver is used.
/// Copies share the (immutable) adjacency and own their search state, so two
/// copies may search concurrently from two threads (one copy per thread);
/// a single solver must not be used from two threads at once.
class GeodesicSolver {
 public:
  /// Precomputes adjacency and edge lengths. O(V + E). Throws InvalidInputError
  /// for non-finite coordinates or a custom edge length that is negative or not finite.
  explicit GeodesicSolver(const Mesh& mesh, const GeodesicParams& params = {});
  /// Shares the adjacency, copies the search state (into memory advised for huge pages).
  GeodesicSolver(const GeodesicSolver& other);
  GeodesicSolver(GeodesicSolver&&) noexcept = default;
  /// A solver with the same (shared) adjacency, method and radius and no search
  /// state: its searches give what this one's give. Reads only the immutable
  /// adjacency, so a helper thread may call it while this solver searches.
  GeodesicSolver fresh() const;
  GeodesicSolver& operator=(const GeodesicSolver&) = default;
  GeodesicSolver& operator=(GeodesicSolver&&) noexcept = default;

  /// Multi-source search from `sources` (vertex indices), bounded by `params.radius`.
  void solve(const std::vector<int>& sources);
  /// Multi-source search bounded by `radius` (overrides params.radius for this call).
  void solve(const std::vector<int>& sources, double radius);

  /// Distances of the last search (#V, +inf where unreached). Valid until the next solve.
  const std::vector<double>& distances() const { return dist_; }
  /// Position in the last `sources` list of each vertex's nearest source (#V, -1 where unreached).
  const std::vector<int>& nearest_sources() const { return source_; }
  /// Vertices reached by the last search, in order of increasing distance.
  const std::vector<int>& reached() const { return reached_; }
  /// Copy of the last result as a DistanceField.
  DistanceField field() const { return {dist_, source_}; }

  /// Method actually used (Dijkstra when a custom edge length is set).
  Method method() const { return method_; }
  int num_vertices() const { return static_cast<int>(adj_->offset.size()) - 1; }
  /// Flat adjacency: neighbours of v are neighbor(k) for k in [begin(v), end(v)).
  int begin(int v) const { return adj_->offset[v]; }
  int end(int v) const { return adj_->offset[v + 1]; }
  int neighbor(int k) const { return adj_->nbr[k]; }
  /// Length of the k-th adjacency slot's edge under the solver's metric.
  double edge_length(int k) const { return adj_->len[k]; }
  /// Third vertex of the face on the left (resp. right) of slot k's edge, -1 when absent (boundary).
  int left_vertex(int k) const { return adj_->left[k]; }
  int right_vertex(int k) const { return adj_->right[k]; }

 private:
  // Immutable after construction; shared by copies of the solver. In 2 MiB
  // pages (detail::BigVector): at 4M triangles these arrays are ~330 MB, and
  // 4 KiB first-touch faults made up a third of the solver's construction.
  struct Adjacency {
    detail::BigVector<double> pos;                // 3 * #V
    detail::BigVector<int> offset, nbr, left, right;
    detail::BigVector<double> len;
  };

  struct FreshTag {};
  GeodesicSolver(const GeodesicSolver& o, FreshTag);
  void reset();
  void dijkstra(const std::vector<int>& sources, double radius);
  void fast_marching(const std::vector<int>& sources, double radius);

  Method method_;
  double radius_;
  std::shared_ptr<const Adjacency> adj_;
  std::vector<double> dist_;
  std::vector<int> source_;
  std::vector<int> slot_;  // per vertex: position in heap_, or unqueued / frozen (see geodesics.cpp)
  std::vector<int> touched_, reached_;
  // Indexed quaternary min-heap; an entry is (bits of the distance << 32) | vertex (geodesics.cpp).
  __extension__ typedef unsigned __int128 HeapKey;
  std::vector<HeapKey> heap_;
};

/// One-call form: distances from `sources` on `mesh`. O(V log V) (O(k log k)
/// for the k vertices within `params.radius`). Reads only positions and
/// connectivity. Throws InvalidInputError for invalid sources. Thesis §5.2.1.
DistanceField geodesic_distance(const Mesh& mesh, const std::vector<VertexHandle>& sources,
                                const GeodesicParams& params = {});

/// Approximate diameter of one connected component (SPEC.md §3 step 1).
struct Diameter {
  int component = -1;   ///< component id (order of the lowest vertex index)
  int v0 = -1;          ///< vertex nearest (Euclidean) to the area-weighted centroid of the component
  int v1 = -1;          ///< argmax of f0 = δ(·, v0), or of the second sweep (approximate_diameters())
  int v2 = -1;          ///< argmax of f1 = δ(·, v1)
  double length = 0;    ///< δ(v1, v2), the approximate geodesic diameter
  std::vector<int> vertices;  ///< vertices of the component, increasing index
};

/// Diameters of every connected component, plus f1 and f2 over the whole mesh.
struct DiameterResult {
  std::vector<int> component;       ///< #V: component of each vertex (-1 for isolated vertices)
  std::vector<Diameter> components; ///< one per component
  std::vector<double> f1;           ///< #V: δ(·, v1) of the vertex's component (+inf for isolated vertices)
  std::vector<double> f2;           ///< #V: δ(·, v2) of the vertex's component
  /// Per component: its vertices in the order the search of f1 (resp. f2) froze
  /// them (a permutation of Diameter::vertices; increasing distance, except
  /// where fast marching lowered a value below the one frozen last). Lets
  /// the Morse stage sort the vertices by (f, index) in about linear time.
  std::vector<std::vector<int>> f1_order, f2_order;
  double helper_cpu_seconds = 0;    ///< CPU time spent on the helper thread (threads >= 2), for benchmarks
};

/// Computes v0, v1, v2 and the approximate diameter δ(v1, v2) of every
/// connected component with three searches each (thesis eq. 5.1-5.3), using
/// `solver`'s method and metric. When the vertex farthest (Euclidean) from the
/// centroid is farther than 0.05 · δ(v1, v2) from both v1 and v2, a second
/// double sweep starts there and the longer diameter is kept (v1, v2, f1, f2
/// then come from it; v0 stays the thesis' vertex): the sweep from v0 can stop
/// at a local optimum, e.g. on the short axis of an ellipsoid. Up to six
/// searches. O(V log V). Thesis §5.2.1.
/// With `threads` >= 2 the second sweep runs speculatively on a helper thread
/// (a copy of `solver`) while the first runs, for components of at least 2000
/// vertices: wall time ~3 searches instead of up to 6, CPU time up to one
/// search more when the second sweep turns out not to be needed. The result
/// is the same for every value of `threads`. `refine` = false skips the
/// second sweep: the thesis' single double sweep, three searches.
DiameterResult approximate_diameters(const Mesh& mesh, GeodesicSolver& solver, int threads = 1, bool refine = true);

}  // namespace reeb::geodesics
