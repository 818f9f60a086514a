#include "reeb/geodesics/geodesics.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <ctime>
#include <exception>
#include <functional>
#include <future>
#include <string>
#include <thread>

#include "reeb/mesh/errors.h"
#include "reeb/mesh/threads.h"

namespace reeb::geodesics {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Below this many vertices a component's sweeps stay on one thread (a thread
// start costs ~50 us, a search on 2000 vertices about as much).
constexpr std::size_t kConcurrentMinVertices = 2000;

double thread_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// A heap entry: the bits of the distance above the vertex index, compared as
// one unsigned 128-bit integer. Distances are >= +0 and never NaN (sums of
// non-negative lengths and square roots), and the bits of such doubles are
// in the order of their values, so this is the (distance, vertex) order of
// heap_item_less (heap.h) in one compare-and-borrow instead of two floating
// and one integer comparison. (-0.0 would sort last: make_item adds +0.0,
// which turns it into +0.0 and changes no other value.)
__extension__ typedef unsigned __int128 HeapItem;  // GeodesicSolver::HeapKey

inline HeapItem make_item(double d, int v) {
  const double key = d + 0.0;
  std::uint64_t bits;
  std::memcpy(&bits, &key, sizeof bits);
  return (static_cast<HeapItem>(bits) << 32) | static_cast<std::uint32_t>(v);
}
inline int item_vertex(HeapItem x) { return static_cast<int>(static_cast<std::uint32_t>(x)); }
inline double item_distance(HeapItem x) {
  const auto bits = static_cast<std::uint64_t>(x >> 32);
  double d;
  std::memcpy(&d, &bits, sizeof d);
  return d;
}
inline bool item_less(HeapItem a, HeapItem b) { return a < b; }

// Per-vertex search state (GeodesicSolver::slot_): position in the heap, or
// one of these two.
constexpr int kUnqueued = -1;  // not in the heap, not frozen
constexpr int kFrozen = -2;    // distance final

// Indexed quaternary min-heap on (distance, vertex) pairs: every vertex is in
// it at most once (slot[v] = its position), a shorter tentative distance moves
// its entry up (decrease-key) instead of adding a second one. The entries are
// the same as the valid entries of a lazy-deletion heap and the keys are
// unique pairs, so the pop order, and therefore every result, is the same as
// with std::push_heap / std::pop_heap; but there are no stale entries to pop.
inline void heap_place(std::vector<HeapItem>& heap, int* slot, std::size_t i, const HeapItem x) {
  while (i > 0) {
    const std::size_t parent = (i - 1) / 4;
    if (!item_less(x, heap[parent])) break;
    heap[i] = heap[parent];
    slot[item_vertex(heap[i])] = static_cast<int>(i);
    i = parent;
  }
  heap[i] = x;
  slot[item_vertex(x)] = static_cast<int>(i);
}

// Inserts v with distance d, or lowers its entry to d (d must not be above it).
inline void heap_push(std::vector<HeapItem>& heap, int* slot, double d, int v) {
  std::size_t i;
  if (slot[v] >= 0) {
    i = static_cast<std::size_t>(slot[v]);
  } else {
    i = heap.size();
    heap.emplace_back();
  }
  heap_place(heap, slot, i, make_item(d, v));
}

// Removes and returns the smallest entry; its vertex's slot becomes kFrozen.
inline HeapItem heap_pop(std::vector<HeapItem>& heap, int* slot) {
  const HeapItem top = heap.front();
  slot[item_vertex(top)] = kFrozen;
  const HeapItem x = heap.back();
  heap.pop_back();
  const std::size_t n = heap.size();
  if (n == 0) return top;
  std::size_t i = 0;
  for (;;) {
    const std::size_t first = 4 * i + 1;
    if (first >= n) break;
    std::size_t m;
    if (first + 4 <= n) {
      // Tournament of the four children: two independent selections, then one.
      const std::size_t a = item_less(heap[first + 1], heap[first]) ? first + 1 : first;
      const std::size_t b = item_less(heap[first + 3], heap[first + 2]) ? first + 3 : first + 2;
      m = item_less(heap[b], heap[a]) ? b : a;
    } else {
      m = first;
      for (std::size_t j = first + 1; j < n; ++j) m = item_less(heap[j], heap[m]) ? j : m;
    }
    if (!item_less(heap[m], x)) break;
    heap[i] = heap[m];
    slot[item_vertex(heap[i])] = static_cast<int>(i);
    i = m;
  }
  heap[i] = x;
  slot[item_vertex(x)] = static_cast<int>(i);
  return top;
}

// Update of vertex c from the frozen vertices a, b of triangle (a, b, c).
// Point-source form (Novotni & Klein 2002; the planar-wave update of Kimmel &
// Sethian 1998 measured 1.3 % error on a grid, see docs/geodesics.md): unfold the
// triangle in its plane, place the virtual source s on the far side of ab with
// |sa| = da, |sb| = db, and take |sc| when the straight path s -> c crosses
// the edge ab. Exact on flat meshes, first order on curved ones. Returns +inf
// when the path would not cross ab (obtuse angle at c, or an inconsistent
// pair da, db): the edge updates cover that case.
inline double triangle_update(const double* pos, int c, int a, int b, double da, double db) {
  const double* pc = &pos[3 * c];
  const double* pa = &pos[3 * a];
  const double* pb = &pos[3 * b];
  const double ax = pa[0] - pc[0], ay = pa[1] - pc[1], az = pa[2] - pc[2];
  const double bx = pb[0] - pc[0], by = pb[1] - pc[1], bz = pb[2] - pc[2];
  const double aa = ax * ax + ay * ay + az * az;
  const double bb = bx * bx + by * by + bz * bz;
  const double ab = ax * bx + ay * by + az * bz;
  const double det = aa * bb - ab * ab;
  if (!(det > 1e-12 * aa * bb)) return kInf;  // degenerate triangle
  // Local frame: a at the origin, b on the x axis, c above it.
  const double ll = aa + bb - 2 * ab;  // |b - a|^2
  const double l = std::sqrt(ll);
  const double cx = (aa - ab) / l;      // (c - a).(b - a) / |b - a|
  const double cy = std::sqrt(det) / l; // twice the area / |b - a|
  const double sx = (da * da - db * db + ll) / (2 * l);
  const double sy2 = da * da - sx * sx;
  if (sy2 < 0) return kInf;
  const double sy = -std::sqrt(sy2);
  // Where the segment s -> c crosses the x axis.
  const double x = sx + (cx - sx) * (-sy) / (cy - sy);
  if (x < 0 || x > l) return kInf;
  return std::sqrt((cx - sx) * (cx - sx) + (cy - sy) * (cy - sy));
}

}  // namespace

