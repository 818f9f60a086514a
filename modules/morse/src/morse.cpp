#include "reeb/morse/morse.h"

#include <algorithm>
#include <chrono>
#include <ctime>
#include <cmath>
#include <cstdint>
#include <exception>
#include <limits>
#include <memory>
#include <numeric>
#include <string>
#include <thread>

#include "reeb/geodesics/heap.h"
#include "reeb/mesh/attributes.h"
#include "reeb/mesh/big_vector.h"
#include "reeb/mesh/errors.h"
#include "reeb/mesh/threads.h"

namespace reeb::morse {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// CPU time of the calling thread (helper threads measure their own and add
// it): unlike wall-clock time this does not count time lost to other processes.
double thread_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

double wall_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

struct Lap {
  double cpu = 0, wall = 0;
};

class Stopwatch {
 public:
  Lap lap() {
    const double cpu = thread_seconds(), wall = wall_seconds();
    const Lap l{cpu - cpu_, wall - wall_};
    cpu_ = cpu;
    wall_ = wall;
    return l;
  }

 private:
  double cpu_ = thread_seconds(), wall_ = wall_seconds();
};

// Below this many vertices a component's extrema stay on one thread.
constexpr std::size_t kConcurrentMinVertices = 2000;

// Slope given to a filled pit of the distance to the features, per vertex,
// relative to the largest distance: far above rounding (1e-16), far below
// any distance the later steps compare (f_I differences of 1e-3 and more).
constexpr double kFillStep = 1e-9;

template <class V>
int find(V& parent, int x) {
  while (parent[x] != x) {
    parent[x] = parent[parent[x]];
    x = parent[x];
  }
  return x;
}

// Positions in `vertices` sorted by increasing (f, vertex index), i.e. by below().
// Sorts contiguous (value, index) pairs: no indirection in the comparisons.
std::vector<int> ascending_order(const std::vector<double>& f, const std::vector<int>& vertices,
                                 const std::vector<int>& local) {
  detail::BigVector<std::pair<double, int>> keys(vertices.size());
  for (std::size_t i = 0; i < vertices.size(); ++i) keys[i] = {f[vertices[i]], vertices[i]};
  std::sort(keys.begin(), keys.end());
  std::vector<int> order;
  detail::assign_huge(order, vertices.size(), 0);
  for (std::size_t i = 0; i < keys.size(); ++i) order[i] = local[keys[i].second];
  return order;
}

// Insertion sort of `keys` (unique pairs), O(n + inversions), for keys that
// are nearly in order. Gives up past 8n moves and returns false (`keys` is
// then still a permutation of its input, partly sorted).
bool insertion_sort_bounded(detail::BigVector<std::pair<double, int>>& keys) {
  const std::size_t n = keys.size();
  std::size_t moves = 0;
  const std::size_t limit = 8 * n;
  for (std::size_t i = 1; i < n; ++i) {
    const auto x = keys[i];
    std::size_t j = i;
    while (j > 0 && x < keys[j - 1]) {
      keys[j] = keys[j - 1];
      --j;
      if (++moves > limit) {
        keys[j] = x;
        return false;
      }
    }
    keys[j] = x;
  }
  return true;
}

// ascending_order() from `visit`, a permutation of `vertices` that is nearly
// in (f, index) order: the order in which the geodesic search of f froze the
// vertices (fast marching can freeze a vertex below the one before it, rarely
// and nearby). Insertion sort, O(n + inversions); past 8n moves it falls back
// to std::sort. The keys are unique pairs, so the result is exactly
// ascending_order()'s.
std::vector<int> ascending_order_from(const std::vector<double>& f, const std::vector<int>& visit,
                                      const std::vector<int>& local) {
  const std::size_t n = visit.size();
  detail::BigVector<std::pair<double, int>> keys(n);
  for (std::size_t i = 0; i < n; ++i) keys[i] = {f[visit[i]], visit[i]};
  if (!insertion_sort_bounded(keys)) std::sort(keys.begin(), keys.end());
  std::vector<int> order;
  detail::assign_huge(order, n, 0);
  for (std::size_t i = 0; i < n; ++i) order[i] = local[keys[i].second];
  return order;
}

// Min-queue of distinct integers in [0, n): a bitmap with one summary level
// per factor of 64 (a set bit above = a non-empty word below). push, pop_min
// O(log_64 n). For a flood whose keys have been ranked beforehand.
class RankQueue {
 public:
  explicit RankQueue(std::size_t n) {
    std::size_t words = n;
    do {
      words = (words + 63) / 64;
      levels_.emplace_back(words, 0);
    } while (words > 1);
  }
  bool empty() const { return levels_.back()[0] == 0; }
  void push(std::size_t r) {
    for (auto& level : levels_) {
      std::uint64_t& w = level[r >> 6];
      const bool was_empty = w == 0;
      w |= std::uint64_t(1) << (r & 63);
      if (!was_empty) return;
      r >>= 6;
    }
  }
  std::size_t pop_min() {
    std::size_t r = 0;
    for (std::size_t l = levels_.size(); l-- > 0;)
      r = 64 * r + static_cast<std::size_t>(__builtin_ctzll(levels_[l][r]));
    std::size_t i = r;
    for (auto& level : levels_) {
      std::uint64_t& w = level[i >> 6];
      w &= ~(std::uint64_t(1) << (i & 63));
      if (w != 0) break;
      i >>= 6;
    }
    return r;
  }

