#include "reeb/retrieval/signature.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <numeric>
#include <queue>
#include <unordered_map>

#include "reeb/mesh/attributes.h"
#include "reeb/mesh/cap.h"
#include "reeb/mesh/errors.h"
#include "reeb/mesh/io.h"
#include "reeb/morse/morse.h"
#include "reeb/retrieval/d2.h"
#include "reeb/reebgraph/reeb_charts.h"

namespace reeb::retrieval {

using reebgraph::ChartType;
using reebgraph::NodeType;

namespace {

bool is_extremum(NodeType t) { return t == NodeType::minimum || t == NodeType::maximum; }

// Node ranks: topological order of the arc DAG, ties by f (Kahn with a heap).
std::vector<int> node_ranks(const std::vector<ChartSignature>& charts, const std::vector<double>& node_f) {
  const int n = static_cast<int>(node_f.size());
  std::vector<int> indeg(static_cast<std::size_t>(n), 0);
  std::vector<std::vector<int>> up(static_cast<std::size_t>(n));
  for (auto& c : charts) {
    ++indeg[static_cast<std::size_t>(c.to)];
    up[static_cast<std::size_t>(c.from)].push_back(c.to);
  }
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> heap;
  for (int i = 0; i < n; ++i)
    if (indeg[static_cast<std::size_t>(i)] == 0) heap.push({node_f[static_cast<std::size_t>(i)], i});
  std::vector<int> rank(static_cast<std::size_t>(n), -1);
  int next = 0;
  while (!heap.empty()) {
    int v = heap.top().second;
    heap.pop();
    rank[static_cast<std::size_t>(v)] = next++;
    for (int w : up[static_cast<std::size_t>(v)])
      if (--indeg[static_cast<std::size_t>(w)] == 0) heap.push({node_f[static_cast<std::size_t>(w)], w});
  }
  if (next != n) throw ComputationError("find_patterns: the Reeb graph arcs contain a cycle");
  return rank;
}

}  // namespace

std::vector<ReebPattern> find_patterns(const std::vector<ChartSignature>& charts, const std::vector<double>& node_f) {
  const int n = static_cast<int>(node_f.size());
  for (auto& c : charts)
    if (c.from < 0 || c.from >= n || c.to < 0 || c.to >= n)
      throw InvalidInputError("find_patterns: chart end outside the node range");
  auto rank = node_ranks(charts, node_f);
  std::vector<std::vector<int>> incident(static_cast<std::size_t>(n));
  for (int i = 0; i < static_cast<int>(charts.size()); ++i) {
    incident[static_cast<std::size_t>(charts[static_cast<std::size_t>(i)].from)].push_back(i);
    incident[static_cast<std::size_t>(charts[static_cast<std::size_t>(i)].to)].push_back(i);
  }
  std::vector<ReebPattern> out;
  std::vector<int> arc_mark(charts.size(), -1), node_mark(static_cast<std::size_t>(n), -1);
  for (int i = 0; i < static_cast<int>(charts.size()); ++i) {
    const auto& root = charts[static_cast<std::size_t>(i)];
    if (root.type != ChartType::annulus) continue;
    const int s = root.from, level = rank[static_cast<std::size_t>(s)];
    ReebPattern p;
    p.root = i;
    arc_mark[static_cast<std::size_t>(i)] = i;
    std::vector<int> stack = {root.to}, arcs = {i};
    node_mark[static_cast<std::size_t>(root.to)] = i;
    int nodes = 1;
    bool ok = true;
    while (!stack.empty() && ok) {
      int v = stack.back();
      stack.pop_back();
      for (int a : incident[static_cast<std::size_t>(v)]) {
        if (arc_mark[static_cast<std::size_t>(a)] == i) continue;
        const auto& c = charts[static_cast<std::size_t>(a)];
        int w = c.from == v ? c.to : c.from;
        if (rank[static_cast<std::size_t>(w)] <= level) {  // another boundary at the level of s
          ok = false;
          break;
        }
        arc_mark[static_cast<std::size_t>(a)] = i;
        arcs.push_back(a);
        if (node_mark[static_cast<std::size_t>(w)] != i) {
          node_mark[static_cast<std::size_t>(w)] = i;
          ++nodes;
          stack.push_back(w);
        }
      }
    }
    if (!ok) continue;
    std::sort(arcs.begin(), arcs.end());
    for (int a : arcs) (charts[static_cast<std::size_t>(a)].type == ChartType::disk ? p.n_disk : p.n_annulus)++;
    // Closed at its lower end by one extra node (s): loops = E - (V + 1) + 1.
    p.graph_genus = static_cast<int>(arcs.size()) - nodes;
    p.charts = std::move(arcs);
    out.push_back(std::move(p));
  }
  return out;
}

namespace {

std::vector<double> morse_f_of(const Mesh& mesh) {
  auto fp = require(const_cast<Mesh&>(mesh), attr::morse_f);  // read only
  std::vector<double> f(mesh.n_vertices());
  for (auto v : mesh.vertices()) f[static_cast<std::size_t>(v.idx())] = fp[v];
  return f;
}

// Twice the area of a polygon given by barycentric weights, in the (w1, w2) plane.
template <class P>
double bary_twice_area(const P& poly, int n) {
  double w = 0;
  for (int i = 0; i < n; ++i) {
    const auto& a = poly[static_cast<std::size_t>(i)];
    const auto& b = poly[static_cast<std::size_t>((i + 1) % n)];
    w += a[1] * b[2] - b[1] * a[2];
  }
  return std::abs(w);
}

}  // namespace

ShapeSignature signature_from_graph(Mesh& mesh, const reebgraph::ReebGraph& graph, const SignatureParams& params) {
  require(mesh, attr::morse_f_initial);
  const auto f = morse_f_of(mesh);
  const auto charts = reebgraph::compute_reeb_charts(mesh, f, graph);
  return signature_from_graph(mesh, graph, charts, params);
}

ShapeSignature signature_from_graph(Mesh& mesh, const reebgraph::ReebGraph& graph, const reebgraph::ReebCharts& rc,
                                    const SignatureParams& params) {
  if (params.samples < 1) throw InvalidInputError("signature: samples must be >= 1");
  auto fI_prop = require(mesh, attr::morse_f_initial);
  const std::size_t nv = mesh.n_vertices(), nf = mesh.n_faces();
  if (graph.vertex_arc.size() != nv || rc.face_offset.size() != nf + 1 || rc.charts.size() != graph.arcs.size())
    throw InvalidInputError("signature: the Reeb graph / charts were not computed on this mesh");
  std::vector<double> fI(nv);
  std::vector<Vec3> pos(nv);
  for (auto v : mesh.vertices()) {
    fI[static_cast<std::size_t>(v.idx())] = fI_prop[v];
    pos[static_cast<std::size_t>(v.idx())] = mesh.point(v);
  }
  std::vector<std::array<int, 3>> tri(nf, {-1, -1, -1});
  for (auto f : mesh.faces()) {
    int k = 0;
    for (auto v : mesh.fv_range(f))
      if (k < 3) tri[static_cast<std::size_t>(f.idx())][static_cast<std::size_t>(k++)] = v.idx();
  }

  const int K = params.samples;
  ShapeSignature sig;
  sig.samples = K;
  sig.vertices = static_cast<int>(nv);
  sig.faces = static_cast<int>(nf);
  sig.components = graph.components;
  sig.loops = graph.loops();
  sig.node_f.reserve(graph.nodes.size());
  for (auto& n : graph.nodes) sig.node_f.push_back(n.f);

  // Per component: L = 1 / area-weighted mean |grad f_I| (f_I is a normalised geodesic distance).
  const int ncomp = std::max(1, graph.components);
  std::vector<double> area_sum(static_cast<std::size_t>(ncomp), 0), grad_sum(static_cast<std::size_t>(ncomp), 0);
  auto face_component = [&](std::size_t f) {
    int c = rc.piece_chart[static_cast<std::size_t>(rc.face_offset[f])];
    if (c < 0) return -1;
    return graph.nodes[static_cast<std::size_t>(graph.arcs[static_cast<std::size_t>(c)].from)].component;
  };
  for (std::size_t f = 0; f < nf; ++f) {
    auto [a, b, c] = tri[f];
    if (a < 0 || b < 0 || c < 0) continue;
    const Vec3 &pa = pos[static_cast<std::size_t>(a)], &pb = pos[static_cast<std::size_t>(b)],
               &pc = pos[static_cast<std::size_t>(c)];
    Vec3 n = (pb - pa) % (pc - pa);
    double twice = n.norm();
    if (!(twice > 0) || !std::isfinite(twice)) continue;
    const double area = 0.5 * twice;
    Vec3 N = n / twice;
    Vec3 g = (fI[static_cast<std::size_t>(a)] * (N % (pc - pb)) + fI[static_cast<std::size_t>(b)] * (N % (pa - pc)) +
              fI[static_cast<std::size_t>(c)] * (N % (pb - pa))) /
             twice;
    int comp = face_component(f);
    if (comp < 0 || comp >= ncomp) continue;
    area_sum[static_cast<std::size_t>(comp)] += area;
    grad_sum[static_cast<std::size_t>(comp)] += area * g.norm();
  }
  std::vector<double> L(static_cast<std::size_t>(ncomp));
  for (int c = 0; c < ncomp; ++c) {
    auto C = static_cast<std::size_t>(c);
    L[C] = grad_sum[C] > 0 ? area_sum[C] / grad_sum[C] : std::sqrt(std::max(area_sum[C], 1e-300));
  }

  // Charts: reference end (extremum of a disk, shortest boundary of an annulus), Δf_I.
  const std::size_t na = graph.arcs.size();
  sig.charts.resize(na);
  std::vector<double> f_ref(na, 0), delta(na, 0);
  for (std::size_t i = 0; i < na; ++i) {
    const auto& arc = graph.arcs[i];
    auto& c = sig.charts[i];
    c.type = arc.chart;
    c.from = arc.from;
    c.to = arc.to;
    const auto& lo = graph.nodes[static_cast<std::size_t>(arc.from)];
    const auto& hi = graph.nodes[static_cast<std::size_t>(arc.to)];
    c.from_extremum = is_extremum(lo.type);
    c.to_extremum = is_extremum(hi.type);
    int ref = arc.from, other = arc.to;
    if (c.type == ChartType::disk) {
      if (!c.from_extremum && c.to_extremum) std::swap(ref, other);
    } else if (!arc.vertices.empty()) {
      double p_lo = graph.contour_perimeter[static_cast<std::size_t>(arc.vertices.front())];
      double p_hi = graph.contour_perimeter[static_cast<std::size_t>(arc.vertices.back())];
      if (p_hi < p_lo) std::swap(ref, other);
    }
    f_ref[i] = fI[static_cast<std::size_t>(graph.nodes[static_cast<std::size_t>(ref)].vertex)];
    delta[i] = std::abs(fI[static_cast<std::size_t>(graph.nodes[static_cast<std::size_t>(other)].vertex)] - f_ref[i]);
  }
  // A(ρ_k) exactly on the refined charts: the area of every piece where
  // |f_I - f_ref| <= ρ_k Δf_I (f_I linear on each piece; ρ clamped to 1).
  // cum[C*K + k] accumulates pieces partly inside; full[] the first k from
  // which a piece is wholly inside (prefix-summed below).
  // The binned modes put every piece / face wholly into full[] at the bin of its mean ρ.
  std::vector<double> hist(na * static_cast<std::size_t>(K), 0.0), full(na * static_cast<std::size_t>(K) + 1, 0.0);
  auto bin_of = [K](double rho) { return static_cast<std::size_t>(std::clamp(static_cast<int>(std::ceil(rho * K)), 1, K) - 1); };
  if (params.area == ChartArea::face_bins) {
    if (graph.face_chart.size() != nf)
      throw InvalidInputError("signature: whole-face charts need a Reeb graph computed with charts");
    for (std::size_t f = 0; f < nf; ++f) {
      const int ci = graph.face_chart[f];
      auto [a, b, c] = tri[f];
      if (ci < 0 || a < 0 || b < 0 || c < 0) continue;
      const Vec3 &pa = pos[static_cast<std::size_t>(a)], &pb = pos[static_cast<std::size_t>(b)],
                 &pc = pos[static_cast<std::size_t>(c)];
      const double area = 0.5 * ((pb - pa) % (pc - pa)).norm();
      if (!(area > 0) || !std::isfinite(area)) continue;
      auto C = static_cast<std::size_t>(ci);
      sig.charts[C].area += area;
      sig.charts[C].faces += 1;
      if (!(delta[C] > 0)) continue;
      double rho = 0;
      for (int v : tri[f]) rho += std::min(1.0, std::abs(fI[static_cast<std::size_t>(v)] - f_ref[C]) / delta[C]);
      full[C * static_cast<std::size_t>(K) + bin_of(rho / 3)] += area;
    }
  }
  const std::vector<double> f_morse = morse_f_of(mesh);
  for (std::size_t f = 0; f < nf && params.area != ChartArea::face_bins; ++f) {
    const int np = rc.pieces(static_cast<int>(f));
    for (int j = 0; j < np; ++j) {
      const std::size_t piece = static_cast<std::size_t>(rc.face_offset[f] + j);
      const int ci = rc.piece_chart[piece];
      const double area = rc.piece_area[piece];
      if (ci < 0 || !(area > 0)) continue;
      auto C = static_cast<std::size_t>(ci);
      auto& chart = sig.charts[C];
      chart.area += area;
      chart.faces += 1;
      if (!(delta[C] > 0)) continue;
      const auto poly = reebgraph::piece_polygon(mesh, f_morse, rc, static_cast<int>(f), j);
      double g[5];
      double dmin = std::numeric_limits<double>::infinity(), dmax = 0;
      for (int i = 0; i < poly.size; ++i) {
        g[i] = 0;
        for (int k = 0; k < 3; ++k) g[i] += poly.weight[static_cast<std::size_t>(i)][static_cast<std::size_t>(k)] *
                                            fI[static_cast<std::size_t>(poly.vertex[static_cast<std::size_t>(k)])];
        dmax = std::max(dmax, std::abs(g[i] - f_ref[C]));
      }
      double gmin = *std::min_element(g, g + poly.size), gmax = *std::max_element(g, g + poly.size);
      dmin = (gmin <= f_ref[C] && f_ref[C] <= gmax) ? 0.0 : std::min(std::abs(gmin - f_ref[C]), std::abs(gmax - f_ref[C]));
      if (params.area == ChartArea::piece_bins) {
        double rho = 0;
        for (int i = 0; i < poly.size; ++i) rho += std::min(1.0, std::abs(g[i] - f_ref[C]) / delta[C]);
        full[C * static_cast<std::size_t>(K) + bin_of(rho / poly.size)] += area;
        continue;
      }
      // First k (0-based, ρ = (k+1)/K) with the piece wholly inside; the last sample takes everything.
      // In double before the cast: a sliver chart (tiny Δf_I) makes the ratio exceed int.
      const double kd = std::ceil(dmax / delta[C] * K) - 1;
      int kfull = !(kd < K - 1) ? K - 1 : kd <= 0 ? 0 : static_cast<int>(kd);
      while (kfull > 0 && (kfull) * delta[C] / K >= dmax) --kfull;
      full[C * static_cast<std::size_t>(K) + static_cast<std::size_t>(kfull)] += area;
      const double twice = bary_twice_area(poly.weight, poly.size);
      for (int k = 0; k < kfull; ++k) {
        const double r = (k + 1) * delta[C] / K;
        if (r <= dmin) continue;
        // Clip the polygon to f_ref - r <= f_I <= f_ref + r.
        std::array<std::array<double, 3>, 7> P, Q;
        double gp[7], gq[7];
        int n = poly.size;
        for (int i = 0; i < n; ++i) {
          P[static_cast<std::size_t>(i)] = poly.weight[static_cast<std::size_t>(i)];
          gp[i] = g[i];
        }
        for (int side = 0; side < 2 && n > 0; ++side) {
          const double level = side == 0 ? f_ref[C] - r : f_ref[C] + r, sign = side == 0 ? 1.0 : -1.0;
          int m = 0;
          for (int i = 0; i < n; ++i) {
            const int i2 = (i + 1) % n;
            const double di = sign * (gp[i] - level), dj = sign * (gp[i2] - level);
            if (di >= 0) {
              Q[static_cast<std::size_t>(m)] = P[static_cast<std::size_t>(i)];
              gq[m++] = gp[i];
            }
            if ((di >= 0) != (dj >= 0) && m < 7) {
              const double u = di / (di - dj);
              for (int c = 0; c < 3; ++c)
                Q[static_cast<std::size_t>(m)][static_cast<std::size_t>(c)] =
                    P[static_cast<std::size_t>(i)][static_cast<std::size_t>(c)] +
                    u * (P[static_cast<std::size_t>(i2)][static_cast<std::size_t>(c)] -
                         P[static_cast<std::size_t>(i)][static_cast<std::size_t>(c)]);
              gq[m++] = gp[i] + u * (gp[i2] - gp[i]);
            }
          }
          n = m;
          P = Q;
          std::copy(gq, gq + m, gp);
        }
        if (n >= 3 && twice > 0)
          hist[C * static_cast<std::size_t>(K) + static_cast<std::size_t>(k)] +=
              area * std::min(1.0, bary_twice_area(P, n) / twice);
      }
    }
  }
  for (std::size_t i = 0; i < na; ++i) {
    auto& c = sig.charts[i];
    c.stretch.assign(static_cast<std::size_t>(K), 0.0f);
    int comp = graph.nodes[static_cast<std::size_t>(graph.arcs[i].from)].component;
    double len = L[static_cast<std::size_t>(std::clamp(comp, 0, ncomp - 1))] * delta[i];
    if (!(len > 0)) continue;
    double whole = 0;  // pieces wholly inside from sample k on
    for (int k = 0; k < K; ++k) {
      whole += full[i * static_cast<std::size_t>(K) + static_cast<std::size_t>(k)];
      const double cum = whole + hist[i * static_cast<std::size_t>(K) + static_cast<std::size_t>(k)];
      double rho = static_cast<double>(k + 1) / K;
      double canonical = c.type == ChartType::disk ? M_PI * rho * rho : M_PI * ((rho + 1) * (rho + 1) - 1);
      c.stretch[static_cast<std::size_t>(k)] = static_cast<float>(cum / (len * len) / canonical);
    }
  }
  sig.adjacency = graph.chart_adjacency;
  if (sig.adjacency.size() != na) {  // built without the dual graph: rebuild it from shared nodes
    sig.adjacency.assign(na, {});
    for (auto& n : graph.nodes)
      for (int a : n.arcs)
        for (int b : n.arcs)
          if (a != b) sig.adjacency[static_cast<std::size_t>(a)].push_back(b);
    for (auto& adj : sig.adjacency) {
      std::sort(adj.begin(), adj.end());
      adj.erase(std::unique(adj.begin(), adj.end()), adj.end());
    }
  }
  sig.patterns = find_patterns(sig.charts, sig.node_f);
  return sig;
}

ShapeSignature compute_signature(Mesh& mesh, const SignatureParams& params) {
  morse::MorseParams mp;
  mp.progress = params.progress;
  auto morse_result = morse::compute_morse_function(mesh, mp);
  reebgraph::ReebParams rp;
  rp.charts = params.area == ChartArea::face_bins;  // whole-face labels only for that mode
  rp.progress = params.progress;
  auto graph = reebgraph::compute_reeb_graph(mesh, rp);
  reebgraph::ChartParams cp;
  cp.progress = params.progress;
  const auto charts = reebgraph::compute_reeb_charts(mesh, morse_f_of(mesh), graph, cp);
  auto sig = signature_from_graph(mesh, graph, charts, params);
  sig.features = static_cast<int>(morse_result.features.size());
  if (params.d2) sig.d2 = compute_d2(mesh);
  return sig;
}

ShapeSignature compute_signature_file(const std::string& path, const SignatureParams& params) {
  Mesh mesh = load_mesh(path);
  try {
    cap_boundaries(mesh);  // holes are closed for the analysis (SPEC.md §2)
    return compute_signature(mesh, params);
  } catch (const InvalidInputError& e) {
    throw InvalidInputError(path + ": " + e.what());
  } catch (const ComputationError& e) {
    throw ComputationError(path + ": " + e.what());
  } catch (const MissingAttributeError& e) {
    throw ComputationError(path + ": " + e.what());
  }
}

std::vector<PatternCheck> check_structural_signatures(const Mesh& mesh, const reebgraph::ReebGraph& graph,
                                                      const ShapeSignature& sig) {
  const auto charts = reebgraph::compute_reeb_charts(mesh, morse_f_of(mesh), graph);
  return check_structural_signatures(mesh, graph, charts, sig);
}

std::vector<PatternCheck> check_structural_signatures(const Mesh& mesh, const reebgraph::ReebGraph& graph,
                                                      const reebgraph::ReebCharts& charts, const ShapeSignature& sig) {
  if (charts.charts.size() != graph.arcs.size())
    throw InvalidInputError("check_structural_signatures: charts and graph do not match");
  std::vector<PatternCheck> out;
  std::vector<int> group(graph.arcs.size(), -1);
  for (auto& p : sig.patterns) {
    PatternCheck chk;
    chk.root = p.root;
    chk.n_disk = p.n_disk;
    chk.n_annulus = p.n_annulus;
    for (int c : p.charts) {
      if (c < 0 || c >= static_cast<int>(group.size()))
        throw InvalidInputError("check_structural_signatures: pattern chart out of range");
      group[static_cast<std::size_t>(c)] = 0;
    }
    const auto topo = reebgraph::chart_group_topology(mesh, graph, charts, group, 1).front();
    for (int c : p.charts) group[static_cast<std::size_t>(c)] = -1;
    chk.boundary_loops = topo.boundary_loops;
    chk.surface_genus = topo.genus;
    chk.holds = topo.boundary_loops == 1 && topo.genus >= 0 && p.n_disk == p.n_annulus + 1 - 3 * topo.genus;
    out.push_back(chk);
  }
  return out;
}

double stretch_distance(const std::vector<float>& a, const std::vector<float>& b) {
  if (a.size() != b.size()) throw InvalidInputError("stretch_distance: signatures of different lengths");
  double num = 0, den = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    num += std::abs(static_cast<double>(a[i]) - b[i]);
    den += std::abs(static_cast<double>(a[i])) + std::abs(static_cast<double>(b[i]));
  }
  return den > 0 ? num / den : 0.0;
}