GeodesicSolver::GeodesicSolver(const Mesh& mesh, const GeodesicParams& params)
    : method_(params.edge_length ? Method::dijkstra : params.method), radius_(params.radius) {
  if (std::isnan(radius_) || radius_ < 0)
    throw InvalidInputError("geodesics: radius must be >= 0 (got " + std::to_string(radius_) + ")");
  auto adj = std::make_shared<Adjacency>();
  auto& pos_ = adj->pos;
  auto& offset_ = adj->offset;
  auto& nbr_ = adj->nbr;
  auto& left_ = adj->left;
  auto& right_ = adj->right;
  auto& len_ = adj->len;
  const int nv = static_cast<int>(mesh.n_vertices());
  pos_.resize(3 * static_cast<std::size_t>(nv));
  for (auto v : mesh.vertices()) {
    const Vec3& p = mesh.point(v);
    for (int i = 0; i < 3; ++i) {
      if (!std::isfinite(p[i]))
        throw InvalidInputError("geodesics: vertex " + std::to_string(v.idx()) + " has a non-finite coordinate");
      pos_[3 * v.idx() + i] = p[i];
    }
  }
  // One ccw walk around each vertex, in increasing vertex index, so that the
  // offsets are the running slot count (a vertex that mesh.vertices() skips,
  // a deleted one, gets an empty range). The arrays are sized for every
  // halfedge and trimmed to the slots written.
  const std::size_t capacity = mesh.n_halfedges();
  constexpr int kPending = -2;  // a face side whose third vertex is set after the ring
  nbr_.resize(capacity);
  left_.resize(capacity);
  right_.resize(capacity);
  len_.resize(capacity);
  offset_.assign(nv + 1, 0);
  int k = 0, next_vertex = 0;
  for (auto v : mesh.vertices()) {
    const int vi = v.idx();
    while (next_vertex <= vi) offset_[next_vertex++] = k;
    const int first = k;
    const double* pv = &pos_[3 * static_cast<std::size_t>(vi)];
    // Counter-clockwise, so that slot k+1's neighbour is slot k's left vertex
    // (the link is walked in order by the classification).
    for (auto h : mesh.voh_ccw_range(v)) {
      if (static_cast<std::size_t>(k) == capacity)
        throw InvalidInputError("geodesics: vertex " + std::to_string(vi) + " has more outgoing halfedges than the mesh");
      const int to = mesh.to_vertex_handle(h).idx();
      nbr_[k] = to;
      // Faces are triangles: the third vertex of the face left of h is the
      // next slot's neighbour, the one right of h the previous slot's (set
      // below once the ring is known); -1 marks a boundary side.
      left_[k] = mesh.is_boundary(h) ? -1 : kPending;
      right_[k] = mesh.is_boundary(mesh.opposite_halfedge_handle(h)) ? -1 : kPending;
      double l;
      if (params.edge_length) {
        l = params.edge_length(mesh, h);
        if (!std::isfinite(l) || l < 0)
          throw InvalidInputError("geodesics: custom edge length of halfedge " + std::to_string(h.idx()) +
                                  " is " + std::to_string(l) + " (must be finite and >= 0)");
      } else {
        // (point(to) - point(v)).norm(), term by term as OpenMesh sums it.
        const double* pt = &pos_[3 * static_cast<std::size_t>(to)];
        const double dx = pt[0] - pv[0], dy = pt[1] - pv[1], dz = pt[2] - pv[2];
        l = std::sqrt(dx * dx + dy * dy + dz * dz);
      }
      len_[k] = l;
      ++k;
    }
    const int end = k;
    for (int j = first; j < end; ++j) {
      if (left_[j] == kPending) left_[j] = nbr_[j + 1 == end ? first : j + 1];
      if (right_[j] == kPending) right_[j] = nbr_[j == first ? end - 1 : j - 1];
    }
  }
  while (next_vertex <= nv) offset_[next_vertex++] = k;
  nbr_.resize(k);
  left_.resize(k);
  right_.resize(k);
  len_.resize(k);
  adj_ = std::move(adj);
  // Per-vertex state in memory advised for huge pages; touched_ and reached_
  // reserved at their bound (#V) so that they never reallocate (untouched
  // reserved pages cost nothing).
  detail::assign_huge(dist_, nv, kInf);
  detail::assign_huge(source_, nv, -1);
  detail::assign_huge(slot_, nv, kUnqueued);
  detail::reserve_huge(touched_, nv);
  detail::reserve_huge(reached_, nv);
}