 private:
  std::vector<detail::BigVector<std::uint64_t>> levels_;
};

// 0-dimensional persistence of the super-level sets of `f` (when `maxima`)
// or of its sub-level sets, over `vertices` (sorted by index).
// `local` (#V) maps the vertices of `vertices` to their position and every
// other vertex to -1; `ascending` is ascending_order(f, vertices, local).
// `Identity`: `vertices` is 0, 1, ..., #V - 1 (one component, no isolated
// vertex), so `local` and `vertices` are the identity and are not read.
template <bool Identity>
void sweep_impl(const geodesics::GeodesicSolver& adj, const std::vector<double>& f, const std::vector<int>& vertices,
                const std::vector<int>& local, const std::vector<int>& ascending, bool maxima,
                std::vector<Extremum>& out) {
  const int n = static_cast<int>(vertices.size());
  auto global = [&](int i) { return Identity ? i : vertices[i]; };
  // "Earlier" = higher for maxima, lower for minima.
  auto earlier = [&](int a, int b) {
    return maxima ? below(f, global(b), global(a)) : below(f, global(a), global(b));
  };
  detail::BigVector<int> parent(n, -1), birth(n, -1);
  detail::BigVector<int> slot(n, -1);  // index in `out` of the extremum born at local vertex i
  for (int step = 0; step < n; ++step) {
    const int i = maxima ? ascending[n - 1 - step] : ascending[step];
    const int v = global(i);
    int root = -1;
    for (int k = adj.begin(v); k < adj.end(v); ++k) {
      const int j = Identity ? adj.neighbor(k) : local[adj.neighbor(k)];
      if (j < 0 || parent[j] < 0) continue;
      int r = find(parent, j);
      if (root < 0) {
        root = r;
      } else if (r != root) {
        // Elder rule: the component whose extremum came first survives.
        const bool root_older = earlier(birth[root], birth[r]);
        const int young = root_older ? r : root;
        const int old = root_older ? root : r;
        out[slot[birth[young]]].persistence = std::abs(f[global(birth[young])] - f[v]);
        parent[young] = old;
        root = old;
      }
    }
    if (root < 0) {
      parent[i] = i;
      birth[i] = i;
      slot[i] = static_cast<int>(out.size());
      out.push_back({v, maxima, kInf});
    } else {
      parent[i] = root;
    }
  }
}

void sweep(const geodesics::GeodesicSolver& adj, const std::vector<double>& f, const std::vector<int>& vertices,
           const std::vector<int>& local, const std::vector<int>& ascending, bool maxima,
           std::vector<Extremum>& out) {
  const bool identity = static_cast<int>(vertices.size()) == adj.num_vertices() &&
                        (vertices.empty() || vertices.back() == adj.num_vertices() - 1);
  if (identity)
    sweep_impl<true>(adj, f, vertices, local, ascending, maxima, out);
  else
    sweep_impl<false>(adj, f, vertices, local, ascending, maxima, out);
}

// True when the lowest vertex of `vertices` in (f, index) order is the only
// one with no neighbour below it (a connected vertex set). The sub-level sets
// then stay connected as they grow: the minima sweep would report just that
// vertex, with infinite persistence, and never merge anything. O(E) at most;
// usually one or two neighbours are read per vertex.
bool single_minimum(const geodesics::GeodesicSolver& adj, const std::vector<double>& f,
                    const std::vector<int>& vertices) {
  int minima = 0;
  for (int v : vertices) {
    bool lower = false;
    for (int k = adj.begin(v); k < adj.end(v) && !lower; ++k) lower = below(f, adj.neighbor(k), v);
    if (!lower && ++minima > 1) return false;
  }
  return true;
}

// True when some vertex of `verts` that is not a source has no neighbour
// below it in (d, index) order: a local minimum of the distance d to the
// sources other than a source. Exact geodesic distance has none; the fast
// marching one has a few on rough (noisy) meshes, 0.5-1 % of the diagonal
// from a source, and each would become a maximum of f that is no feature.
bool has_spurious_minima(const geodesics::GeodesicSolver& adj, const std::vector<int>& verts,
                         const std::vector<char>& source, const std::vector<double>& d) {
  for (int v : verts) {
    if (source[v]) continue;
    bool lower = false;
    for (int k = adj.begin(v); k < adj.end(v) && !lower; ++k) lower = below(d, adj.neighbor(k), v);
    if (!lower) return true;
  }
  return false;
}

// Priority flood of d from the sources (ascending (d, index)): a vertex reached
// from u with (d, index) not above u's is raised to d[u] + step, so every
// non-source vertex ends with a neighbour strictly below it (pits are filled
// to their spill level, with a slope of `step` per vertex). Vertices outside
// any pit keep their value. Returns the number of raised vertices. O(V log V).
int fill_spurious_minima(const geodesics::GeodesicSolver& adj, const std::vector<int>& sources,
                         detail::BigVector<char>& visited, std::vector<double>& d, double step) {
  geodesics::QuaternaryHeap<double> heap;
  for (int s : sources) {
    visited[s] = 1;
    heap.push(d[s], s);
  }
  int raised = 0;
  while (!heap.empty()) {
    const int u = heap.pop().second;
    for (int k = adj.begin(u); k < adj.end(u); ++k) {
      const int n = adj.neighbor(k);
      if (visited[n]) continue;
      visited[n] = 1;
      if (!below(d, u, n)) {
        d[n] = d[u] + step;
        ++raised;
      }
      heap.push(d[n], n);
    }
  }
  return raised;
}

void reflood(const geodesics::GeodesicSolver& adj, const std::vector<int>& seeds, bool upward, int connected,
             std::vector<int>& order) {
  const int n = adj.num_vertices();
  geodesics::QuaternaryHeap<int> heap;  // (key, vertex): key = rank (upward) or -rank (downward)
  detail::BigVector<char> queued(n, 0);
  for (int s : seeds)
    if (!queued[s]) {
      queued[s] = 1;
      heap.push(upward ? order[s] : -order[s], s);
    }
  std::vector<int> next;
  detail::copy_huge(next, order.begin(), order.end());
  int rank = upward ? 0 : connected - 1;
  while (!heap.empty()) {
    const int v = heap.pop().second;
    next[v] = upward ? rank++ : rank--;
    for (int k = adj.begin(v); k < adj.end(v); ++k) {
      const int u = adj.neighbor(k);
      if (queued[u]) continue;
      queued[u] = 1;
      heap.push(upward ? order[u] : -order[u], u);
    }
  }
  order.swap(next);
}

// Repair passes of the flood order at most (each pass is one downward and, if
// needed, one upward flood; one pass sufficed on every measured mesh).
constexpr int kRepairPasses = 4;

// True when a vertex with neighbours that is not a feature has no neighbour above it in `order`.
bool has_extra_maxima(const geodesics::GeodesicSolver& adj, const std::vector<int>& order,
                      const std::vector<char>& feature) {
  for (int v = 0; v < adj.num_vertices(); ++v) {
    if (feature[v] || adj.begin(v) == adj.end(v)) continue;
    bool upper = false;
    for (int k = adj.begin(v); k < adj.end(v) && !upper; ++k) upper = order[adj.neighbor(k)] > order[v];
    if (!upper) return true;
  }
  return false;
}

// True when `order` has more local minima (over vertices with neighbours) than `components`.
bool has_extra_minima(const geodesics::GeodesicSolver& adj, const std::vector<int>& order, int components) {
  int minima = 0;
  for (int v = 0; v < adj.num_vertices(); ++v) {
    if (adj.begin(v) == adj.end(v)) continue;
    bool lower = false;
    for (int k = adj.begin(v); k < adj.end(v) && !lower; ++k) lower = order[adj.neighbor(k)] < order[v];
    if (!lower && ++minima > components) return true;
  }
  return false;
}

// Priority flood of `order` (a permutation; the first `connected` ranks are
// the vertices with neighbours) from `seeds`: upward (lowest rank first,
// new ranks 0, 1, ...) or downward (highest first, new ranks connected - 1,
// connected - 2, ...). Every vertex but a seed gets a neighbour visited
// before it, so the new order has no minima (upward) or maxima (downward)
// other than seeds. Rewrites `order` in place. O(V log V).
void reflood(const geodesics::GeodesicSolver& adj, const std::vector<VertexHandle>& seeds_h, bool upward,
             int connected, std::vector<int>& order) {
  std::vector<int> seeds;
  for (auto v : seeds_h) seeds.push_back(v.idx());
  reflood(adj, seeds, upward, connected, order);
}

}  // namespace