// ---- serialisation -----------------------------------------------------------

namespace {

constexpr char kMagic[4] = {'R', 'B', 'S', 'G'};

struct Writer {
  std::vector<std::uint8_t> out;
  template <class T>
  void put(T v) {
    std::uint8_t b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));  // little-endian hosts only (checked at decode by the magic + version)
    out.insert(out.end(), b, b + sizeof(T));
  }
  void i32(int v) { put<std::int32_t>(static_cast<std::int32_t>(v)); }
};

struct Reader {
  const std::vector<std::uint8_t>& in;
  std::size_t pos = 0;
  template <class T>
  T get() {
    if (pos + sizeof(T) > in.size()) throw InvalidInputError("signature blob is truncated");
    T v;
    std::memcpy(&v, in.data() + pos, sizeof(T));
    pos += sizeof(T);
    return v;
  }
  int i32() { return get<std::int32_t>(); }
  int count(std::size_t max) {
    int n = i32();
    if (n < 0 || static_cast<std::size_t>(n) > max) throw InvalidInputError("signature blob is inconsistent (bad count)");
    return n;
  }
};

}  // namespace

std::vector<std::uint8_t> serialize(const ShapeSignature& sig) {
  Writer w;
  w.out.insert(w.out.end(), kMagic, kMagic + 4);
  w.i32(kSignatureFormatVersion);
  w.i32(sig.samples);
  w.i32(sig.vertices);
  w.i32(sig.faces);
  w.i32(sig.components);
  w.i32(sig.loops);
  w.i32(sig.features);
  w.i32(static_cast<int>(sig.node_f.size()));
  for (double f : sig.node_f) w.put<double>(f);
  w.i32(static_cast<int>(sig.charts.size()));
  for (auto& c : sig.charts) {
    w.put<std::uint8_t>(static_cast<std::uint8_t>((c.type == ChartType::disk ? 1 : 0) | (c.from_extremum ? 2 : 0) |
                                                  (c.to_extremum ? 4 : 0)));
    w.i32(c.from);
    w.i32(c.to);
    w.put<double>(c.area);
    w.i32(c.faces);
    for (int k = 0; k < sig.samples; ++k)
      w.put<float>(static_cast<std::size_t>(k) < c.stretch.size() ? c.stretch[static_cast<std::size_t>(k)] : 0.0f);
  }
  for (auto& adj : sig.adjacency) {
    w.i32(static_cast<int>(adj.size()));
    for (int a : adj) w.i32(a);
  }
  w.i32(static_cast<int>(sig.patterns.size()));
  for (auto& p : sig.patterns) {
    w.i32(p.root);
    w.i32(p.n_disk);
    w.i32(p.n_annulus);
    w.i32(p.graph_genus);
    w.i32(static_cast<int>(p.charts.size()));
    for (int c : p.charts) w.i32(c);
  }
  w.i32(static_cast<int>(sig.d2.size()));
  for (double x : sig.d2) w.put<double>(x);
  return std::move(w.out);
}