GeodesicSolver::GeodesicSolver(const GeodesicSolver& o)
    : method_(o.method_), radius_(o.radius_), adj_(o.adj_), heap_(o.heap_) {
  const std::size_t nv = o.dist_.size();
  detail::copy_huge(dist_, o.dist_.begin(), o.dist_.end());
  detail::copy_huge(source_, o.source_.begin(), o.source_.end());
  detail::copy_huge(slot_, o.slot_.begin(), o.slot_.end());
  detail::reserve_huge(touched_, nv);
  touched_.assign(o.touched_.begin(), o.touched_.end());
  detail::reserve_huge(reached_, nv);
  reached_.assign(o.reached_.begin(), o.reached_.end());
}

GeodesicSolver::GeodesicSolver(const GeodesicSolver& o, FreshTag)
    : method_(o.method_), radius_(o.radius_), adj_(o.adj_) {
  const std::size_t nv = static_cast<std::size_t>(num_vertices());
  detail::assign_huge(dist_, nv, kInf);
  detail::assign_huge(source_, nv, -1);
  detail::assign_huge(slot_, nv, kUnqueued);
  detail::reserve_huge(touched_, nv);
  detail::reserve_huge(reached_, nv);
}

GeodesicSolver GeodesicSolver::fresh() const { return GeodesicSolver(*this, FreshTag{}); }

void GeodesicSolver::reset() {
  for (int v : touched_) {
    dist_[v] = kInf;
    source_[v] = -1;
    slot_[v] = kUnqueued;
  }
  touched_.clear();
  reached_.clear();
  heap_.clear();
}

