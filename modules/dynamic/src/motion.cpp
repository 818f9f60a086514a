#include "reeb/dynamic/motion.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>
#include <string>

#include "reeb/mesh/attributes.h"
#include "reeb/mesh/errors.h"
#include "reeb/morse/morse.h"

namespace reeb::dynamic {

const char* node_type_name(NodeType type) {
  switch (type) {
    case NodeType::critical: return "critical";
    case NodeType::elastic: return "elastic";
  }
  return "?";
}

int MotionSegmentation::count(NodeType type) const {
  return static_cast<int>(std::count_if(nodes.begin(), nodes.end(), [&](const Node& n) { return n.type == type; }));
}

std::vector<double> edge_length_deviation(const Mesh& mesh, const std::vector<std::vector<Vec3>>& frames) {
  const std::size_t nv = mesh.n_vertices();
  for (std::size_t t = 0; t < frames.size(); ++t) {
    if (frames[t].size() != nv)
      throw InvalidInputError("edge_length_deviation: frame " + std::to_string(t) + " has " +
                              std::to_string(frames[t].size()) + " positions, the mesh has " + std::to_string(nv) +
                              " vertices");
    for (std::size_t v = 0; v < nv; ++v) {
      const Vec3& p = frames[t][v];
      if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
        throw InvalidInputError("edge_length_deviation: frame " + std::to_string(t) + ", vertex " +
                                std::to_string(v) + " has a non-finite coordinate");
    }
  }
  // Flat edge list and link sizes, copied out of OpenMesh once.
  std::vector<int> ea, eb;
  ea.reserve(mesh.n_edges());
  eb.reserve(mesh.n_edges());
  std::vector<int> link(nv, 0);
  for (auto e : mesh.edges()) {
    int a = e.v0().idx(), b = e.v1().idx();
    ea.push_back(a);
    eb.push_back(b);
    ++link[a];
    ++link[b];
  }
  std::vector<double> sum(nv, 0.0);
  const std::size_t ne = ea.size();
  std::vector<double> prev(ne), cur(ne);
  for (std::size_t t = 0; t < frames.size(); ++t) {
    const std::vector<Vec3>& p = frames[t];
    for (std::size_t e = 0; e < ne; ++e) cur[e] = (p[ea[e]] - p[eb[e]]).norm();
    if (t > 0)
      for (std::size_t e = 0; e < ne; ++e) {
        const double d = cur[e] - prev[e];
        sum[ea[e]] += d * d;
        sum[eb[e]] += d * d;
      }
    std::swap(prev, cur);
  }
  for (std::size_t v = 0; v < nv; ++v)
    if (link[v] > 0) sum[v] /= link[v];
  return sum;
}

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

int find(std::vector<int>& uf, int x) {
  while (uf[x] != x) x = uf[x] = uf[uf[x]];
  return x;
}

}  // namespace

