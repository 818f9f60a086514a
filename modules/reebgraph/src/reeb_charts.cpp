#include "reeb/reebgraph/reeb_charts.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <numeric>
#include <string>
#include <utility>

#include "reeb/mesh/errors.h"
#include "sweep_util.h"

// Design (docs/reebgraph.md, "Exact charts"):
// - The critical contour of a saddle vertex s is the level-set component
//   f = f(s) through s = the curves through s's lower edges just before s is
//   swept, pinched at s. Its crossing edges (other than the edges into s) are
//   the cut points; walking them costs the contour's size.
// - Every level line inside a face crosses the face's long edge (lowest to
//   highest vertex), so the cuts of a face are the cuts of its long edge, and
//   piece j of a face holds sub-segment j of the long edge, of the lower short
//   edge, and sub-segment j - p - q of the upper short edge (p cuts on the
//   lower short edge, q = 1 when the middle vertex is a saddle).
// - Labels come from corners (regular vertex: its arc; extremum: its arc;
//   saddle: the wedges recorded by the sweep); pieces without a corner take
//   the label of the pieces they share an edge piece with (union-find).

namespace reeb::reebgraph {

namespace {

struct Conn {
  const Mesh& m;
  int to(int h) const { return m.to_vertex_handle(HalfedgeHandle(h)).idx(); }
  int next(int h) const { return m.next_halfedge_handle(HalfedgeHandle(h)).idx(); }
  int face(int h) const { return m.face_handle(HalfedgeHandle(h)).idx(); }
  int out(int v) const { return m.halfedge_handle(VertexHandle(v)).idx(); }
  int first(int t) const { return m.halfedge_handle(FaceHandle(t)).idx(); }
};

bool is_saddle(NodeType t) { return t == NodeType::split_saddle || t == NodeType::merge_saddle; }

// A face with its vertices in sweep order a < b < c and its edges.
struct FaceLocal {
  int a, b, c;
  int eab, ebc, eac;
};

FaceLocal face_local(const Conn& cn, const std::vector<int>& rank, int t) {
  const int h0 = cn.first(t), h1 = cn.next(h0), h2 = cn.next(h1);
  const int v[3] = {cn.to(h2), cn.to(h0), cn.to(h1)};  // h_i goes from v[i] to v[i+1]
  const int e[3] = {h0 >> 1, h1 >> 1, h2 >> 1};
  int lo = 0, hi = 0;
  for (int i = 1; i < 3; ++i) {
    if (rank[v[i]] < rank[v[lo]]) lo = i;
    if (rank[v[i]] > rank[v[hi]]) hi = i;
  }
  const int mid = 3 - lo - hi;
  auto edge = [&](int i, int j) { return (i + 1) % 3 == j ? e[i] : e[j]; };
  return FaceLocal{v[lo], v[mid], v[hi], edge(lo, mid), edge(mid, hi), edge(lo, hi)};
}

void check_graph(const Mesh& mesh, const ReebGraph& graph, const char* who) {
  const std::size_t nv = mesh.n_vertices();
  if (graph.vertex_arc.size() != nv || graph.vertex_node.size() != nv)
    throw InvalidInputError(std::string(who) + ": the Reeb graph was not computed on this mesh");
  if (graph.wedge_offset.size() != graph.saddle_vertices.size() + 1 ||
      static_cast<std::size_t>(graph.wedge_offset.back()) != graph.wedge_arc.size())
    throw InvalidInputError(std::string(who) + ": the Reeb graph has no saddle wedges (not from compute_reeb_graph)");
}

// Chart of a vertex that is not a saddle: its arc, or the only arc of its extremum node.
// The neighbours of vertex s in the order of its outgoing halfedges from cn.out(s).
void one_ring(const Conn& cn, int s, std::vector<int>& nb) {
  nb.clear();
  const int h0 = cn.out(s);
  int h = h0;
  do {
    nb.push_back(cn.to(h));
    h = cn.next(h ^ 1);
  } while (h != h0);
}

int vertex_chart_of(const ReebGraph& g, int v) {
  if (g.vertex_arc[v] >= 0) return g.vertex_arc[v];
  const int node = g.vertex_node[v];
  if (node < 0 || g.nodes[node].arcs.empty())
    throw ComputationError("reeb charts: vertex " + std::to_string(v) + " is in no arc and no node");
  return g.nodes[node].arcs.front();
}

bool vertex_is_saddle(const ReebGraph& g, int v) {
  const int node = g.vertex_node[v];
  return node >= 0 && is_saddle(g.nodes[node].type);
}

// Cumulative area fraction of the face below level x (f linear, fa <= fb <= fc).
double below_fraction(double fa, double fb, double fc, double x) {
  if (!(fc > fa)) return 0.0;  // flat face (ties): its last piece takes the area
  x = std::clamp(x, fa, fc);
  double r;
  if (x <= fb)
    r = fb > fa ? (x - fa) * (x - fa) / ((fb - fa) * (fc - fa)) : 0.0;
  else
    r = 1.0 - (fc - x) * (fc - x) / ((fc - fb) * (fc - fa));
  return std::clamp(r, 0.0, 1.0);
}

struct UnionFind {
  std::vector<int> p;
  explicit UnionFind(std::size_t n) : p(n) { std::iota(p.begin(), p.end(), 0); }
  int find(int x) {
    while (p[x] != x) x = p[x] = p[p[x]];
    return x;
  }
  void unite(int a, int b) { p[find(a)] = find(b); }
};

// Piece (global index) of face t that holds sub-segment j of its edge e.
int piece_of(const ReebCharts& ch, const FaceLocal& fl, int t, int e, int j) {
  const int off = ch.face_offset[t];
  if (e == fl.eac || e == fl.eab) return off + j;
  const int p = ch.edge_offset[fl.eab + 1] - ch.edge_offset[fl.eab];
  const int nbc = ch.edge_offset[fl.ebc + 1] - ch.edge_offset[fl.ebc];
  const int q = ch.pieces(t) - 1 - p - nbc;
  return off + p + q + j;
}

}  // namespace

std::size_t ReebCharts::bytes() const {
  return charts.capacity() * sizeof(ChartTopology) +
         (rank.capacity() + face_offset.capacity() + piece_chart.capacity() + cut_vertex.capacity() +
          edge_offset.capacity() + edge_cut_vertex.capacity()) *
             sizeof(int) +
         piece_area.capacity() * sizeof(double);
}

ReebCharts compute_reeb_charts(const Mesh& mesh, const std::vector<double>& f, const ReebGraph& graph,
                               const ChartParams& params) {
  using detail::fill_huge;
  const int nv = static_cast<int>(mesh.n_vertices());
  const int nf = static_cast<int>(mesh.n_faces());
  const int ne = static_cast<int>(mesh.n_edges());
  if (f.size() != static_cast<std::size_t>(nv))
    throw InvalidInputError("reeb charts: f has " + std::to_string(f.size()) + " values for " + std::to_string(nv) +
                            " vertices");
  check_graph(mesh, graph, "reeb charts");
  const Conn cn{mesh};
  ReebCharts ch;
  report_progress(params.progress, "reeb charts", 0.0);

  {
    std::vector<int> order;
    detail::sweep_order(f, order);
    fill_huge(ch.rank, nv, 0);
    for (int i = 0; i < nv; ++i) ch.rank[order[i]] = i;
  }
  const auto& rank = ch.rank;

  // 1. Critical contours: edges crossed by the curves through each saddle's lower edges.
  std::vector<std::pair<int, int>> cuts;  // (edge, saddle vertex), saddles in sweep order
  {
    std::vector<int> lower;
    std::vector<char> seen;
    const std::size_t guard_max = 2 * static_cast<std::size_t>(mesh.n_halfedges()) + 2;
    for (std::size_t k = 0; k < graph.saddle_vertices.size(); ++k) {
      const int s = graph.saddle_vertices[k];
      if (s < 0 || s >= nv) throw InvalidInputError("reeb charts: saddle vertex out of range");
      const int rs = rank[s];
      lower.clear();
      int deg = 0;
      const int h0 = cn.out(s);
      int h = h0;
      do {
        if (rank[cn.to(h)] < rs) lower.push_back(h ^ 1);
        ++deg;
        h = cn.next(h ^ 1);
      } while (h != h0);
      if (deg != graph.wedge_offset[k + 1] - graph.wedge_offset[k])
        throw InvalidInputError("reeb charts: the Reeb graph was not computed on this mesh (saddle degree)");
      std::sort(lower.begin(), lower.end());
      seen.assign(lower.size(), 0);
      for (std::size_t q = 0; q < lower.size(); ++q) {
        if (seen[q]) continue;
        const int start = lower[q];
        h = start;
        std::size_t guard = 0;
        do {
          const int y = cn.to(h);
          if (y == s)
            seen[std::lower_bound(lower.begin(), lower.end(), h) - lower.begin()] = 1;
          else
            cuts.emplace_back(h >> 1, s);
          const int nh = cn.next(h);
          h = rank[cn.to(nh)] < rs ? (nh ^ 1) : (cn.next(nh) ^ 1);
          if (++guard > guard_max) throw ComputationError("reeb charts: critical contour walk did not close");
        } while (h != start);
      }
    }
  }
  report_progress(params.progress, "reeb charts", 0.2);

  // 2. Cut points per edge (counting sort by edge, stable: increasing f along each edge).
  fill_huge(ch.edge_offset, static_cast<std::size_t>(ne) + 1, 0);
  for (auto& c : cuts) ++ch.edge_offset[c.first + 1];
  for (int e = 0; e < ne; ++e) ch.edge_offset[e + 1] += ch.edge_offset[e];
  fill_huge(ch.edge_cut_vertex, cuts.size(), 0);
  {
    std::vector<int> fill(ch.edge_offset.begin(), ch.edge_offset.end() - 1);
    for (auto& c : cuts) ch.edge_cut_vertex[fill[c.first]++] = c.second;
  }
  ch.contour_points = static_cast<long long>(cuts.size());
  std::vector<std::pair<int, int>>().swap(cuts);
  auto ncuts = [&](int e) { return ch.edge_offset[e + 1] - ch.edge_offset[e]; };

  // 3. Pieces of every face (the cuts of its long edge), with their areas.
  fill_huge(ch.face_offset, static_cast<std::size_t>(nf) + 1, 0);
  for (int t = 0; t < nf; ++t) {
    const FaceLocal fl = face_local(cn, rank, t);
    const int m = ncuts(fl.eac);
    const int q = vertex_is_saddle(graph, fl.b) ? 1 : 0;
    if (m != ncuts(fl.eab) + q + ncuts(fl.ebc))
      throw ComputationError("reeb charts: critical contours inconsistent in face " + std::to_string(t));
    ch.face_offset[t + 1] = ch.face_offset[t] + m + 1;
  }
  const int npieces = ch.face_offset[nf];
  fill_huge(ch.cut_vertex, static_cast<std::size_t>(npieces - nf), 0);
  fill_huge(ch.piece_area, static_cast<std::size_t>(npieces), 0.0);
  for (int t = 0; t < nf; ++t) {
    const FaceLocal fl = face_local(cn, rank, t);
    const int m = ch.pieces(t) - 1, off = ch.face_offset[t], coff = off - t;
    const int* ac = ch.edge_cut_vertex.data() + ch.edge_offset[fl.eac];
    const int* ab = ch.edge_cut_vertex.data() + ch.edge_offset[fl.eab];
    const int* bc = ch.edge_cut_vertex.data() + ch.edge_offset[fl.ebc];
    const int p = ncuts(fl.eab), q = m - p - ncuts(fl.ebc);
    for (int j = 0; j < m; ++j) {
      const int expect = j < p ? ab[j] : (q && j == p) ? fl.b : bc[j - p - q];
      if (ac[j] != expect)
        throw ComputationError("reeb charts: critical contours inconsistent in face " + std::to_string(t));
      ch.cut_vertex[coff + j] = ac[j];
    }
    const Vec3 pa = mesh.point(VertexHandle(fl.a)), pb = mesh.point(VertexHandle(fl.b)),
               pc = mesh.point(VertexHandle(fl.c));
    const double area = 0.5 * ((pb - pa) % (pc - pa)).norm();
    const double fa = f[fl.a], fb = f[fl.b], fc = f[fl.c];
    double prev = 0.0;
    for (int j = 0; j < m; ++j) {
      const double x = std::max(prev, below_fraction(fa, fb, fc, f[ac[j]]));
      ch.piece_area[off + j] = area * (x - prev);
      prev = x;
    }
    ch.piece_area[off + m] = area * (1.0 - prev);
  }
  report_progress(params.progress, "reeb charts", 0.4);

  // 4. Labels from the corners.
  fill_huge(ch.piece_chart, static_cast<std::size_t>(npieces), -1);
  auto set = [&](int piece, int arc, int t) {
    if (arc < 0 || arc >= static_cast<int>(graph.arcs.size()))
      throw ComputationError("reeb charts: corner without an arc in face " + std::to_string(t));
    int& x = ch.piece_chart[piece];
    if (x < 0)
      x = arc;
    else if (x != arc)
      throw ComputationError("reeb charts: a piece of face " + std::to_string(t) + " lies in arcs " +
                             std::to_string(x) + " and " + std::to_string(arc));
  };
  for (int t = 0; t < nf; ++t) {
    const FaceLocal fl = face_local(cn, rank, t);
    const int off = ch.face_offset[t], m = ch.pieces(t) - 1;
    if (!vertex_is_saddle(graph, fl.a)) set(off, vertex_chart_of(graph, fl.a), t);
    if (!vertex_is_saddle(graph, fl.c)) set(off + m, vertex_chart_of(graph, fl.c), t);
    if (!vertex_is_saddle(graph, fl.b)) set(off + ncuts(fl.eab), vertex_chart_of(graph, fl.b), t);
  }
  {
    std::vector<int> nb;
    for (std::size_t k = 0; k < graph.saddle_vertices.size(); ++k) {
      const int s = graph.saddle_vertices[k], rs = rank[s];
      const int* wa = graph.wedge_arc.data() + graph.wedge_offset[k];
      const int h0 = cn.out(s);
      one_ring(cn, s, nb);
      const int d = static_cast<int>(nb.size());
      int h = h0;
      for (int i = 0; i < d; ++i, h = cn.next(h ^ 1)) {
        const int t = cn.face(h);
        const int third = cn.to(cn.next(h));
        const int j = nb[(i + d - 1) % d] == third ? (i + d - 1) % d : (i + 1) % d;
        if (nb[j] != third) throw ComputationError("reeb charts: unexpected rotation at vertex " + std::to_string(s));
        const FaceLocal fl = face_local(cn, rank, t);
        const int off = ch.face_offset[t], m = ch.pieces(t) - 1;
        if (s == fl.a) {
          set(off, wa[i], t);
          set(off, wa[j], t);
        } else if (s == fl.c) {
          set(off + m, wa[i], t);
          set(off + m, wa[j], t);
        } else {
          const bool i_low = rank[nb[i]] < rs;
          const int p = ncuts(fl.eab);
          set(off + p, wa[i_low ? i : j], t);
          set(off + p + 1, wa[i_low ? j : i], t);
        }
      }
    }
  }
  report_progress(params.progress, "reeb charts", 0.6);

  // 5. Pieces without a corner: through shared edge pieces; every shared
  //    edge piece must carry one chart on both sides.
  {
    int unlabeled = 0;
    for (int x : ch.piece_chart) unlabeled += x < 0;
    std::unique_ptr<UnionFind> uf;
    if (unlabeled) uf = std::make_unique<UnionFind>(static_cast<std::size_t>(npieces));
    for (int e = 0; e < ne; ++e) {
      const int t0 = cn.face(2 * e), t1 = cn.face(2 * e + 1);
      const int m = ncuts(e);
      if (m == 0 && ch.pieces(t0) == 1 && ch.pieces(t1) == 1) {
        const int l0 = ch.piece_chart[ch.face_offset[t0]], l1 = ch.piece_chart[ch.face_offset[t1]];
        if (l0 >= 0 && l1 >= 0 && l0 != l1)
          throw ComputationError("reeb charts: faces " + std::to_string(t0) + " and " + std::to_string(t1) +
                                 " share an edge but lie in arcs " + std::to_string(l0) + " and " +
                                 std::to_string(l1));
        if ((l0 < 0 || l1 < 0) && uf) uf->unite(ch.face_offset[t0], ch.face_offset[t1]);
        continue;
      }
      const FaceLocal f0 = face_local(cn, rank, t0), f1 = face_local(cn, rank, t1);
      for (int j = 0; j <= m; ++j) {
        const int p0 = piece_of(ch, f0, t0, e, j), p1 = piece_of(ch, f1, t1, e, j);
        const int l0 = ch.piece_chart[p0], l1 = ch.piece_chart[p1];
        if (l0 >= 0 && l1 >= 0) {
          if (l0 != l1)
            throw ComputationError("reeb charts: faces " + std::to_string(t0) + " and " + std::to_string(t1) +
                                   " share an edge piece but lie in arcs " + std::to_string(l0) + " and " +
                                   std::to_string(l1));
        } else if (uf) {
          uf->unite(p0, p1);
        }
      }
    }
    if (uf) {
      std::vector<int> root_label(static_cast<std::size_t>(npieces), -1);
      for (int x = 0; x < npieces; ++x) {
        const int l = ch.piece_chart[x];
        if (l < 0) continue;
        int& r = root_label[uf->find(x)];
        if (r < 0)
          r = l;
        else if (r != l)
          throw ComputationError("reeb charts: a chart region touches arcs " + std::to_string(r) + " and " +
                                 std::to_string(l));
      }
      for (int x = 0; x < npieces; ++x) {
        if (ch.piece_chart[x] >= 0) continue;
        const int l = root_label[uf->find(x)];
        if (l < 0) throw ComputationError("reeb charts: a piece is reached by no arc");
        ch.piece_chart[x] = l;
      }
    }
  }
  report_progress(params.progress, "reeb charts", 0.8);

  // 6. Topology of every chart.
  std::vector<int> identity(graph.arcs.size());
  std::iota(identity.begin(), identity.end(), 0);
  ch.charts = chart_group_topology(mesh, graph, ch, identity, static_cast<int>(graph.arcs.size()));
  report_progress(params.progress, "reeb charts", 1.0);
  return ch;
}

std::vector<ChartTopology> chart_group_topology(const Mesh& mesh, const ReebGraph& graph, const ReebCharts& ch,
                                                const std::vector<int>& group, int ngroups) {
  check_graph(mesh, graph, "chart_group_topology");
  const int nv = static_cast<int>(mesh.n_vertices());
  const int nf = static_cast<int>(mesh.n_faces());
  const int ne = static_cast<int>(mesh.n_edges());
  if (group.size() != graph.arcs.size())
    throw InvalidInputError("chart_group_topology: group has " + std::to_string(group.size()) + " entries for " +
                            std::to_string(graph.arcs.size()) + " charts");
  if (ngroups < 0) throw InvalidInputError("chart_group_topology: negative number of groups");
  for (int g : group)
    if (g >= ngroups) throw InvalidInputError("chart_group_topology: group id out of range");
  if (ch.rank.size() != static_cast<std::size_t>(nv) || ch.face_offset.size() != static_cast<std::size_t>(nf) + 1 ||
      ch.edge_offset.size() != static_cast<std::size_t>(ne) + 1)
    throw InvalidInputError("chart_group_topology: the charts were not computed on this mesh");
  const Conn cn{mesh};
  const auto& rank = ch.rank;
  auto G = [&](int chart) { return chart >= 0 ? group[chart] : -1; };
  auto ncuts = [&](int e) { return ch.edge_offset[e + 1] - ch.edge_offset[e]; };

  std::vector<ChartTopology> res(static_cast<std::size_t>(ngroups));
  const int K = static_cast<int>(ch.edge_cut_vertex.size());
  const int W = static_cast<int>(graph.wedge_arc.size());
  // Boundary graph nodes: 2 per cut point (lower / upper side), 1 per fan at a saddle vertex.
  const std::size_t nnodes = 2 * static_cast<std::size_t>(K) + static_cast<std::size_t>(W);
  UnionFind uf(nnodes);
  std::vector<int> node_group(nnodes, -1);
  std::vector<unsigned char> deg(nnodes, 0);
  auto link = [&](int a, int b) {
    if (deg[a] < 255) ++deg[a];
    if (deg[b] < 255) ++deg[b];
    uf.unite(a, b);
  };
  auto count_edge = [&](int gA, int gB) {  // a contour segment between groups gA (below) and gB (above)
    if (gA >= 0) ++res[gA].edges;
    if (gB >= 0 && gB != gA) ++res[gB].edges;
  };

  // Faces and areas.
  for (std::size_t x = 0; x < ch.piece_chart.size(); ++x) {
    const int g = G(ch.piece_chart[x]);
    if (g < 0) continue;
    ++res[g].faces;
    res[g].area += ch.piece_area[x];
  }
  // Mesh vertices that are not saddles.
  for (int v = 0; v < nv; ++v) {
    if (vertex_is_saddle(graph, v)) continue;
    const int g = G(vertex_chart_of(graph, v));
    if (g >= 0) ++res[g].vertices;
  }
  // Edge pieces and cut points.
  std::vector<int> sub;
  for (int e = 0; e < ne; ++e) {
    const int m = ncuts(e);
    const int t0 = cn.face(2 * e);
    const FaceLocal fl = face_local(cn, rank, t0);
    sub.resize(static_cast<std::size_t>(m) + 1);
    for (int j = 0; j <= m; ++j) {
      sub[j] = G(ch.piece_chart[piece_of(ch, fl, t0, e, j)]);
      if (sub[j] >= 0) ++res[sub[j]].edges;
    }
    for (int j = 0; j < m; ++j) {
      const int gA = sub[j], gB = sub[j + 1], node = 2 * (ch.edge_offset[e] + j);
      if (gA == gB) {
        if (gA >= 0) ++res[gA].vertices;
        continue;
      }
      if (gA >= 0) {
        ++res[gA].vertices;
        node_group[node] = gA;
      }
      if (gB >= 0) {
        ++res[gB].vertices;
        node_group[node + 1] = gB;
      }
    }
  }
  // Contour segments inside faces (those at a saddle's own level: below).
  for (int t = 0; t < nf; ++t) {
    const int m = ch.pieces(t) - 1;
    if (m == 0) continue;
    const FaceLocal fl = face_local(cn, rank, t);
    const int off = ch.face_offset[t];
    const int p = ncuts(fl.eab), q = m - p - ncuts(fl.ebc);
    for (int j = 0; j < m; ++j) {
      const int gA = G(ch.piece_chart[off + j]), gB = G(ch.piece_chart[off + j + 1]);
      count_edge(gA, gB);
      if (gA == gB || (q && j == p)) continue;
      const int n1 = 2 * (ch.edge_offset[fl.eac] + j);
      const int n2 = j < p ? 2 * (ch.edge_offset[fl.eab] + j) : 2 * (ch.edge_offset[fl.ebc] + j - p - q);
      if (gA >= 0) link(n1, n2);
      if (gB >= 0) link(n1 + 1, n2 + 1);
    }
  }
  // Saddle vertices: fans of the groups around them, and the segments leaving them.
  {
    std::vector<int> nb, gi, fan;
    for (std::size_t k = 0; k < graph.saddle_vertices.size(); ++k) {
      const int s = graph.saddle_vertices[k], rs = rank[s];
      const int wo = graph.wedge_offset[k];
      const int* wa = graph.wedge_arc.data() + wo;
      const int h0 = cn.out(s);
      one_ring(cn, s, nb);
      const int d = static_cast<int>(nb.size());
      gi.assign(d, -1);
      for (int i = 0; i < d; ++i) gi[i] = G(wa[i]);
      int start = -1;
      for (int i = 0; i < d; ++i)
        if (gi[i] != gi[(i + d - 1) % d]) {
          start = i;
          break;
        }
      if (start < 0) {  // one group all around: an interior vertex (or none)
        if (gi[0] >= 0) ++res[gi[0]].vertices;
        continue;
      }
      fan.assign(d, -1);
      int cur = -1;
      for (int q = 0; q < d; ++q) {
        const int i = (start + q) % d;
        if (q == 0 || gi[i] != gi[(i + d - 1) % d]) {
          cur = gi[i] >= 0 ? 2 * K + wo + i : -1;
          if (cur >= 0) {
            node_group[cur] = gi[i];
            ++res[gi[i]].vertices;
          }
        }
        fan[i] = cur;
      }
      int h = h0;
      for (int i = 0; i < d; ++i, h = cn.next(h ^ 1)) {
        const int third = cn.to(cn.next(h));
        const int j = nb[(i + d - 1) % d] == third ? (i + d - 1) % d : (i + 1) % d;
        const bool i_low = rank[nb[i]] < rs, j_low = rank[nb[j]] < rs;
        if (i_low == j_low) continue;  // s is not the middle vertex of this face
        const int t = cn.face(h);
        const FaceLocal fl = face_local(cn, rank, t);
        const int p = ncuts(fl.eab), off = ch.face_offset[t];
        const int gA = G(ch.piece_chart[off + p]), gB = G(ch.piece_chart[off + p + 1]);
        if (gA == gB) continue;
        const int lowi = i_low ? i : j, upi = i_low ? j : i;
        const int n1 = 2 * (ch.edge_offset[fl.eac] + p);
        if (gA >= 0) link(fan[lowi], n1);
        if (gB >= 0) link(fan[upi], n1 + 1);
      }
    }
  }
  // Boundary loops: the boundary graph is 2-regular; its cycles are the loops.
  for (std::size_t x = 0; x < nnodes; ++x) {
    const bool active = node_group[x] >= 0;
    if (active != (deg[x] == 2))
      throw ComputationError("reeb charts: boundary vertex of degree " + std::to_string(deg[x]) +
                             (active ? " (expected 2)" : " on no boundary"));
    if (active && uf.find(static_cast<int>(x)) == static_cast<int>(x)) ++res[node_group[x]].boundary_loops;
  }
  for (auto& r : res) {
    r.euler = static_cast<int>(r.vertices - r.edges + r.faces);
    const int twice = 2 - r.euler - r.boundary_loops;
    r.genus = (twice >= 0 && twice % 2 == 0) ? twice / 2 : -1;
  }
  return res;
}

PiecePolygon piece_polygon(const Mesh& mesh, const std::vector<double>& f, const ReebCharts& ch, int face,
                           int piece) {
  if (face < 0 || face >= static_cast<int>(mesh.n_faces()) ||
      ch.face_offset.size() != mesh.n_faces() + 1 || f.size() != mesh.n_vertices())
    throw InvalidInputError("piece_polygon: face out of range or charts / f not from this mesh");
  const int n = ch.pieces(face);
  if (piece < 0 || piece >= n) throw InvalidInputError("piece_polygon: piece out of range");
  const Conn cn{mesh};
  PiecePolygon out;
  const int h0 = cn.first(face), h1 = cn.next(h0), h2 = cn.next(h1);
  out.vertex = {cn.to(h0), cn.to(h1), cn.to(h2)};
  const double inf = std::numeric_limits<double>::infinity();
  const int coff = ch.face_offset[face] - face;
  const double lo = piece > 0 ? f[ch.cut_vertex[coff + piece - 1]] : -inf;
  const double hi = piece < n - 1 ? f[ch.cut_vertex[coff + piece]] : inf;
  using W = std::array<double, 3>;
  W poly[6], tmp[6];
  double fv[6], ftmp[6];
  int size = 3;
  for (int i = 0; i < 3; ++i) {
    poly[i] = W{0, 0, 0};
    poly[i][i] = 1;
    fv[i] = f[out.vertex[i]];
  }
  // Sutherland-Hodgman against sign * (f - level) >= 0.
  auto clip = [&](double level, double sign) {
    int k = 0;
    for (int i = 0; i < size; ++i) {
      const int j = (i + 1) % size;
      const double di = sign * (fv[i] - level), dj = sign * (fv[j] - level);
      if (di >= 0) {
        tmp[k] = poly[i];
        ftmp[k++] = fv[i];
      }
      if ((di >= 0) != (dj >= 0)) {
        const double u = di / (di - dj);
        for (int c = 0; c < 3; ++c) tmp[k][c] = poly[i][c] + u * (poly[j][c] - poly[i][c]);
        ftmp[k++] = fv[i] + u * (fv[j] - fv[i]);
      }
    }
    size = std::min(k, 5);
    for (int i = 0; i < size; ++i) {
      poly[i] = tmp[i];
      fv[i] = ftmp[i];
    }
  };
  if (lo > -inf) clip(lo, 1.0);
  if (hi < inf && size > 0) clip(hi, -1.0);
  out.size = size;
  for (int i = 0; i < size; ++i) out.weight[i] = poly[i];
  return out;
}

}  // namespace reeb::reebgraph