void GeodesicSolver::solve(const std::vector<int>& sources) { solve(sources, radius_); }

void GeodesicSolver::solve(const std::vector<int>& sources, double radius) {
  if (std::isnan(radius) || radius < 0)
    throw InvalidInputError("geodesics: radius must be >= 0 (got " + std::to_string(radius) + ")");
  reset();
  const int nv = num_vertices();
  for (std::size_t i = 0; i < sources.size(); ++i) {
    const int s = sources[i];
    if (s < 0 || s >= nv)
      throw InvalidInputError("geodesics: source " + std::to_string(s) + " is not a vertex (mesh has " +
                              std::to_string(nv) + " vertices)");
    if (dist_[s] == 0) continue;  // duplicate source: the first occurrence wins
    dist_[s] = 0;
    source_[s] = static_cast<int>(i);
    touched_.push_back(s);
    heap_push(heap_, slot_.data(), 0.0, s);
  }
  if (method_ == Method::dijkstra)
    dijkstra(sources, radius);
  else
    fast_marching(sources, radius);
  // Tentative values beyond the radius are not distances: clear them.
  for (int v : touched_)
    if (slot_[v] != kFrozen) {
      dist_[v] = kInf;
      source_[v] = -1;
    }
}

void GeodesicSolver::dijkstra(const std::vector<int>&, double radius) {
  const int* offset_ = adj_->offset.data();
  const int* nbr_ = adj_->nbr.data();
  const double* len_ = adj_->len.data();
  double* dist = dist_.data();
  int* source = source_.data();
  int* slot = slot_.data();
  while (!heap_.empty()) {
    if (item_distance(heap_.front()) > radius) break;
    const HeapItem top = heap_pop(heap_, slot);
    const double d = item_distance(top);
    const int v = item_vertex(top);
    reached_.push_back(v);
    for (int k = offset_[v]; k < offset_[v + 1]; ++k) {
      const int n = nbr_[k];
      if (slot[n] == kFrozen) continue;
      const double nd = d + len_[k];
      if (nd < dist[n]) {
        if (dist[n] == kInf) touched_.push_back(n);
        dist[n] = nd;
        source[n] = source[v];
        heap_push(heap_, slot, nd, n);
      }
    }
  }
}

void GeodesicSolver::fast_marching(const std::vector<int>&, double radius) {
  const double* pos = adj_->pos.data();
  const int* offset_ = adj_->offset.data();
  const int* nbr_ = adj_->nbr.data();
  const int* left_ = adj_->left.data();
  const int* right_ = adj_->right.data();
  const double* len_ = adj_->len.data();
  double* dist = dist_.data();
  int* source = source_.data();
  int* slot = slot_.data();
  while (!heap_.empty()) {
    if (item_distance(heap_.front()) > radius) break;
    const HeapItem top = heap_pop(heap_, slot);
    const double d = item_distance(top);
    const int v = item_vertex(top);
    reached_.push_back(v);
    const int src = source[v];
    for (int k = offset_[v]; k < offset_[v + 1]; ++k) {
      const int n = nbr_[k];
      if (slot[n] == kFrozen) continue;
      double nd = d + len_[k];
      for (int w : {left_[k], right_[k]}) {
        // Two fronts of different sources are never combined in one triangle:
        // their virtual sources differ, and mixing them underestimates.
        if (w < 0 || slot[w] != kFrozen || source[w] != src) continue;
        const double t = triangle_update(pos, n, v, w, d, dist[w]);
        if (t < nd) nd = t;
      }
      if (nd < dist[n]) {
        if (dist[n] == kInf) {
          touched_.push_back(n);
          // n is now on the front and will be frozen within about a front's
          // width of pops: ask for its adjacency slots now. Popped vertices
          // come in front order, not index order, so the slot arrays (3 MB at
          // 50k triangles, beyond L2) are otherwise a cache miss per array
          // at every pop. Hints only: nothing is read or changed.
          const int o = offset_[n];
          __builtin_prefetch(nbr_ + o);
          __builtin_prefetch(len_ + o);
          __builtin_prefetch(left_ + o);
          __builtin_prefetch(right_ + o);
        }
        dist[n] = nd;
        source[n] = src;
        heap_push(heap_, slot, nd, n);
      }
    }
  }
}