MotionSegmentation analyze_motion(Animation& anim, const MotionParams& params) {
  auto fail = [](const std::string& what) { throw InvalidInputError("analyze_motion: " + what); };
  Mesh& mesh = anim.mesh;
  const std::size_t nv = mesh.n_vertices();
  if (anim.frames.size() < 2)
    fail("an animation needs at least 2 frames (" + std::to_string(anim.frames.size()) + " given)");
  if (mesh.n_faces() == 0) fail("the mesh has no faces");
  if (!(params.cutoff >= 0) || !(params.delta >= 0) || !(params.min_relative >= 0) || !(params.min_relative <= 1) ||
      !(params.samples_per_unit > 0) || params.min_arc_vertices < 0)
    fail("cutoff and delta must be >= 0, min_relative in [0, 1], samples_per_unit > 0, min_arc_vertices >= 0");

  MotionSegmentation res;
  // --- 1. L_d (eq. 8.2).
  auto t0 = Clock::now();
  report_progress(params.progress, "edge-length deviation", 0.0);
  res.deviation = edge_length_deviation(mesh, anim.frames);
  {
    auto prop = publish(mesh, attr::motion_deviation);
    for (auto v : mesh.vertices()) prop[v] = res.deviation[v.idx()];
    const std::size_t n = std::min(anim.original_vertices ? anim.original_vertices : nv, nv);
    if (n > 0) {
      auto mm = std::minmax_element(res.deviation.begin(), res.deviation.begin() + static_cast<std::ptrdiff_t>(n));
      res.deviation_min = *mm.first;
      res.deviation_max = *mm.second;
    }
  }
  report_progress(params.progress, "edge-length deviation", 1.0);
  res.times.deviation = seconds_since(t0);

  // --- 2. Morse function and enhanced Reeb graph of the first frame, once.
  t0 = Clock::now();
  morse::MorseParams mp;
  mp.epsilon = params.epsilon;
  mp.progress = params.progress;
  morse::MorseResult morse = morse::compute_morse_function(mesh, mp);
  res.times.morse = seconds_since(t0);
  t0 = Clock::now();
  reebgraph::ReebParams rp;
  rp.fields = {&res.deviation};
  rp.progress = params.progress;
  res.graph = reebgraph::compute_reeb_graph(mesh, morse.f, rp);
  res.times.reeb = seconds_since(t0);
  const reebgraph::ReebGraph& graph = res.graph;
  const std::vector<double>& fi = morse.f_initial;
  const std::vector<double>& f = morse.f;

  // --- 3. Critical nodes: nodes sharing a vertex (unfolded degenerate saddles) collapse.
  t0 = Clock::now();
  const auto& gnodes = graph.nodes;
  const auto& arcs = graph.arcs;
  const int n_gnodes = static_cast<int>(gnodes.size());
  const int n_arcs = static_cast<int>(arcs.size());
  std::vector<int> uf(n_gnodes);
  std::iota(uf.begin(), uf.end(), 0);
  {
    std::vector<int> first_at(nv, -1);
    for (const auto& n : gnodes) {
      int& fa = first_at[n.vertex];
      if (fa < 0) fa = n.id;
      else uf[find(uf, n.id)] = find(uf, fa);
    }
  }
  std::vector<int> node_of(n_gnodes, -1), group_node(n_gnodes, -1);
  for (const auto& n : gnodes) {
    const int g = find(uf, n.id);
    if (group_node[g] < 0) {
      Node node;
      node.id = static_cast<int>(res.nodes.size());
      node.type = NodeType::critical;
      node.vertex = n.vertex;
      node.component = n.component;
      node.f_initial = fi[n.vertex];
      node.position = graph.contour_barycenter[n.vertex];
      node.critical = n.type == reebgraph::NodeType::minimum   ? "minimum"
                      : n.type == reebgraph::NodeType::maximum ? "maximum"
                                                               : "saddle";
      res.nodes.push_back(node);
      group_node[g] = node.id;
    }
    node_of[n.id] = group_node[g];
    if (n.type == reebgraph::NodeType::split_saddle || n.type == reebgraph::NodeType::merge_saddle)
      res.nodes[group_node[g]].critical = "saddle";
  }

  // --- 4. Per-arc signals (length-weighted mean of L_d on the contours), filtered.
  res.signals.resize(n_arcs);
  skeleton::LowPassFilter filter;
  std::vector<double> pos, val;
  std::vector<std::vector<double>> mono(n_arcs);  // running max of f_I along each arc (monotone positions)
  double gmax = 0;
  for (int ai = 0; ai < n_arcs; ++ai) {
    const auto& a = arcs[ai];
    report_progress(params.progress, "elastic contours", 0.5 * ai / std::max(1, n_arcs));
    ElasticSignal& sig = res.signals[ai];
    sig.arc = ai;
    const std::size_t m = a.vertices.size();
    if (m == 0) continue;
    pos.assign(m, 0.0);
    val.assign(m, 0.0);
    mono[ai].resize(m);
    double run = -INFINITY;
    for (std::size_t i = 0; i < m; ++i) {
      const int v = a.vertices[i];
      pos[i] = fi[v];
      const double per = graph.contour_perimeter[v];
      val[i] = per > 0 ? graph.contour_field_sum[0][v] / (2.0 * per) : NAN;
      run = std::max(run, fi[v]);
      mono[ai][i] = run;
    }
    const double lo = *std::min_element(pos.begin(), pos.end()), hi = *std::max_element(pos.begin(), pos.end());
    auto samples = static_cast<std::size_t>(std::lround((hi - lo) * params.samples_per_unit));
    samples = std::clamp<std::size_t>(samples, 1, m);
    std::size_t pow2 = 1;  // few distinct FFTW plans
    while (pow2 < samples) pow2 <<= 1;
    samples = samples >= 3 ? pow2 : samples;
    sig.g = skeleton::resample_uniform(pos, val, samples);
    sig.g_hat = filter.apply(sig.g, params.cutoff);
    if (static_cast<int>(m) >= params.min_arc_vertices)
      for (double x : sig.g_hat.values)
        if (std::isfinite(x)) gmax = std::max(gmax, x);
  }
  // Floor against round-off: a rigid sequence has |d_t - d_t+1| ~ 1e-16 of an edge.
  double mean_edge = 0;
  for (auto e : mesh.edges()) mean_edge += mesh.calc_edge_length(e);
  mean_edge /= std::max<std::size_t>(1, mesh.n_edges());
  const double floor = 1e-20 * mean_edge * mean_edge;
  const double thr = std::max(params.min_relative * gmax, floor);

  // Elastic maxima: interior maxima of g_hat above thr are the negative minima of thr - g_hat.
  std::vector<std::vector<int>> cuts(n_arcs);  // arc vertex indices of the elastic contours, increasing
  for (int ai = 0; ai < n_arcs; ++ai) {
    report_progress(params.progress, "elastic contours", 0.5 + 0.5 * ai / std::max(1, n_arcs));
    const auto& a = arcs[ai];
    ElasticSignal& sig = res.signals[ai];
    const std::size_t m = a.vertices.size();
    if (gmax <= floor || static_cast<int>(m) < params.min_arc_vertices || sig.g_hat.values.size() < 3) continue;
    skeleton::UniformSignal inv = sig.g_hat;
    for (double& x : inv.values) x = std::isfinite(x) ? thr - x : 0.0;
    // Consecutive maxima with no deep dip between them bound one elastic band: merged at their midpoint.
    const std::vector<std::size_t> peaks = skeleton::negative_minima(inv, params.delta);
    std::vector<std::pair<std::size_t, std::size_t>> groups;  // first and last peak of each band
    for (std::size_t k : peaks) {
      if (!groups.empty() && params.merge_ratio > 0) {
        const std::size_t a = groups.back().second;
        double dip = INFINITY;
        for (std::size_t i = a; i <= k; ++i) dip = std::min(dip, sig.g_hat.values[i]);
        if (dip >= params.merge_ratio * std::min(sig.g_hat.values[a], sig.g_hat.values[k])) {
          groups.back().second = k;
          continue;
        }
      }
      groups.push_back({k, k});
    }
    for (const auto& [k0, k1] : groups) {
      const double x = 0.5 * (sig.g_hat.position(k0) + sig.g_hat.position(k1));
      std::size_t k = k0;
      for (std::size_t i = k0; i <= k1; ++i)
        if (sig.g_hat.values[i] > sig.g_hat.values[k]) k = i;
      auto idx = static_cast<std::size_t>(std::lower_bound(mono[ai].begin(), mono[ai].end(), x) - mono[ai].begin());
      idx = std::min(idx, m - 1);
      if (idx == 0 || (!cuts[ai].empty() && static_cast<int>(idx) <= cuts[ai].back())) continue;
      cuts[ai].push_back(static_cast<int>(idx));
      sig.maxima.push_back(k);
      Node node;
      node.id = static_cast<int>(res.nodes.size());
      node.type = NodeType::elastic;
      node.vertex = a.vertices[idx];
      node.arc = ai;
      node.component = gnodes[a.from].component;
      node.f_initial = fi[node.vertex];
      node.measure = sig.g_hat.values[k];
      node.position = graph.contour_barycenter[node.vertex];
      node.critical = "elastic";
      res.nodes.push_back(node);
    }
  }
  report_progress(params.progress, "elastic contours", 1.0);
  res.times.elastic = seconds_since(t0);

  // --- 5. Segments: one per arc piece between consecutive boundaries.
  t0 = Clock::now();
  std::vector<int> piece_base(n_arcs, -1);
  std::vector<std::vector<double>> cut_f(n_arcs);
  {
    int next_elastic = 0;
    for (const auto& n : res.nodes)
      if (n.type == NodeType::critical) ++next_elastic;  // elastic nodes follow the critical ones
    for (int ai = 0; ai < n_arcs; ++ai) {
      const auto& a = arcs[ai];
      const int na = node_of[a.from], nb = node_of[a.to];
      if (a.vertices.empty() && na == nb) continue;  // zero-length arc of an unfolded saddle
      piece_base[ai] = static_cast<int>(res.edges.size());
      int prev = na;
      for (int idx : cuts[ai]) {
        cut_f[ai].push_back(f[a.vertices[idx]]);
        res.edges.push_back({static_cast<int>(res.edges.size()), prev, next_elastic, ai, 0});
        prev = next_elastic++;
      }
      res.edges.push_back({static_cast<int>(res.edges.size()), prev, nb, ai, 0});
    }
  }
  // Boundary edges: the polygons of the saddle contours (topological) and elastic contours.
  std::vector<char> boundary(mesh.n_edges(), 0);
  {
    std::vector<int> vertices;
    for (const auto& n : res.nodes)
      if (n.type == NodeType::elastic || n.critical == "saddle") vertices.push_back(n.vertex);
    for (std::size_t i = 0; i < vertices.size(); ++i) {
      report_progress(params.progress, "segments", 0.5 * i / std::max<std::size_t>(1, vertices.size()));
      const reebgraph::Contour c = reebgraph::extract_contour(mesh, f, VertexHandle(vertices[i]));
      for (const auto& e : c.edges) {
        const HalfedgeHandle h = mesh.find_halfedge(VertexHandle(e[0]), VertexHandle(e[1]));
        if (h.is_valid()) boundary[mesh.edge_handle(h).idx()] = 1;
      }
    }
  }
  const int nf = static_cast<int>(mesh.n_faces());
  std::vector<int> fuf(nf);
  std::iota(fuf.begin(), fuf.end(), 0);
  for (auto e : mesh.edges()) {
    if (boundary[e.idx()] || mesh.is_boundary(e)) continue;
    const int a = mesh.face_handle(mesh.halfedge_handle(e, 0)).idx(), b = mesh.face_handle(mesh.halfedge_handle(e, 1)).idx();
    const int ra = find(fuf, a), rb = find(fuf, b);
    if (ra != rb) fuf[ra] = rb;
  }
  // The arc piece of each face: its chart arc (the curve holding it just before its
  // middle vertex is swept) and that vertex's level against the arc's cuts.
  std::vector<int> face_piece(nf, -1);
  for (auto fh : mesh.faces()) {
    const int fid = fh.idx();
    const int ai = fid < static_cast<int>(graph.face_chart.size()) ? graph.face_chart[fid] : -1;
    if (ai < 0 || ai >= n_arcs || piece_base[ai] < 0) continue;
    double fv[3];
    int k = 0;
    for (auto v : mesh.fv_range(fh)) fv[k++] = f[v.idx()];
    std::sort(fv, fv + 3);
    const auto& cf = cut_f[ai];
    const int piece = static_cast<int>(std::lower_bound(cf.begin(), cf.end(), fv[1]) - cf.begin());
    face_piece[fid] = piece_base[ai] + piece;
  }
  // Each region takes the piece most of its faces belong to.
  std::vector<int> root_index(nf, -1);
  std::vector<int> roots;
  for (int i = 0; i < nf; ++i) {
    const int r = find(fuf, i);
    if (root_index[r] < 0) {
      root_index[r] = static_cast<int>(roots.size());
      roots.push_back(r);
    }
  }
  res.components = static_cast<int>(roots.size());
  std::vector<std::vector<std::pair<int, int>>> votes(roots.size());  // (piece, count), few per region
  for (int i = 0; i < nf; ++i) {
    if (face_piece[i] < 0) continue;
    auto& v = votes[root_index[find(fuf, i)]];
    auto it = std::find_if(v.begin(), v.end(), [&](const auto& p) { return p.first == face_piece[i]; });
    if (it == v.end()) v.push_back({face_piece[i], 1});
    else ++it->second;
  }
  std::vector<int> region_label(roots.size(), -1);
  for (std::size_t r = 0; r < roots.size(); ++r) {
    int best = -1, cnt = 0;
    for (const auto& p : votes[r])
      if (p.second > cnt || (p.second == cnt && p.first < best)) best = p.first, cnt = p.second;
    region_label[r] = best;
  }
  std::vector<int> label(nf, -1);
  for (int i = 0; i < nf; ++i) label[i] = region_label[root_index[find(fuf, i)]];
  // Regions without any vote (faces of zero-length arcs only): take a neighbour's label.
  for (bool changed = true; changed;) {
    changed = false;
    for (auto fh : mesh.faces()) {
      if (label[fh.idx()] >= 0) continue;
      for (auto g : mesh.ff_range(fh))
        if (label[g.idx()] >= 0) {
          label[fh.idx()] = label[g.idx()];
          changed = true;
          break;
        }
    }
  }
  {
    auto prop = publish(mesh, attr::motion_segment);
    const std::size_t n_orig = anim.original_faces ? std::min(anim.original_faces, mesh.n_faces()) : mesh.n_faces();
    res.face_segment.assign(label.begin(), label.begin() + static_cast<std::ptrdiff_t>(n_orig));
    for (auto fh : mesh.faces())
      prop[fh] = static_cast<std::size_t>(fh.idx()) < n_orig ? label[fh.idx()] : -1;
    for (int l : res.face_segment)
      if (l >= 0) ++res.edges[l].faces;
  }
  report_progress(params.progress, "segments", 1.0);
  res.times.segments = seconds_since(t0);
  return res;
}

}  // namespace reeb::dynamic