std::vector<Extremum> extrema_persistence(const geodesics::GeodesicSolver& adj, const std::vector<double>& f,
                                          const std::vector<int>& vertices) {
  if (static_cast<int>(f.size()) != adj.num_vertices())
    throw InvalidInputError("extrema_persistence: function has " + std::to_string(f.size()) + " values for " +
                            std::to_string(adj.num_vertices()) + " vertices");
  std::vector<int> sorted = vertices;
  std::sort(sorted.begin(), sorted.end());
  sorted.erase(std::unique(sorted.begin(), sorted.end()), sorted.end());
  std::vector<int> local(adj.num_vertices(), -1);
  for (std::size_t i = 0; i < sorted.size(); ++i) {
    if (sorted[i] < 0 || sorted[i] >= adj.num_vertices())
      throw InvalidInputError("extrema_persistence: " + std::to_string(sorted[i]) + " is not a vertex");
    local[sorted[i]] = static_cast<int>(i);
  }
  std::vector<Extremum> out;
  const std::vector<int> ascending = ascending_order(f, sorted, local);
  sweep(adj, f, sorted, local, ascending, true, out);
  sweep(adj, f, sorted, local, ascending, false, out);
  return out;
}

MorseResult compute_morse_function(Mesh& mesh, const MorseParams& params) {
  if (!(params.epsilon > 0 && params.epsilon <= 1))
    throw InvalidInputError("compute_morse_function: epsilon must be in (0, 1] (got " +
                            std::to_string(params.epsilon) + ")");
  if (!(params.persistence >= 0 && params.persistence <= 1))
    throw InvalidInputError("compute_morse_function: persistence must be in [0, 1] (got " +
                            std::to_string(params.persistence) + ")");
  if (!(params.match_epsilon >= 0 && params.match_epsilon <= 1))
    throw InvalidInputError("compute_morse_function: match_epsilon must be in [0, 1] (got " +
                            std::to_string(params.match_epsilon) + ")");
  if (!(params.witness >= 0 && params.witness <= 1))
    throw InvalidInputError("compute_morse_function: witness must be in [0, 1] (got " +
                            std::to_string(params.witness) + ")");
  if (mesh.n_faces() == 0) throw InvalidInputError("compute_morse_function: the mesh has no faces");

  MorseResult res;
  Stopwatch clock;
  const int nv = static_cast<int>(mesh.n_vertices());
  report_progress(params.progress, "morse: setup", 0);
  geodesics::GeodesicParams gp;
  gp.method = params.method;
  geodesics::GeodesicSolver solver(mesh, gp);
  std::unique_ptr<geodesics::GeodesicSolver> initial_solver;  // custom f_I metric (segmentation, eq. 8.1)
  if (params.initial_edge_length) {
    geodesics::GeodesicParams ip;
    ip.edge_length = params.initial_edge_length;
    initial_solver = std::make_unique<geodesics::GeodesicSolver>(mesh, ip);
  }
  geodesics::GeodesicSolver& fi_solver = initial_solver ? *initial_solver : solver;
  int threads = std::max(1, params.threads);
  const unsigned hw = std::thread::hardware_concurrency();
  if (hw > 0) threads = std::min(threads, static_cast<int>(hw));
  threads = std::min(threads, 2);
  auto record = [&res](double MorseTimings::*step, const Lap& l) {
    res.timings.*step += l.cpu;
    res.wall.*step += l.wall;
  };
  record(&MorseTimings::setup, clock.lap());

  report_progress(params.progress, "morse: diameter", 0);
  geodesics::DiameterResult dr = geodesics::approximate_diameters(mesh, solver, threads, params.second_diameter_sweep);
  record(&MorseTimings::diameter, clock.lap());
  res.timings.diameter += dr.helper_cpu_seconds;

  detail::assign_huge(res.f_initial, nv, 0.0);
  std::vector<char> near1, near2, blocked, is_feature;
  for (auto* a : {&near1, &near2, &blocked, &is_feature}) detail::assign_huge(*a, nv, char(0));
  std::vector<int> local;
  detail::assign_huge(local, nv, -1);
  std::vector<double> filled;  // distance to the features with its pits filled (only when it has pits)
  std::unique_ptr<geodesics::GeodesicSolver> side_solver;  // the helper thread's witness searches
  const std::size_t nc = dr.components.size();
  for (std::size_t c = 0; c < nc; ++c) {
    report_progress(params.progress, "morse: features", static_cast<double>(c) / nc);
    ComponentMorse cm;
    cm.diameter = dr.components[c];
    const auto& verts = cm.diameter.vertices;
    const double diam = cm.diameter.length;

    // F1, F2: extrema of f1, f2, persistence-filtered; then the vertices
    // within the match radius of each side's witnesses (near1, near2), the two
    // halves of F1 ∩ε F2 (eq. 5.5) that do not depend on each other.
    Stopwatch step;
    for (std::size_t i = 0; i < verts.size(); ++i) local[verts[i]] = static_cast<int>(i);
    const double r = params.epsilon * diam;
    const double rm = (params.match_epsilon > 0 ? params.match_epsilon : params.epsilon) * diam;
    std::vector<int> F[2], W[2];  // candidates (persistent extrema) and witnesses
    int found[2] = {0, 0};
    const std::vector<double>* fields[2] = {&dr.f1, &dr.f2};
    std::vector<char>* near[2] = {&near1, &near2};
    const std::vector<int>* visits[2] = {&dr.f1_order[c], &dr.f2_order[c]};
    auto extrema = [&](int i) {
      const std::vector<int> ascending = visits[i]->size() == verts.size()
                                             ? ascending_order_from(*fields[i], *visits[i], local)
                                             : ascending_order(*fields[i], verts, local);
      std::vector<Extremum> ext;
      sweep(solver, *fields[i], verts, local, ascending, true, ext);
      // f1, f2 are distances from one vertex: usually their only minimum.
      if (single_minimum(solver, *fields[i], verts))
        ext.push_back({verts[ascending.front()], false, kInf});
      else
        sweep(solver, *fields[i], verts, local, ascending, false, ext);
      found[i] = static_cast<int>(ext.size());
      for (const auto& e : ext) {
        if (params.persistence == 0 || e.persistence > params.persistence * diam) F[i].push_back(e.vertex);
        if (params.persistence == 0 || e.persistence > params.witness * params.persistence * diam)
          W[i].push_back(e.vertex);
      }
    };
    // The bounded search from side i's witnesses, on solver `s` (only this
    // side's `near` array is written).
    auto near_witnesses = [&](int i, geodesics::GeodesicSolver& s) {
      s.solve(W[i], rm);
      for (int v : s.reached())
        if (s.distances()[v] < rm || diam == 0) (*near[i])[v] = 1;
    };
    if (threads >= 2 && verts.size() >= kConcurrentMinVertices) {
      // f1 and f2 are independent: f2's side on a helper thread (sweep() only
      // reads the shared adjacency, `local` and the fields; the helper's
      // search runs on a solver of its own).
      double helper_cpu = 0;
      std::exception_ptr error;
      std::thread worker([&] {
        const double start = thread_seconds();
        try {
          extrema(1);
          if (!side_solver) side_solver = std::make_unique<geodesics::GeodesicSolver>(solver.fresh());
          near_witnesses(1, *side_solver);
        } catch (...) {
          error = std::current_exception();
        }
        helper_cpu = thread_seconds() - start;
      });
      detail::place_beside(worker);
      try {
        extrema(0);
        near_witnesses(0, solver);
      } catch (...) {
        worker.join();
        throw;
      }
      worker.join();
      if (error) std::rethrow_exception(error);
      res.timings.extrema += helper_cpu;
    } else {
      extrema(0);
      extrema(1);
      near_witnesses(0, solver);
      near_witnesses(1, solver);
    }
    cm.f1_extrema = found[0];
    cm.f2_extrema = found[1];
    cm.f1_kept = static_cast<int>(F[0].size());
    cm.f2_kept = static_cast<int>(F[1].size());
    record(&MorseTimings::extrema, step.lap());

    // F1 ∩ε F2 (eq. 5.5), then the features by blocking searches.
    std::vector<int> candidates;
    for (int i = 0; i < 2; ++i)
      for (int v : F[i])
        if (near1[v] && near2[v]) candidates.push_back(v);
    std::sort(candidates.begin(), candidates.end());
    candidates.erase(std::unique(candidates.begin(), candidates.end()), candidates.end());
    std::sort(candidates.begin(), candidates.end(), [&](int a, int b) {
      const double sa = dr.f1[a] + dr.f2[a], sb = dr.f1[b] + dr.f2[b];
      return sa > sb || (sa == sb && a < b);
    });
    // Features are farther apart than ε (third condition) and than the match
    // radius: the F1 and F2 extrema of one blunt tip can be up to rm apart, and
    // both are candidates; with a blocking radius below rm both would be kept.
    const double rb = std::max(r, rm);
    auto accept = [&](int v) {
      cm.features.push_back(v);
      solver.solve({v}, rb);
      for (int u : solver.reached()) blocked[u] = 1;
      // Never two adjacent features, even where an edge is longer than ε · D
      // (coarse meshes): of two adjacent f_I = 1 vertices the flood would
      // visit one before the other, which would then not be a maximum of f.
      for (int k = solver.begin(v); k < solver.end(v); ++k) blocked[solver.neighbor(k)] = 1;
    };
    accept(cm.diameter.v1);
    if (cm.diameter.v2 != cm.diameter.v1) accept(cm.diameter.v2);  // always a feature, even within ε of v1
    for (int v : candidates)
      if (!blocked[v]) accept(v);
    record(&MorseTimings::intersection, step.lap());

    // f_I = 1 - δ_n(·, nearest feature) (eq. 5.6-5.7), normalized by the component's maximum.
    fi_solver.solve(cm.features, kInf);
    const std::vector<double>* dist = &fi_solver.distances();
    double dmax = 0;
    for (int v : verts) dmax = std::max(dmax, (*dist)[v]);
    // Maxima of f must be the features (§5.2.2): fill the pits of the
    // discrete distance first (they are rare, so the common case copies nothing).
    for (int v : cm.features) is_feature[v] = 1;
    if (params.fill_pits && dmax > 0 && has_spurious_minima(fi_solver, verts, is_feature, *dist)) {
      detail::copy_huge(filled, dist->begin(), dist->end());
      detail::BigVector<char> visited(nv, 0);
      cm.filled_vertices = fill_spurious_minima(fi_solver, cm.features, visited, filled, kFillStep * dmax);
      dist = &filled;
      for (int v : verts) dmax = std::max(dmax, filled[v]);
    }
    for (int v : cm.features) is_feature[v] = 0;
    for (int v : verts) res.f_initial[v] = dmax > 0 ? 1.0 - (*dist)[v] / dmax : 1.0;
    record(&MorseTimings::initial, step.lap());

    for (int v : cm.features) res.features.push_back(VertexHandle(v));
    res.diameter = std::max(res.diameter, diam);
    res.components.push_back(std::move(cm));
  }
  clock.lap();

  // Algorithm 1: f_I-driven flood from argmin f_I of each component.
  report_progress(params.progress, "morse: flood", 0);
  detail::assign_huge(res.order, nv, -1);
  detail::assign_huge(res.f, nv, 0.0);
  {
    detail::BigVector<char> queued(nv, 0);
    for (auto& cm : res.components) {
      int m = cm.diameter.vertices.front();
      for (int v : cm.diameter.vertices)
        if (below(res.f_initial, v, m)) m = v;
      cm.minimum = m;
    }
    // The flood pops the queued vertex of least (f_I, index). With one
    // component, the f_I search froze its vertices in nearly decreasing f_I,
    // so (f_I, index) ranks come from an insertion sort of the reversed freeze
    // order, and a bitmap of ranks replaces the heap: the same pops in the
    // same order. Otherwise (or when that order is far from sorted) the heap.
    const std::vector<int>& frozen = fi_solver.reached();
    bool ranked = false;
    detail::BigVector<std::pair<double, int>> keys;
    if (res.components.size() == 1 && frozen.size() == res.components[0].diameter.vertices.size()) {
      keys.resize(frozen.size());
      for (std::size_t i = 0, n = frozen.size(); i < n; ++i) {
        const int v = frozen[n - 1 - i];
        keys[i] = {res.f_initial[v], v};
      }
      ranked = insertion_sort_bounded(keys);
    }
    int rank = 0;
    if (ranked) {
      detail::BigVector<int> rank_of(nv, -1);
      for (std::size_t i = 0; i < keys.size(); ++i) rank_of[keys[i].second] = static_cast<int>(i);
      RankQueue queue(keys.size());
      const int m = res.components[0].minimum;
      queue.push(rank_of[m]);
      queued[m] = 1;
      while (!queue.empty()) {
        const int v = keys[queue.pop_min()].second;
        res.order[v] = rank++;
        for (int k = solver.begin(v); k < solver.end(v); ++k) {
          const int n = solver.neighbor(k);
          if (queued[n]) continue;
          queued[n] = 1;
          queue.push(rank_of[n]);
        }
      }
    } else {
      geodesics::QuaternaryHeap<double> heap;
      for (const auto& cm : res.components) {
        heap.push(res.f_initial[cm.minimum], cm.minimum);
        queued[cm.minimum] = 1;
      }
      while (!heap.empty()) {
        const int v = heap.pop().second;
        res.order[v] = rank++;
        for (int k = solver.begin(v); k < solver.end(v); ++k) {
          const int n = solver.neighbor(k);
          if (queued[n]) continue;
          queued[n] = 1;
          heap.push(res.f_initial[n], n);
        }
      }
    }
    const int connected = rank;
    // Isolated vertices (no face) come last, in index order.
    for (int v = 0; v < nv; ++v)
      if (res.order[v] < 0) res.order[v] = rank++;
    // The flood leaves a few maxima that are no features on rough meshes (a
    // vertex whose only upper neighbour in f_I was reached first, from its
    // other side). Repair: a downward flood of the order from the features
    // (every other vertex then has a higher neighbour), then an upward one
    // from each component's lowest vertex (one minimum again), until both
    // hold; the last pass is always upward. Local: the passes reorder only
    // around the offending vertices.
    if (params.fill_pits) {
      std::vector<char> feature;
      detail::assign_huge(feature, nv, char(0));
      for (auto v : res.features) feature[v.idx()] = 1;
      for (int pass = 0; pass < kRepairPasses && has_extra_maxima(solver, res.order, feature); ++pass) {
        reflood(solver, res.features, false, connected, res.order);
        if (!has_extra_minima(solver, res.order, static_cast<int>(res.components.size()))) break;
        std::vector<int> lowest;
        for (const auto& cm : res.components) {
          int m = cm.diameter.vertices.front();
          for (int v : cm.diameter.vertices)
            if (res.order[v] < res.order[m]) m = v;
          lowest.push_back(m);
        }
        reflood(solver, lowest, true, connected, res.order);
      }
      for (auto& cm : res.components)
        for (int v : cm.diameter.vertices)
          if (res.order[v] < res.order[cm.minimum]) cm.minimum = v;
    }
    for (int v = 0; v < nv; ++v) res.f[v] = static_cast<double>(res.order[v]) / nv;
  }
  record(&MorseTimings::flood, clock.lap());

  if (params.classify) res.critical = classify_critical(solver, res.f);
  record(&MorseTimings::classify, clock.lap());

  auto p_fi = publish(mesh, attr::morse_f_initial);
  auto p_f = publish(mesh, attr::morse_f);
  auto p_order = publish(mesh, attr::morse_order);
  auto p_feat = publish(mesh, attr::morse_feature);
  for (auto v : mesh.vertices()) {
    const int i = v.idx();
    p_fi[v] = res.f_initial[i];
    p_f[v] = res.f[i];
    p_order[v] = res.order[i];
    p_feat[v] = false;
  }
  if (params.classify) {
    auto p_crit = publish(mesh, attr::morse_critical);
    auto p_mult = publish(mesh, attr::morse_saddle_multiplicity);
    for (auto v : mesh.vertices()) {
      p_crit[v] = static_cast<int>(res.critical.type[v.idx()]);
      p_mult[v] = res.critical.multiplicity[v.idx()];
    }
  }
  for (auto v : res.features) p_feat[v] = true;
  report_progress(params.progress, "morse: done", 1);
  return res;
}

}  // namespace reeb::morse