ShapeSignature deserialize(const std::vector<std::uint8_t>& blob) {
  if (blob.size() < 8 || std::memcmp(blob.data(), kMagic, 4) != 0)
    throw InvalidInputError("not a reebtool signature blob (bad magic)");
  Reader r{blob, 4};
  int version = r.i32();
  if (version != kSignatureFormatVersion)
    throw InvalidInputError("signature blob format " + std::to_string(version) + ", this build reads " +
                            std::to_string(kSignatureFormatVersion) + " (re-run reebtool index)");
  const std::size_t max = blob.size();
  ShapeSignature s;
  s.samples = r.count(4096);
  s.vertices = r.i32();
  s.faces = r.i32();
  s.components = r.i32();
  s.loops = r.i32();
  s.features = r.i32();
  s.node_f.resize(static_cast<std::size_t>(r.count(max)));
  for (auto& f : s.node_f) f = r.get<double>();
  const int nc = r.count(max);
  const int nn = static_cast<int>(s.node_f.size());
  s.charts.resize(static_cast<std::size_t>(nc));
  for (auto& c : s.charts) {
    auto flags = r.get<std::uint8_t>();
    c.type = (flags & 1) ? ChartType::disk : ChartType::annulus;
    c.from_extremum = flags & 2;
    c.to_extremum = flags & 4;
    c.from = r.i32();
    c.to = r.i32();
    if (c.from < 0 || c.from >= nn || c.to < 0 || c.to >= nn)
      throw InvalidInputError("signature blob is inconsistent (chart end out of range)");
    c.area = r.get<double>();
    c.faces = r.i32();
    c.stretch.resize(static_cast<std::size_t>(s.samples));
    for (auto& x : c.stretch) x = r.get<float>();
  }
  s.adjacency.resize(static_cast<std::size_t>(nc));
  for (auto& adj : s.adjacency) {
    adj.resize(static_cast<std::size_t>(r.count(static_cast<std::size_t>(nc))));
    for (auto& a : adj) {
      a = r.i32();
      if (a < 0 || a >= nc) throw InvalidInputError("signature blob is inconsistent (adjacency)");
    }
  }
  s.patterns.resize(static_cast<std::size_t>(r.count(static_cast<std::size_t>(nc))));
  for (auto& p : s.patterns) {
    p.root = r.i32();
    p.n_disk = r.i32();
    p.n_annulus = r.i32();
    p.graph_genus = r.i32();
    p.charts.resize(static_cast<std::size_t>(r.count(static_cast<std::size_t>(nc))));
    for (auto& c : p.charts) {
      c = r.i32();
      if (c < 0 || c >= nc) throw InvalidInputError("signature blob is inconsistent (pattern chart)");
    }
    if (p.root < 0 || p.root >= nc) throw InvalidInputError("signature blob is inconsistent (pattern root)");
  }
  s.d2.resize(static_cast<std::size_t>(r.count(max)));
  for (auto& x : s.d2) x = r.get<double>();
  if (r.pos != blob.size()) throw InvalidInputError("signature blob has trailing bytes");
  return s;
}

}  // namespace reeb::retrieval