DistanceField geodesic_distance(const Mesh& mesh, const std::vector<VertexHandle>& sources,
                                const GeodesicParams& params) {
  GeodesicSolver solver(mesh, params);
  std::vector<int> ids;
  ids.reserve(sources.size());
  for (auto s : sources) {
    if (!s.is_valid() || s.idx() >= static_cast<int>(mesh.n_vertices()))
      throw InvalidInputError("geodesic_distance: invalid source vertex handle " + std::to_string(s.idx()));
    ids.push_back(s.idx());
  }
  solver.solve(ids);
  return solver.field();
}

DiameterResult approximate_diameters(const Mesh& mesh, GeodesicSolver& solver, int threads, bool refine) {
  const int nv = solver.num_vertices();
  if (nv != static_cast<int>(mesh.n_vertices()))
    throw InvalidInputError("approximate_diameters: the solver was built for another mesh");
  DiameterResult r;
  detail::assign_huge(r.component, nv, -1);
  detail::assign_huge(r.f1, nv, kInf);
  detail::assign_huge(r.f2, nv, kInf);
  // Components are labelled by a depth-first search from their lowest vertex,
  // and counted; then one ascending scan lists each component's vertices in
  // increasing index (no sort), into vectors of their exact size.
  std::vector<int> stack, sizes;
  detail::reserve_huge(stack, nv);
  for (int s = 0; s < nv; ++s) {
    if (r.component[s] >= 0 || solver.begin(s) == solver.end(s)) continue;
    const int c = static_cast<int>(sizes.size());
    int size = 0;
    r.component[s] = c;
    stack.assign(1, s);
    while (!stack.empty()) {
      const int v = stack.back();
      stack.pop_back();
      ++size;
      for (int k = solver.begin(v); k < solver.end(v); ++k) {
        const int n = solver.neighbor(k);
        if (r.component[n] < 0) {
          r.component[n] = c;
          stack.push_back(n);
        }
      }
    }
    sizes.push_back(size);
  }
  r.components.resize(sizes.size());
  for (std::size_t c = 0; c < sizes.size(); ++c) {
    r.components[c].component = static_cast<int>(c);
    detail::reserve_huge(r.components[c].vertices, static_cast<std::size_t>(sizes[c]));
  }
  for (int v = 0; v < nv; ++v)
    if (r.component[v] >= 0) r.components[static_cast<std::size_t>(r.component[v])].vertices.push_back(v);
  // Area-weighted centroids of the components.
  const std::size_t nc = r.components.size();
  std::vector<Vec3> weighted(nc, Vec3(0, 0, 0));
  std::vector<double> area(nc, 0.0);
  for (auto f : mesh.faces()) {
    auto it = mesh.cfv_iter(f);
    const auto a = *it, b = *++it, c = *++it;
    const int comp = r.component[a.idx()];
    if (comp < 0) continue;
    const Vec3 pa = mesh.point(a), pb = mesh.point(b), pc = mesh.point(c);
    const double ar = 0.5 * ((pb - pa) % (pc - pa)).norm();
    weighted[comp] += ar * (pa + pb + pc) / 3.0;
    area[comp] += ar;
  }
  auto argmax_of = [](const std::vector<double>& dist, const std::vector<int>& verts) {
    int best = verts.front();
    for (int v : verts)
      if (dist[v] > dist[best]) best = v;
    return best;
  };
  r.f1_order.resize(nc);
  r.f2_order.resize(nc);
  std::unique_ptr<GeodesicSolver> helper;  // second solver for the concurrent sweep (shares the adjacency)
  for (std::size_t c = 0; c < nc; ++c) {
    Diameter& d = r.components[c];
    Vec3 centroid(0, 0, 0);
    if (area[c] > 0) {
      centroid = weighted[c] / area[c];
    } else {
      for (int v : d.vertices) centroid += mesh.point(VertexHandle(v));
      centroid /= static_cast<double>(d.vertices.size());
    }
    double best = kInf;
    // The vertex farthest (Euclidean) from the centroid starts the second
    // double sweep (see below).
    int far = -1;
    double far_e = -1;
    for (int v : d.vertices) {
      const double e = (mesh.point(VertexHandle(v)) - centroid).sqrnorm();
      if (e < best) {
        best = e;
        d.v0 = v;
      }
      if (e > far_e) {
        far_e = e;
        far = v;
      }
    }
    // Second double sweep, from `far`, when that vertex is not already near
    // v1 or v2: the sweep from v0 can stop at a local optimum (on an ellipsoid
    // v0 is an end of the shortest axis, and the sweep never leaves that
    // axis). The longer of the two diameters is kept. `second` runs its first
    // two searches; when `need_f2` it also runs the third (f2 from b2).
    struct Second {
      int b1 = -1, b2 = -1;
      double length = -1;
      std::vector<double> f1, f2;  // per position in d.vertices
      std::vector<int> f1_order, f2_order;
      bool has_f2 = false;
    } sb;
    auto second_sweep = [&](GeodesicSolver& s, const std::function<bool(double)>& need_f2) {
      s.solve({far}, kInf);
      sb.b1 = argmax_of(s.distances(), d.vertices);
      s.solve({sb.b1}, kInf);
      sb.b2 = argmax_of(s.distances(), d.vertices);
      sb.length = s.distances()[sb.b2];
      detail::assign_huge(sb.f1, d.vertices.size(), 0.0);
      for (std::size_t i = 0; i < d.vertices.size(); ++i) sb.f1[i] = s.distances()[d.vertices[i]];
      sb.f1_order = s.reached();
      if (!need_f2(sb.length)) return;
      s.solve({sb.b2}, kInf);
      detail::assign_huge(sb.f2, d.vertices.size(), 0.0);
      for (std::size_t i = 0; i < d.vertices.size(); ++i) sb.f2[i] = s.distances()[d.vertices[i]];
      sb.f2_order = s.reached();
      sb.has_f2 = true;
    };
    const bool concurrent = refine && threads >= 2 && d.vertices.size() >= kConcurrentMinVertices;
    // Concurrent form: the second sweep runs speculatively on a helper thread
    // while this one runs the first; its third search starts only when its
    // diameter beats the first one's (known after the first's second search).
    // The decision below is the sequential one, so the result is the same.
    std::promise<double> first_length;
    std::thread worker;
    std::exception_ptr worker_error;
    if (concurrent) {
      if (!helper) helper = std::make_unique<GeodesicSolver>(solver);
      std::shared_future<double> first = first_length.get_future().share();
      worker = std::thread([&, first] {
        const double start = thread_cpu_seconds();
        try {
          second_sweep(*helper, [&](double lb) { return lb > first.get(); });
        } catch (...) {
          worker_error = std::current_exception();
        }
        r.helper_cpu_seconds += thread_cpu_seconds() - start;
      });
      detail::place_beside(worker);
    }
    // Double sweep from v0 (thesis eq. 5.1-5.3).
    bool length_sent = false;
    try {
      solver.solve({d.v0}, kInf);
      d.v1 = argmax_of(solver.distances(), d.vertices);
      solver.solve({d.v1}, kInf);
      d.v2 = argmax_of(solver.distances(), d.vertices);
      d.length = solver.distances()[d.v2];
      if (concurrent) first_length.set_value(d.length);
      length_sent = true;
      for (int v : d.vertices) r.f1[v] = solver.distances()[v];
      r.f1_order[c] = solver.reached();
      solver.solve({d.v2}, kInf);
      for (int v : d.vertices) r.f2[v] = solver.distances()[v];
      r.f2_order[c] = solver.reached();
    } catch (...) {
      if (concurrent) {
        if (!length_sent) first_length.set_value(kInf);  // lets the worker finish
        worker.join();
      }
      throw;
    }
    if (concurrent) {
      worker.join();
      if (worker_error) std::rethrow_exception(worker_error);
    }
    const double near = 0.05 * d.length;
    if (refine && r.f1[far] > near && r.f2[far] > near) {
      if (!concurrent) second_sweep(solver, [&](double lb) { return lb > d.length; });
      if (sb.length > d.length) {
        d.v1 = sb.b1;
        d.v2 = sb.b2;
        d.length = sb.length;
        r.f1_order[c].swap(sb.f1_order);
        r.f2_order[c].swap(sb.f2_order);
        for (std::size_t i = 0; i < d.vertices.size(); ++i) {
          r.f1[d.vertices[i]] = sb.f1[i];
          r.f2[d.vertices[i]] = sb.f2[i];
        }
      }
    }
  }
  return r;
}

}  // namespace reeb::geodesics
