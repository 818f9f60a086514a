#include "reeb/reebgraph/reeb_graph.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <memory>
#include <new>
#include <numeric>
#include <string>
#include <utility>

#ifdef __linux__
#include <sys/mman.h>
#endif

#include "reeb/mesh/attributes.h"
#include "reeb/mesh/errors.h"
#include "sweep_util.h"

// Design and invariants: docs/reebgraph.md. In short:
// - Halfedges are OpenMesh's (opposite = h ^ 1, edge = h >> 1). A crossing
//   edge is stored oriented swept -> unswept; the level-set curve through it
//   is walked by `step()`, keeping the face of the current halfedge on the left.
// - Every crossing edge carries a curve label (union-find over curve ids).
//   Curves only merge (union) or split (the smaller side is found by
//   alternating walks and relabelled) at saddles.
// - Each curve root owns exact (compensated) sums over its cut triangles and
//   an `excess` so that #distinct contour vertices = #cut triangles - excess.

namespace reeb::reebgraph {

const char* to_string(NodeType type) {
  switch (type) {
    case NodeType::minimum: return "minimum";
    case NodeType::maximum: return "maximum";
    case NodeType::split_saddle: return "split_saddle";
    case NodeType::merge_saddle: return "merge_saddle";
  }
  return "?";
}

const char* to_string(ChartType type) { return type == ChartType::disk ? "disk" : "annulus"; }

namespace {

using detail::fill_huge;
using detail::reserve_huge;
using detail::sweep_order;

/// Compensated (Knuth two-sum) accumulator: contour sums are long chains of
/// additions and subtractions, plain doubles would drift.
struct Sum {
  double s = 0, c = 0;
  void add(double x) {
    const double t = s + x;
    const double z = t - s;
    c += (s - (t - z)) + (x - z);
    s = t;
  }
  void add(const Sum& o, double sign) {
    add(sign * o.s);
    add(sign * o.c);
  }
  double value() const { return s + c; }
};

void check_input(const Mesh& mesh, const std::vector<double>& f, const ReebParams& params) {
  const std::size_t nv = mesh.n_vertices();
  if (f.size() != nv)
    throw InvalidInputError("reebgraph: f has " + std::to_string(f.size()) + " values for " +
                            std::to_string(nv) + " vertices");
  for (std::size_t i = 0; i < nv; ++i)
    if (!std::isfinite(f[i]))
      throw InvalidInputError("reebgraph: f is not finite at vertex " + std::to_string(i));
  for (std::size_t k = 0; k < params.fields.size(); ++k) {
    const auto* x = params.fields[k];
    if (!x || x->size() != nv)
      throw InvalidInputError("reebgraph: field " + std::to_string(k) + " does not have one value per vertex");
    for (std::size_t i = 0; i < nv; ++i)
      if (!std::isfinite((*x)[i]))
        throw InvalidInputError("reebgraph: field " + std::to_string(k) + " is not finite at vertex " +
                                std::to_string(i));
  }
  if (mesh.n_faces() == 0) throw InvalidInputError("reebgraph: the mesh has no faces");
  if (mesh.has_vertex_status() || mesh.has_face_status()) {
    for (auto v : mesh.all_vertices())
      if (mesh.status(v).deleted())
        throw InvalidInputError("reebgraph: the mesh has deleted vertices (call garbage_collection first)");
    for (auto fh : mesh.all_faces())
      if (mesh.status(fh).deleted())
        throw InvalidInputError("reebgraph: the mesh has deleted faces (call garbage_collection first)");
  }
  std::size_t boundary = 0, isolated = 0;
  for (auto h : mesh.all_halfedges())
    if (mesh.is_boundary(h)) ++boundary;
  for (auto v : mesh.all_vertices())
    if (!mesh.halfedge_handle(v).is_valid()) ++isolated;
  if (boundary)
    throw InvalidInputError("reebgraph: the mesh has boundary (" + std::to_string(boundary) +
                            " boundary edges); cap the holes first (reeb::cap_boundaries)");
  if (isolated)
    throw InvalidInputError("reebgraph: the mesh has " + std::to_string(isolated) +
                            " isolated vertices; remove them first");
}

class Sweep {
 public:
  Sweep(const Mesh& mesh, const std::vector<double>& f, const ReebParams& params, ReebGraph& g)
      : mesh_(mesh), f_(f), params_(params), g_(g) {}

  void run();

 private:
  // ---- mesh ---------------------------------------------------------------
  const Mesh& mesh_;
  const std::vector<double>& f_;
  const ReebParams& params_;
  ReebGraph& g_;
  int nv_ = 0;
  int to(int h) const { return mesh_.to_vertex_handle(HalfedgeHandle(h)).idx(); }
  int nxt(int h) const { return mesh_.next_halfedge_handle(HalfedgeHandle(h)).idx(); }
  int out(int v) const { return mesh_.halfedge_handle(VertexHandle(v)).idx(); }
  // Connectivity in sweep order (vertices are ranks): the neighbours of
  // vertex t in rotation order are nbr_[off_[t] .. off_[t+1]), with
  // face(n_i -> t) = (n_i -> t, t -> n_{i+1}, n_{i+1} -> n_i). A slot is a
  // halfedge t -> n_i: opp_ its opposite slot, face_ its face (OpenMesh index).
  std::vector<int> off_, nbr_, opp_, face_;
  std::vector<Vec3> pos_;                  // positions by rank
  std::vector<std::vector<double>> fld_;   // fields by rank
  std::vector<const double*> fields_;
  int prev_slot(int s, int owner) const { return s == off_[owner] ? off_[owner + 1] - 1 : s - 1; }
  int stride_ = 4;  // sums per curve: perimeter, 3 x weighted midpoint, fields

  // ---- sweep state --------------------------------------------------------
  std::vector<int> rank_, order_;
  std::vector<int> lab_;             // per slot x -> y with x swept: curve id (valid while crossing)
  std::vector<int> nruns_, nupper_;  // per vertex: lower link components, unswept neighbours
  int t_ = 0;                        // sweep step: vertices with rank < t_ are swept

  // ---- curves -------------------------------------------------------------
  std::vector<int> parent_, ufrank_, arc_;
  std::vector<long long> ncut_, excess_;
  std::vector<Sum> sums_;
  std::vector<std::vector<int>> mlist_;  // multi-run vertices possibly touching the curve
  std::vector<std::size_t> mlist_clean_;

  // ---- per-step scratch ---------------------------------------------------
  struct Free {
    void operator()(int* p) const { std::free(p); }
  };
  std::unique_ptr<int[], Free> stamp_, qstamp_;
  int stamp_id_ = 0;
  std::vector<int> nb_, ho_;
  std::vector<char> sw_;
  std::vector<int> w_;                        // W: vertices whose excess contribution is re-evaluated
  std::vector<std::pair<int, int>> runs_tmp_;  // (root, count)

  bool swept(int u) const { return u < t_; }

  // Lower-link components of the unswept neighbour nb_[i] once the current
  // vertex (with d neighbours, swept flags in sw_) is swept: it joins the run
  // of its swept ring neighbours, bridges two runs, or starts a new one.
  int runs_after_sweep(int i, int d) const {
    const int u = nb_[i];
    const bool p = sw_[(i + d - 1) % d], q = sw_[(i + 1) % d];
    int nr = nruns_[u];
    if (p && q)
      nr -= (nupper_[u] == 1) ? 0 : 1;
    else if (!p && !q)
      nr += 1;
    return nr;
  }

  int find(int c) {
    while (parent_[c] != c) {
      parent_[c] = parent_[parent_[c]];
      c = parent_[c];
    }
    return c;
  }
  int new_curve() {
    const int id = static_cast<int>(parent_.size());
    parent_.push_back(id);
    ufrank_.push_back(0);
    arc_.push_back(-1);
    ncut_.push_back(0);
    excess_.push_back(0);
    sums_.resize(sums_.size() + stride_);
    mlist_.emplace_back();
    mlist_clean_.push_back(0);
    return id;
  }
  Sum* sums(int c) { return sums_.data() + static_cast<std::size_t>(c) * stride_; }

  // Adds sign * (contribution of polygon edge bc) to acc.
  void add_edge(Sum* acc, int b, int c, double sign) {
    const Vec3& pb = pos_[b];
    const Vec3& pc = pos_[c];
    const double len = (pb - pc).norm();
    const double sl = sign * len;
    acc[0].add(sl);
    acc[1].add(sl * (pb[0] + pc[0]));
    acc[2].add(sl * (pb[1] + pc[1]));
    acc[3].add(sl * (pb[2] + pc[2]));
    for (std::size_t k = 0; k < fields_.size(); ++k) acc[4 + k].add(sl * (fields_[k][b] + fields_[k][c]));
  }
  void add_curve_edge(int curve, int b, int c, double sign) {
    add_edge(sums(curve), b, c, sign);
    ncut_[curve] += sign > 0 ? 1 : -1;
  }

  int unite(int a, int b) {
    a = find(a);
    b = find(b);
    if (a == b) return a;
    if (ufrank_[a] < ufrank_[b]) std::swap(a, b);
    parent_[b] = a;
    if (ufrank_[a] == ufrank_[b]) ++ufrank_[a];
    ncut_[a] += ncut_[b];
    excess_[a] += excess_[b];
    Sum* sa = sums(a);
    const Sum* sb = sums(b);
    for (int k = 0; k < stride_; ++k) sa[k].add(sb[k], 1.0);
    if (mlist_[a].size() < mlist_[b].size()) std::swap(mlist_[a], mlist_[b]);
    mlist_[a].insert(mlist_[a].end(), mlist_[b].begin(), mlist_[b].end());
    std::vector<int>().swap(mlist_[b]);
    return a;
  }

  // Roots of the lower-link components of u (state: rank < thr is swept), with
  // the number of components on each root, into runs_tmp_.
  void runs_of(int u, int thr) {
    runs_tmp_.clear();
    const int b = off_[u], d = off_[u + 1] - b;
    // Start at an unswept neighbour (if any) so that no run is cut in two.
    int start = -1;
    for (int i = 0; i < d; ++i)
      if (nbr_[b + i] >= thr) {
        start = i;
        break;
      }
    if (start < 0) {  // whole link swept: one run
      runs_tmp_.emplace_back(find(lab_[opp_[b]]), 1);
      return;
    }
    bool in_run = false;
    for (int q = 0; q < d; ++q) {
      const int i = (start + q) % d;
      const bool sw = nbr_[b + i] < thr;
      if (sw && !in_run) {
        const int r = find(lab_[opp_[b + i]]);
        bool found = false;
        for (auto& p : runs_tmp_)
          if (p.first == r) {
            ++p.second;
            found = true;
            break;
          }
        if (!found) runs_tmp_.emplace_back(r, 1);
      }
      in_run = sw;
    }
  }

  void contribution(int u, int thr, long long sign) {
    runs_of(u, thr);
    for (auto& p : runs_tmp_) excess_[p.first] += sign * (p.second - 1);
  }

  void push_lists(int u) {
    for (auto& p : runs_tmp_) {
      auto& l = mlist_[p.first];
      l.push_back(u);
      if (l.size() > 2 * mlist_clean_[p.first] + 32) compact(p.first);
    }
  }
  void compact(int root) {
    auto& l = mlist_[root];
    const int id = ++stamp_id_;
    std::size_t k = 0;
    for (int u : l)
      if (!swept(u) && nruns_[u] >= 2 && stamp_[u] != id) {
        stamp_[u] = id;
        l[k++] = u;
      }
    l.resize(k);
    mlist_clean_[root] = k;
  }

  void record(int v, int curve_root, long long ncut, long long excess, const Sum* s);
  void sweep_vertex(int v);
  void sweep_saddle(int v, int d, int nlow_runs);
  void finish();
};

void Sweep::record(int t, int /*curve_root*/, long long ncut, long long excess, const Sum* s) {
  const int v = order_[t];
  g_.contour_size[v] = ncut > 0 ? static_cast<int>(ncut - excess) : 1;
  const double perim = s ? s[0].value() : 0.0;
  g_.contour_perimeter[v] = perim;
  if (s && perim > 0)
    g_.contour_barycenter[v] = Vec3(s[1].value(), s[2].value(), s[3].value()) / (2.0 * perim);
  else
    g_.contour_barycenter[v] = pos_[t];
  for (std::size_t k = 0; k < fields_.size(); ++k) g_.contour_field_sum[k][v] = s ? s[4 + k].value() : 0.0;
}

void Sweep::run() {
  nv_ = static_cast<int>(mesh_.n_vertices());
  const int nh = static_cast<int>(mesh_.n_halfedges());
  stride_ = 4 + static_cast<int>(params_.fields.size());

  // Unswept neighbours of each vertex (its valence to start with).
  fill_huge(nupper_, nv_, 0);
  for (int h = 0; h < nh; ++h) ++nupper_[to(h ^ 1)];

  sweep_order(f_, order_);
  reserve_huge(rank_, nv_);
  rank_.resize(nv_);
  for (int i = 0; i < nv_; ++i) rank_[order_[i]] = i;

  // Connectivity, positions and fields in sweep order: the sweep then reads
  // memory in the order of the level sets instead of at random.
  fill_huge(off_, nv_ + 1, 0);
  for (int t = 0; t < nv_; ++t) off_[t + 1] = off_[t] + nupper_[order_[t]];
  std::vector<int> deg_by_rank;
  fill_huge(deg_by_rank, nv_, 0);
  for (int t = 0; t < nv_; ++t) deg_by_rank[t] = nupper_[order_[t]];
  nupper_.swap(deg_by_rank);
  std::vector<int>().swap(deg_by_rank);
  fill_huge(nbr_, nh, 0);
  fill_huge(face_, nh, 0);
  fill_huge(lab_, nh, -1);  // first the slot of each halfedge, then labels
  for (int v = 0; v < nv_; ++v) {
    int slot = off_[rank_[v]];
    const int h0 = out(v);
    int h = h0;
    do {
      nbr_[slot] = rank_[to(h)];
      face_[slot] = mesh_.face_handle(HalfedgeHandle(h)).idx();
      lab_[h] = slot++;
      h = nxt(h ^ 1);
    } while (h != h0);
    if (slot != off_[rank_[v] + 1])
      throw InvalidInputError("reebgraph: non-manifold vertex " + std::to_string(v));
  }
  fill_huge(opp_, nh, 0);
  for (int h = 0; h < nh; ++h) opp_[lab_[h]] = lab_[h ^ 1];
  std::fill(lab_.begin(), lab_.end(), -1);
  fill_huge(pos_, nv_, Vec3(0, 0, 0));
  for (int t = 0; t < nv_; ++t) pos_[t] = mesh_.point(VertexHandle(order_[t]));
  fld_.resize(params_.fields.size());
  for (std::size_t k = 0; k < fld_.size(); ++k) {
    fill_huge(fld_[k], nv_, 0.0);
    for (int t = 0; t < nv_; ++t) fld_[k][t] = (*params_.fields[k])[order_[t]];
    fields_.push_back(fld_[k].data());
  }

  fill_huge(nruns_, nv_, 0);
  // Stamps are touched only around saddles: zero pages from calloc, no memset.
  stamp_.reset(static_cast<int*>(std::calloc(nv_, sizeof(int))));
  qstamp_.reset(static_cast<int*>(std::calloc(nv_, sizeof(int))));
  if (!stamp_ || !qstamp_) throw std::bad_alloc();

  fill_huge(g_.vertex_arc, nv_, -1);
  fill_huge(g_.vertex_node, nv_, -1);
  fill_huge(g_.contour_size, nv_, 0);
  fill_huge(g_.contour_barycenter, nv_, Vec3(0, 0, 0));
  fill_huge(g_.contour_perimeter, nv_, 0.0);
  g_.contour_field_sum.resize(fields_.size());
  for (auto& x : g_.contour_field_sum) fill_huge(x, nv_, 0.0);
  fill_huge(g_.face_chart, mesh_.n_faces(), -1);
  g_.saddle_vertices.clear();
  g_.wedge_arc.clear();
  g_.wedge_offset.assign(1, 0);

  const int report_every = std::max(1, nv_ / 100);
  for (t_ = 0; t_ < nv_; ++t_) {
    if (t_ % report_every == 0) report_progress(params_.progress, "reeb graph", double(t_) / nv_);
    sweep_vertex(t_);
  }
  report_progress(params_.progress, "reeb graph", 1.0);
  finish();
}

void Sweep::sweep_vertex(int v) {
  // Rotation of v's neighbours: face (nb[i] -> v -> nb[i+1]).
  nb_.clear();
  ho_.clear();
  sw_.clear();
  {
    for (int slot = off_[v]; slot < off_[v + 1]; ++slot) {
      nb_.push_back(nbr_[slot]);
      ho_.push_back(slot);
      sw_.push_back(swept(nbr_[slot]));
    }
  }
  const int d = static_cast<int>(nb_.size());
  int nlow = 0, nruns = 0;
  for (int i = 0; i < d; ++i) {
    nlow += sw_[i];
    if (sw_[i] && !sw_[(i + d - 1) % d]) ++nruns;
  }
  if (nlow == d) nruns = 1;

  if (nruns >= 2) {
    sweep_saddle(v, d, nruns);
    return;
  }

  // Regular vertex, minimum or maximum.
  int c;
  if (nlow == 0) {
    c = new_curve();
    const int node = static_cast<int>(g_.nodes.size());
    g_.nodes.push_back(Node{node, order_[v], NodeType::minimum, f_[order_[v]], -1, {}});
    g_.vertex_node[order_[v]] = node;
    const int a = static_cast<int>(g_.arcs.size());
    g_.arcs.push_back(Arc{a, node, -1, {}, ChartType::annulus});
    arc_[c] = a;
    record(v, c, 0, 0, nullptr);
  } else {
    int lower_h = -1;
    for (int i = 0; i < d; ++i)
      if (sw_[i]) {
        lower_h = ho_[i];
        break;
      }
    c = find(lab_[opp_[lower_h]]);
    record(v, c, ncut_[c], excess_[c], sums(c));
    if (nlow == d) {  // maximum: the curve shrinks to v and ends
      const int node = static_cast<int>(g_.nodes.size());
      g_.nodes.push_back(Node{node, order_[v], NodeType::maximum, f_[order_[v]], -1, {}});
      g_.vertex_node[order_[v]] = node;
      g_.arcs[arc_[c]].to = node;
      assert(ncut_[c] == 0);
      return;
    }
    const int a = arc_[c];
    g_.vertex_arc[order_[v]] = a;
    g_.arcs[a].vertices.push_back(order_[v]);
  }

  // W: upper neighbours whose lower link is or becomes disconnected.
  w_.clear();
  for (int i = 0; i < d; ++i) {
    if (sw_[i]) continue;
    const int u = nb_[i];
    const int nr = runs_after_sweep(i, d);
    if (nruns_[u] >= 2 || nr >= 2) w_.push_back(u);
  }
  for (int u : w_) contribution(u, t_, -1);

  // Local updates in the star of v.
  for (int i = 0; i < d; ++i) {
    const int j = (i + 1) % d;
    const int cnt = sw_[i] + sw_[j];
    if (cnt == 0) {
      add_curve_edge(c, nb_[i], nb_[j], 1.0);
    } else if (cnt == 1) {
      add_curve_edge(c, v, sw_[i] ? nb_[j] : nb_[i], -1.0);
      g_.face_chart[face_[ho_[j]]] = arc_[c];
    }
    if (!sw_[i]) {
      const int u = nb_[i];
      lab_[ho_[i]] = c;
      const bool p = sw_[(i + d - 1) % d], q = sw_[j];
      if (p && q)
        nruns_[u] -= (nupper_[u] == 1) ? 0 : 1;
      else if (!p && !q)
        nruns_[u] += 1;
      --nupper_[u];
    }
  }
  ++t_;  // new state: v swept
  for (int u : w_) {
    contribution(u, t_, +1);
    if (nruns_[u] >= 2) push_lists(u);
  }
  --t_;
}

void Sweep::sweep_saddle(int v, int d, int k) {
  // ---- Phase A: old state (v unswept) -------------------------------------
  struct Run {
    int s, e;       // rotation indices of the first and last swept neighbour
    int root;       // old curve
    int entry_h;    // halfedge nb[s] -> v (where a segment enters the run)
    int exit_h;     // halfedge nb[e] -> nb[e+1] (first element of the segment leaving the run)
    int sigma = -1; // run entered by the segment leaving this run
    bool walked = false;
  };
  std::vector<Run> runs;
  runs.reserve(k);
  std::vector<int> run_of(d, -1), block_of(d, -1);
  {
    int first = 0;
    while (!(sw_[first] && !sw_[(first + d - 1) % d])) ++first;
    int j = -1;
    for (int step = 0; step < d; ++step) {
      const int i = (first + step) % d;
      if (sw_[i]) {
        if (!sw_[(i + d - 1) % d]) {
          runs.push_back(Run{i, i, -1, opp_[ho_[i]], -1});
          ++j;
        }
        runs[j].e = i;
        run_of[i] = j;
      } else {
        block_of[i] = j;  // U block j follows run j
      }
    }
    for (auto& r : runs) {
      r.root = find(lab_[opp_[ho_[r.s]]]);
      r.exit_h = prev_slot(opp_[ho_[r.e]], nb_[r.e]);
    }
  }
  // Distinct old roots, in order of first run.
  std::vector<int> roots;
  for (auto& r : runs)
    if (std::find(roots.begin(), roots.end(), r.root) == roots.end()) roots.push_back(r.root);
  const int c_in = static_cast<int>(roots.size());

  w_.clear();
  const int wid = ++stamp_id_;
  auto add_w = [&](int u) {
    if (stamp_[u] != wid) {
      stamp_[u] = wid;
      w_.push_back(u);
    }
  };
  add_w(v);

  // Query: the union of the curves through v's lower edges.
  {
    long long ncut = 0, excess = 0;
    std::vector<Sum> acc(stride_);
    for (int r : roots) {
      ncut += ncut_[r];
      excess += excess_[r];
      for (int q = 0; q < stride_; ++q) acc[q].add(sums(r)[q], 1.0);
    }
    if (c_in >= 2) {
      // Vertices touching >= 2 of the roots appear in >= 2 lists: skip the longest.
      int longest = 0;
      for (int q = 1; q < c_in; ++q)
        if (mlist_[roots[q]].size() > mlist_[roots[longest]].size()) longest = q;
      const int qid = ++stamp_id_;
      // v touches every root once or more: its correction is c_in - 1.
      excess += c_in - 1;
      for (int q = 0; q < c_in; ++q) {
        if (q == longest) continue;
        for (int u : mlist_[roots[q]]) {
          if (u == v || qstamp_[u] == qid || swept(u) || nruns_[u] < 2) continue;
          qstamp_[u] = qid;
          runs_of(u, t_);
          int touched = 0;
          for (auto& p : runs_tmp_)
            if (std::find(roots.begin(), roots.end(), p.first) != roots.end()) ++touched;
          if (touched >= 2) {
            excess += touched - 1;
            add_w(u);
          }
        }
      }
    }
    record(v, -1, ncut, excess, acc.data());
  }

  // Alternating walks for roots with >= 2 runs of v: find the segments.
  struct Walker {
    int run;
    int h;      // slot of the current crossing edge
    int owner;  // its swept end (the slot's vertex)
    bool done = false;
    std::vector<int> elems;
    std::vector<Sum> acc;
    long long ncut = 0;
  };
  std::vector<Walker> walkers;
  for (int r : roots) {
    std::vector<int> js;
    for (int j = 0; j < k; ++j)
      if (runs[j].root == r) js.push_back(j);
    if (js.size() == 1) {
      runs[js[0]].sigma = js[0];
      continue;
    }
    const std::size_t base = walkers.size();
    for (int j : js) {
      Walker w;
      w.run = j;
      w.h = runs[j].exit_h;
      w.owner = nb_[runs[j].e];
      w.acc.assign(stride_, Sum());
      walkers.push_back(std::move(w));
    }
    std::size_t active = js.size();
    while (active > 1) {
      for (std::size_t q = base; q < walkers.size() && active > 1; ++q) {
        Walker& w = walkers[q];
        if (w.done) continue;
        const int h = w.h, x = w.owner;
        const int y = nbr_[h];
        w.elems.push_back(h);
        if (nruns_[y] >= 2) add_w(y);
        const int pv = prev_slot(h, x);  // x -> z, z the third vertex of face(x -> y)
        const int z = nbr_[pv];
        int hn, own;
        if (swept(z)) {
          hn = prev_slot(opp_[pv], z);  // z -> y
          own = z;
        } else {
          if (z != v) {
            add_edge(w.acc.data(), y, z, 1.0);
            ++w.ncut;
          }
          hn = pv;
          own = x;
        }
        if (nbr_[hn] == v) {
          int entered = -1;
          for (int j : js)
            if (runs[j].entry_h == hn) entered = j;
          if (entered < 0) throw ComputationError("reebgraph: level-set walk left its curve at vertex " + std::to_string(order_[v]));
          runs[w.run].sigma = entered;
          w.done = true;
          --active;
        } else {
          w.h = hn;
          w.owner = own;
        }
      }
    }
    // The unfinished walker's segment keeps the root; its entry is the run nobody entered.
    std::vector<char> entered(k, 0);
    for (std::size_t q = base; q < walkers.size(); ++q)
      if (walkers[q].done) entered[runs[walkers[q].run].sigma] = 1;
    for (std::size_t q = base; q < walkers.size(); ++q) {
      Walker& w = walkers[q];
      if (w.done) {
        runs[w.run].walked = true;
        continue;
      }
      for (int j : js)
        if (!entered[j]) runs[w.run].sigma = j;
      w.elems.clear();
    }
  }

  // New curves: cycles of tau(j) = sigma(j) - 1 over the U blocks.
  std::vector<int> cycle_of(k, -1);
  int c_out = 0;
  for (int j = 0; j < k; ++j) {
    if (cycle_of[j] >= 0) continue;
    int x = j;
    while (cycle_of[x] < 0) {
      cycle_of[x] = c_out;
      x = (runs[x].sigma + k - 1) % k;
    }
    ++c_out;
  }
  const int twice_g = 1 + k - c_in - c_out;
  if (twice_g < 0 || twice_g % 2)
    throw InvalidInputError("reebgraph: inconsistent level sets at vertex " + std::to_string(order_[v]) +
                            " (non-orientable or non-manifold neighbourhood)");
  const int genus_loc = twice_g / 2;

  // Upper neighbours joining W.
  std::vector<int> newruns(d, 0);
  for (int i = 0; i < d; ++i) {
    if (sw_[i]) continue;
    const int u = nb_[i];
    const int nr = runs_after_sweep(i, d);
    newruns[i] = nr;
    if (nruns_[u] >= 2 || nr >= 2) add_w(u);
  }
  for (int u : w_) contribution(u, t_, -1);

  // ---- Phase B: changes -----------------------------------------------------
  // Walked segments leave their old curve.
  for (auto& w : walkers) {
    if (!w.done) continue;
    const int r = runs[w.run].root;
    Sum* s = sums(r);
    for (int q = 0; q < stride_; ++q) s[q].add(w.acc[q], -1.0);
    ncut_[r] -= w.ncut;
  }
  // Transition faces (v is their middle vertex) leave the old curves.
  for (int i = 0; i < d; ++i) {
    const int j = (i + 1) % d;
    if (sw_[i] + sw_[j] != 1) continue;
    const int r = runs[sw_[i] ? run_of[i] : run_of[j]].root;
    add_curve_edge(r, v, sw_[i] ? nb_[j] : nb_[i], -1.0);
    g_.face_chart[face_[ho_[j]]] = arc_[r];
  }

  // Arcs of the lower runs (recorded for the exact charts before any union).
  std::vector<int> run_arc(k);
  for (int j = 0; j < k; ++j) run_arc[j] = arc_[runs[j].root];

  // Nodes: (c_in - 1) merges, genus_loc split/merge bubbles, (c_out - 1) splits.
  std::deque<int> carry;
  for (int r : roots) carry.push_back(arc_[r]);
  auto make_node = [&](NodeType type) {
    const int node = static_cast<int>(g_.nodes.size());
    g_.nodes.push_back(Node{node, order_[v], type, f_[order_[v]], -1, {}});
    if (g_.vertex_node[order_[v]] < 0) g_.vertex_node[order_[v]] = node;
    return node;
  };
  auto make_arc = [&](int from) {
    const int a = static_cast<int>(g_.arcs.size());
    g_.arcs.push_back(Arc{a, from, -1, {}, ChartType::annulus});
    return a;
  };
  auto merge = [&] {
    const int node = make_node(NodeType::merge_saddle);
    g_.arcs[carry.front()].to = node;
    carry.pop_front();
    g_.arcs[carry.front()].to = node;
    carry.pop_front();
    carry.push_front(make_arc(node));
  };
  auto split = [&](bool keep_one) {
    const int node = make_node(NodeType::split_saddle);
    g_.arcs[carry.front()].to = node;
    carry.pop_front();
    const int a1 = make_arc(node), a2 = make_arc(node);
    if (keep_one) {
      carry.push_front(a1);
      carry.push_back(a2);
    } else {
      carry.push_front(a2);
      carry.push_front(a1);
    }
  };
  for (int q = 0; q + 1 < c_in; ++q) merge();
  for (int q = 0; q < genus_loc; ++q) {
    split(false);
    merge();
  }
  for (int q = 0; q + 1 < c_out; ++q) split(true);
  assert(static_cast<int>(carry.size()) == c_out);

  std::vector<int> blocks_in_cycle(c_out, 0);
  for (int j = 0; j < k; ++j) ++blocks_in_cycle[cycle_of[j]];
  auto runs_on_root = [&](int r) {
    int n = 0;
    for (auto& x : runs) n += x.root == r;
    return n;
  };
  // Labels of the new curves.
  std::vector<int> new_label(c_out, -1);
  for (int j = 0; j < k; ++j) {
    if (runs[j].walked) continue;
    const int cy = cycle_of[j];
    new_label[cy] = new_label[cy] < 0 ? find(runs[j].root) : unite(new_label[cy], runs[j].root);
  }
  for (int cy = 0; cy < c_out; ++cy) {
    if (new_label[cy] < 0) new_label[cy] = new_curve();
    new_label[cy] = find(new_label[cy]);
  }
  for (int cy = 0; cy < c_out; ++cy) new_label[cy] = find(new_label[cy]);
  for (int cy = 0; cy < c_out; ++cy) {
    arc_[new_label[cy]] = carry.front();
    carry.pop_front();
  }
  // Wedges of v (compute_reeb_charts): the arc of every lower run and upper block, per rotation slot.
  g_.saddle_vertices.push_back(order_[v]);
  for (int i = 0; i < d; ++i)
    g_.wedge_arc.push_back(sw_[i] ? run_arc[run_of[i]] : arc_[new_label[cycle_of[block_of[i]]]]);
  g_.wedge_offset.push_back(static_cast<int>(g_.wedge_arc.size()));
  for (auto& w : walkers) {
    if (!w.done) continue;
    const int L = new_label[cycle_of[w.run]];
    Sum* s = sums(L);
    for (int q = 0; q < stride_; ++q) s[q].add(w.acc[q], 1.0);
    ncut_[L] += w.ncut;
    for (int e : w.elems) lab_[e] = L;
  }
  // U blocks: new crossing edges and new cut faces.
  for (int i = 0; i < d; ++i) {
    const int j = (i + 1) % d;
    if (sw_[i]) continue;
    const int L = new_label[cycle_of[block_of[i]]];
    if (!sw_[j]) {
      add_curve_edge(L, nb_[i], nb_[j], 1.0);
    }
    {
      // A transition face goes to the side (lower curve / upper curve) that
      // has fewer wedges at v, so that the side with several wedges stays
      // pinched at v as the level set is (a figure eight).
      const int up_w = blocks_in_cycle[cycle_of[block_of[i]]];
      if (sw_[j] && runs_on_root(runs[run_of[j]].root) >= up_w)
        g_.face_chart[face_[ho_[j]]] = arc_[L];
      const int pi = (i + d - 1) % d;
      if (sw_[pi] && runs_on_root(runs[run_of[pi]].root) >= up_w)
        g_.face_chart[face_[ho_[i]]] = arc_[L];
    }
    lab_[ho_[i]] = L;
    nruns_[nb_[i]] = newruns[i];
    --nupper_[nb_[i]];
  }

  // ---- Phase C: new state ---------------------------------------------------
  ++t_;
  for (int u : w_) {
    if (u == v) continue;
    contribution(u, t_, +1);
    if (nruns_[u] >= 2) push_lists(u);
  }
  --t_;
}

// Charts as whole faces are only approximations of the bands f^-1(arc): where
// a band is thinner than the triangles crossing it, the middle-vertex rule can
// leave a chart in several edge-connected pieces. Every piece but the largest
// moves to the neighbouring chart it shares most edges with. O(F) per round.
void connect_charts(const Mesh& mesh, std::vector<int>& chart, int ncharts) {
  const int nf = static_cast<int>(chart.size());
  const int ne = static_cast<int>(mesh.n_edges());
  // The two faces of every edge, read from the mesh once for all rounds.
  std::vector<int> ef;
  fill_huge(ef, 2 * static_cast<std::size_t>(ne), 0);
  for (int h = 0; h < 2 * ne; ++h) ef[h] = mesh.face_handle(HalfedgeHandle(h)).idx();
  // Pieces: union-find over the faces, linked by size (short trees). A piece
  // is named by its `root`: the face that the plain rule "the root of a's
  // set goes under the root of b's set", applied edge by edge in order, would
  // leave as its root (the tie-breaks below depend on that name); `root` is
  // kept on each tree's actual root.
  std::vector<int> uf, sz, root, target, best(ncharts), best_size(ncharts);
  fill_huge(uf, nf, 0);
  fill_huge(sz, nf, 0);
  fill_huge(root, nf, 0);
  fill_huge(target, nf, -1);
  auto find = [&](int x) {
    while (uf[x] != x) x = uf[x] = uf[uf[x]];
    return x;
  };
  auto piece = [&](int x) { return root[find(x)]; };
  for (int round = 0; round < 8; ++round) {
    std::iota(uf.begin(), uf.end(), 0);
    std::iota(root.begin(), root.end(), 0);
    std::fill(sz.begin(), sz.end(), 1);
    for (int e = 0; e < ne; ++e) {
      const int a = ef[2 * e], b = ef[2 * e + 1];
      if (chart[a] != chart[b]) continue;
      int ra = find(a), rb = find(b);
      if (ra == rb) continue;
      const int name = root[rb];
      if (sz[ra] > sz[rb]) std::swap(ra, rb);
      uf[ra] = rb;
      sz[rb] += sz[ra];
      root[rb] = name;
    }
    std::fill(best.begin(), best.end(), -1);
    std::fill(best_size.begin(), best_size.end(), 0);
    for (int fi = 0; fi < nf; ++fi) {
      const int r = find(fi);
      if (root[r] == fi && sz[r] > best_size[chart[fi]]) {
        best_size[chart[fi]] = sz[r];
        best[chart[fi]] = fi;
      }
    }
    // Pieces to move: vote over their boundary edges.
    std::vector<std::pair<int, int>> votes;  // (piece, neighbour chart)
    for (int e = 0; e < ne; ++e) {
      const int a = ef[2 * e], b = ef[2 * e + 1];
      if (chart[a] == chart[b]) continue;
      const int ra = piece(a), rb = piece(b);
      if (ra != best[chart[a]]) votes.emplace_back(ra, chart[b]);
      if (rb != best[chart[b]]) votes.emplace_back(rb, chart[a]);
    }
    if (votes.empty()) return;
    std::sort(votes.begin(), votes.end());
    std::fill(target.begin(), target.end(), -1);
    for (std::size_t i = 0; i < votes.size();) {
      std::size_t j = i, best_j = i, best_n = 0;
      while (j < votes.size() && votes[j].first == votes[i].first) {
        std::size_t k = j;
        while (k < votes.size() && votes[k] == votes[j]) ++k;
        if (k - j > best_n) {
          best_n = k - j;
          best_j = j;
        }
        j = k;
      }
      target[votes[i].first] = votes[best_j].second;
      i = j;
    }
    for (int fi = 0; fi < nf; ++fi) {
      const int t = target[piece(fi)];
      if (t >= 0) chart[fi] = t;
    }
  }
}

void Sweep::finish() {
  // Charts, node incidences, components.
  auto& nodes = g_.nodes;
  auto& arcs = g_.arcs;
  for (auto& a : arcs) {
    if (a.to < 0) throw ComputationError("reebgraph: arc " + std::to_string(a.id) + " has no upper end");
    const bool ext = nodes[a.from].type == NodeType::minimum || nodes[a.to].type == NodeType::maximum;
    a.chart = ext ? ChartType::disk : ChartType::annulus;
  }
  for (auto& a : arcs) nodes[a.to].arcs.push_back(a.id);
  for (auto& a : arcs) nodes[a.from].arcs.push_back(a.id);
  // Graph components (= mesh components: each closed component's graph is connected).
  std::vector<int> uf(nodes.size());
  std::iota(uf.begin(), uf.end(), 0);
  auto fnd = [&](int x) {
    while (uf[x] != x) x = uf[x] = uf[uf[x]];
    return x;
  };
  for (auto& a : arcs) uf[fnd(a.from)] = fnd(a.to);
  std::vector<int> comp(nodes.size(), -1);
  int ncomp = 0;
  for (auto& n : nodes) {
    const int r = fnd(n.id);
    if (comp[r] < 0) comp[r] = ncomp++;
    n.component = comp[r];
  }
  g_.components = ncomp;

  g_.vertex_chart.assign(nv_, -1);
  for (int v = 0; v < nv_; ++v) {
    if (g_.vertex_arc[v] >= 0)
      g_.vertex_chart[v] = g_.vertex_arc[v];
    else if (g_.vertex_node[v] >= 0 && !nodes[g_.vertex_node[v]].arcs.empty())
      g_.vertex_chart[v] = nodes[g_.vertex_node[v]].arcs.front();
  }
  g_.chart_adjacency.assign(arcs.size(), {});
  for (auto& n : nodes)
    for (int a : n.arcs)
      for (int b : n.arcs)
        if (a != b) g_.chart_adjacency[a].push_back(b);
  for (auto& adj : g_.chart_adjacency) {
    std::sort(adj.begin(), adj.end());
    adj.erase(std::unique(adj.begin(), adj.end()), adj.end());
  }
}

}  // namespace

ReebGraph compute_reeb_graph(Mesh& mesh, const std::vector<double>& f, const ReebParams& params) {
  check_input(mesh, f, params);
  ReebGraph g;
  {
    Sweep sweep(mesh, f, params, g);
    sweep.run();
  }
  auto arc = publish(mesh, attr::reeb_arc);
  auto node = publish(mesh, attr::reeb_node);
  for (auto v : mesh.vertices()) {
    arc[v] = g.vertex_arc[v.idx()];
    node[v] = g.vertex_node[v.idx()];
  }
  if (params.charts) {
    connect_charts(mesh, g.face_chart, static_cast<int>(g.arcs.size()));
    auto chart = publish(mesh, attr::reeb_chart);
    for (auto fh : mesh.faces()) chart[fh] = g.face_chart[fh.idx()];
  } else {
    g.face_chart.clear();
  }
  return g;
}

ReebGraph compute_reeb_graph(Mesh& mesh, const ReebParams& params) {
  auto fp = require(mesh, attr::morse_f);
  std::vector<double> f(mesh.n_vertices());
  for (auto v : mesh.vertices()) f[v.idx()] = fp[v];
  return compute_reeb_graph(mesh, f, params);
}

Contour extract_contour(const Mesh& mesh, const std::vector<double>& f, VertexHandle vh) {
  if (f.size() != mesh.n_vertices())
    throw InvalidInputError("reebgraph: f has " + std::to_string(f.size()) + " values for " +
                            std::to_string(mesh.n_vertices()) + " vertices");
  if (!vh.is_valid() || vh.idx() >= static_cast<int>(mesh.n_vertices()))
    throw InvalidInputError("reebgraph: extract_contour: invalid vertex");
  const int v = vh.idx();
  auto swept = [&](int u) { return f[u] < f[v] || (f[u] == f[v] && u < v); };
  Contour c;
  std::vector<HalfedgeHandle> lower;  // nb -> v for swept neighbours
  for (auto h : mesh.voh_range(vh)) {
    if (mesh.is_boundary(h) || mesh.is_boundary(mesh.opposite_halfedge_handle(h)))
      throw InvalidInputError("reebgraph: extract_contour needs a closed mesh (vertex " + std::to_string(v) +
                              " is on a boundary)");
    if (swept(mesh.to_vertex_handle(h).idx())) lower.push_back(mesh.opposite_halfedge_handle(h));
  }
  c.vertices.push_back(v);
  std::vector<char> seen(lower.size(), 0);
  for (std::size_t s = 0; s < lower.size(); ++s) {
    if (seen[s]) continue;
    const HalfedgeHandle start = lower[s];
    HalfedgeHandle h = start;
    std::size_t guard = 0;
    do {
      const int y = mesh.to_vertex_handle(h).idx();
      if (y == v) {
        for (std::size_t q = 0; q < lower.size(); ++q)
          if (lower[q] == h) seen[q] = 1;
      } else {
        c.vertices.push_back(y);
      }
      const HalfedgeHandle nh = mesh.next_halfedge_handle(h);
      const int z = mesh.to_vertex_handle(nh).idx();
      if (swept(z)) {
        h = mesh.opposite_halfedge_handle(nh);
      } else {
        c.edges.push_back({y, z});
        h = mesh.opposite_halfedge_handle(mesh.next_halfedge_handle(nh));
      }
      if (++guard > 2 * mesh.n_edges()) throw ComputationError("reebgraph: contour walk did not close");
    } while (h != start);
  }
  std::sort(c.vertices.begin(), c.vertices.end());
  c.vertices.erase(std::unique(c.vertices.begin(), c.vertices.end()), c.vertices.end());
  return c;
}

}  // namespace reeb::reebgraph
