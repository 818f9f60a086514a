#include "reeb/dynamic/motion.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <string>

#include <Eigen/Dense>

#include "reeb/mesh/attributes.h"
#include "reeb/mesh/errors.h"
#include "reeb/morse/morse.h"
#include "reeb/reebgraph/reeb_charts.h"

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

constexpr double kPi = 3.14159265358979323846;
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
      !(params.samples_per_unit > 0) || params.min_arc_vertices < 0 || !(params.arc_relative >= 0) ||
      !(params.arc_relative <= 1) || !(params.floor_relative >= 0) || !(params.floor_relative <= 1) ||
      !(params.threshold_radius_power >= 0) ||
      !(params.merge_span >= 0) || !(params.fit_rigid_fraction > 0) || !(params.fit_rigid_fraction <= 1) ||
      params.saddle_side_fit < 0 || params.saddle_side_fit > 2 || !(params.saddle_side_reach >= 0) ||
      !(params.saddle_side_rigid_fraction > 0) || !(params.saddle_side_rigid_fraction <= 1) ||
      !(params.end_trim_fraction > 0) || !(params.end_trim_fraction <= 1) || !(params.end_reach >= 0) ||
      !(params.end_axis_step >= 0) || !(params.merge_prefer_fit >= 0) || !(params.merge_prefer_fit <= 1))
    fail("cutoff, delta and merge_span must be >= 0, min_relative, arc_relative and floor_relative in [0, 1], "
         "samples_per_unit > 0, min_arc_vertices >= 0, fit_rigid_fraction, saddle_side_rigid_fraction and end_trim_fraction "
         "in (0, 1], "
         "saddle_side_fit in {0, 1, 2}, saddle_side_reach, end_reach, end_axis_step and "
         "threshold_radius_power >= 0, merge_prefer_fit in [0, 1]");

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
      node.contour_barycenter = node.position;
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
  int gmax_arc = -1;
  std::vector<double> arc_max(n_arcs, 0.0);  // largest g_hat of each arc
  std::vector<double> arc_max_at(n_arcs, 0.0), arc_inner_max(n_arcs, 0.0), arc_inner_at(n_arcs, 0.0);
  auto is_saddle_node = [&](int node) {
    const auto t = gnodes[node].type;
    return t == reebgraph::NodeType::split_saddle || t == reebgraph::NodeType::merge_saddle;
  };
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
    sig.g = skeleton::resample_arc(pos, val, params.samples_per_unit);
    sig.g_hat = filter.apply(sig.g, params.cutoff);
    for (std::size_t k = 0; k < sig.g_hat.values.size(); ++k) {
      const double x = sig.g_hat.values[k];
      if (!std::isfinite(x)) continue;
      if (x > arc_max[ai]) arc_max[ai] = x, arc_max_at[ai] = sig.g_hat.position(k);
      const double skip = params.threshold_radius_power > 0 ? params.delta : 0.0;
      const double p = sig.g_hat.position(k);
      const bool near_end = skip > 0 && ((is_saddle_node(a.from) && p - sig.g_hat.position(0) < skip) ||
                                         (is_saddle_node(a.to) && sig.g_hat.position(sig.g_hat.values.size() - 1) - p < skip));
      if (!near_end && x > arc_inner_max[ai]) arc_inner_max[ai] = x, arc_inner_at[ai] = p;
    }
    if (static_cast<int>(m) >= params.min_arc_vertices && arc_max[ai] > gmax) gmax = arc_max[ai], gmax_arc = ai;
  }
  auto radius_at = [&](int ai, double x) {
    const auto& mv = mono[ai];
    if (mv.empty()) return 0.0;
    auto idx = static_cast<std::size_t>(std::lower_bound(mv.begin(), mv.end(), x) - mv.begin());
    const int v = arcs[ai].vertices[std::min(idx, mv.size() - 1)];
    return graph.contour_perimeter[v] / (2.0 * kPi);
  };
  // threshold_radius_power (default 1): L_d measures absolute edge-length change, which for one bend angle grows
  // with the limb's thickness, so a threshold relative to the mesh's largest measure (a thick hip's) asks more
  // of a thin joint (an ankle). Each arc's threshold is scaled by (r_A / r_G)^p, r_A the contour radius at the
  // arc's largest measure away from its saddle ends, r_G at the mesh's largest measure (never above 1).
  std::vector<double> arc_scale(n_arcs, 1.0);
  if (params.threshold_radius_power > 0 && gmax_arc >= 0) {
    const double rg = radius_at(gmax_arc, arc_max_at[gmax_arc]);
    for (int ai = 0; ai < n_arcs; ++ai)
      if (rg > 0 && arc_inner_max[ai] > 0) {
        const double ra = radius_at(ai, arc_inner_at[ai]);
        arc_scale[ai] = std::min(1.0, std::pow(ra / rg, params.threshold_radius_power));
      }
  }
  // Floor against round-off: a rigid sequence has |d_t - d_t+1| ~ 1e-16 of an edge.
  double mean_edge = 0;
  for (auto e : mesh.edges()) mean_edge += mesh.calc_edge_length(e);
  mean_edge /= std::max<std::size_t>(1, mesh.n_edges());
  const double floor = 1e-20 * mean_edge * mean_edge;
  // Threshold of arc ai: min_relative of the mesh's largest g_hat; with arc_relative > 0, an arc whose own
  // largest g_hat is small (a finger: little absolute deformation) is judged on its own scale, down to
  // floor_relative of the mesh's largest. `scaled` (threshold_radius_power): times arc_scale[ai].
  auto arc_threshold = [&](int ai, bool scaled) {
    double t = params.min_relative * gmax * (scaled ? arc_scale[ai] : 1.0);
    if (params.arc_relative > 0)
      t = std::max(params.floor_relative * gmax, std::min(t, params.arc_relative * arc_max[ai]));
    return std::max(t, floor);
  };

  // Flat first-frame data for the weighted node positions: CSR adjacency, positions, vertex areas.
  const std::vector<Vec3>& p0 = anim.frames.front();
  std::vector<int> adj_off, adj;
  std::vector<double> varea;
  if (params.weighted_position || params.joint_fit) {
    adj_off.assign(nv + 1, 0);
    for (auto e : mesh.edges()) ++adj_off[e.v0().idx() + 1], ++adj_off[e.v1().idx() + 1];
    for (std::size_t v = 0; v < nv; ++v) adj_off[v + 1] += adj_off[v];
    adj.resize(adj_off[nv]);
    std::vector<int> fill(adj_off.begin(), adj_off.end() - 1);
    for (auto e : mesh.edges()) {
      const int x = e.v0().idx(), y = e.v1().idx();
      adj[fill[x]++] = y;
      adj[fill[y]++] = x;
    }
    varea.assign(nv, 0.0);
    for (auto fh : mesh.faces()) {
      int c[3], k = 0;
      for (auto v : mesh.fv_range(fh)) c[k++] = v.idx();
      const double ar = cross(p0[c[1]] - p0[c[0]], p0[c[2]] - p0[c[0]]).norm() / 6.0;
      for (int i : c) varea[i] += ar;
    }
  }
  const bool need_band = params.weighted_position || params.joint_fit;
  std::vector<int> seen(need_band ? nv : 0, -1);
  std::vector<int> queue, side[2];
  int stamp = 0;
  const std::size_t n_frames = anim.frames.size();
  // Rigid motion (frame 0 -> frame t) of the vertex set `vs`, least squares (Kabsch).
  auto rigid_fit = [&](const std::vector<int>& vs, std::size_t t, Eigen::Matrix3d& rot, Eigen::Vector3d& tr) {
    const std::vector<Vec3>& pt = anim.frames[t];
    Eigen::Vector3d c0 = Eigen::Vector3d::Zero(), ct = Eigen::Vector3d::Zero();
    for (int u : vs) c0 += Eigen::Vector3d(p0[u][0], p0[u][1], p0[u][2]), ct += Eigen::Vector3d(pt[u][0], pt[u][1], pt[u][2]);
    c0 /= static_cast<double>(vs.size());
    ct /= static_cast<double>(vs.size());
    Eigen::Matrix3d h = Eigen::Matrix3d::Zero();
    for (int u : vs)
      h += (Eigen::Vector3d(p0[u][0], p0[u][1], p0[u][2]) - c0) * (Eigen::Vector3d(pt[u][0], pt[u][1], pt[u][2]) - ct).transpose();
    Eigen::JacobiSVD<Eigen::Matrix3d> svd(h, Eigen::ComputeFullU | Eigen::ComputeFullV);
    Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
    d(2, 2) = (svd.matrixV() * svd.matrixU().transpose()).determinant() < 0 ? -1.0 : 1.0;
    rot = svd.matrixV() * d * svd.matrixU().transpose();
    tr = ct - rot * c0;
  };
  // Position of the elastic node of v's contour, f_I band [flo, fhi] (the elastic band), grown over the
  // surface from the contour through vertices within `radius` of the contour barycenter:
  // - weighted_position: the L_d * area centroid of the band (the barycenter when that mass is 0);
  // - joint_fit: the point that both sides of the band (f_I within `band` below flo / above fhi) carry
  //   along in every frame, i.e. argmin_p sum_t |(R_t^A - R_t^B) p + t_t^A - t_t^B|^2 + lambda |p - prior|^2
  //   with the rigid fits of each side and the centroid above as prior (a hinge's axis is not determined:
  //   the point of the axis nearest the prior).
  // Sides flagged in `own` (bit 0: below, bit 1: above) only take vertices of arc `ai` (so that a
  // side does not run from one limb across the body into its neighbour).
  // `misfit` (when fitted): the mean squared distance, over the frames, between the two sides' images
  // of the point, per unit of the rotation difference (trace of the normal matrix).
  double misfit = INFINITY;
  // `rigid_fraction`: the fraction of each side (lowest L_d first) the rigid fits take; `trim`: the fraction
  // of each side its own first rigid fit carries best (smallest residual over the frames) that the final
  // fits take (1 = all).
  // `blend` (end_blend_fit, arc-end nodes): across the fitted rotation axis, the point is the instantaneous rotation
  // centre of the arc's band vertices in the frame of the body side (below).
  // end_axis_step: the prior of the next place_node call for an arc-end node (set and cleared around it).
  bool axis_prior_on = false;
  bool split_sides_on = false;
  // body_motion: set by place_node when it fits a node with one side on the arc only (INFINITY otherwise).
  double body_motion = INFINITY;
  // point_radius (> 0): the fitted point of the next place_node call must lie within it of the contour's barycenter
  // instead of within the neighbourhood radius (set and cleared around the call).
  double point_radius = 0;
  Vec3 axis_prior(0, 0, 0);
  auto place_node = [&](int v, double flo, double fhi, double radius, int ai, int own, double rigid_fraction,
                        double trim, bool& fitted, bool blend = false) -> Vec3 {
    fitted = false;
    misfit = INFINITY;
    body_motion = INFINITY;
    const Vec3 c0 = graph.contour_barycenter[v];
    const reebgraph::Contour c = reebgraph::extract_contour(mesh, f, VertexHandle(v));
    ++stamp;
    queue.clear();
    side[0].clear();
    side[1].clear();
    for (int u : c.vertices)
      if (seen[u] != stamp) seen[u] = stamp, queue.push_back(u);
    if (queue.empty()) queue.push_back(v), seen[v] = stamp;
    // Side width: `band`, and at least two edge spans of f_I at the contour (coarse meshes: a side
    // must hold a ring of vertices).
    double span = 0;
    for (int u : queue)
      for (int k = adj_off[u]; k < adj_off[u + 1]; ++k) span = std::max(span, std::abs(fi[adj[k]] - fi[u]));
    const double side_w = std::max(params.band, 2.0 * span);
    const double glo = params.joint_fit ? flo - side_w : flo, ghi = params.joint_fit ? fhi + side_w : fhi;
    Vec3 acc(0, 0, 0);
    double mass = 0;
    for (std::size_t q = 0; q < queue.size(); ++q) {
      const int u = queue[q];
      if (fi[u] < flo) side[0].push_back(u);
      else if (fi[u] > fhi) side[1].push_back(u);
      else {
        const double w = res.deviation[u] * varea[u];
        acc += p0[u] * w;
        mass += w;
      }
      for (int k = adj_off[u]; k < adj_off[u + 1]; ++k) {
        const int x = adj[k];
        if (seen[x] == stamp || fi[x] < glo || fi[x] > ghi || (p0[x] - c0).norm() > radius) continue;
        if (((own & 1) && fi[x] < flo) || ((own & 2) && fi[x] > fhi))
          if (graph.vertex_arc[x] != ai) continue;
        seen[x] = stamp;
        queue.push_back(x);
      }
    }
    // Prior (and the point chosen along a hinge's axis): the L_d centroid, or for an arc-end node with
    // end_barycenter_prior the limb contour's barycenter (the L_d centroid of a limb-body band leans to the
    // flank; a hip swinging about a lateral axis keeps that offset).
    const bool bary_prior = params.end_barycenter_prior && own != 3;
    const Vec3 centroid = params.weighted_position && mass > 0 ? Vec3(acc / mass) : c0;  // also the fallback
    const Vec3 prior = bary_prior ? (axis_prior_on ? axis_prior : c0) : centroid;
    if (!params.joint_fit || side[0].size() < 4 || side[1].size() < 4) return centroid;
    // side_split: the limb side keeps only the vertices that one rigid motion other than the body side's carries
    // (thesis 8.3: elastic boundaries separate nearly rigid portions; a limb arc's first contours still run over
    // the body next to the saddle, whose vertices move with the body).
    if (split_sides_on && (own == 1 || own == 2)) {
      const int limb = own == 2 ? 1 : 0, body = 1 - limb;
      std::vector<int> bs = side[body];
      const std::size_t keep = std::max<std::size_t>(
          4, static_cast<std::size_t>(std::ceil(rigid_fraction * static_cast<double>(bs.size()))));
      if (keep < bs.size()) {
        std::nth_element(bs.begin(), bs.begin() + static_cast<std::ptrdiff_t>(keep), bs.end(), [&](int x, int y) {
          return res.deviation[x] < res.deviation[y] || (res.deviation[x] == res.deviation[y] && x < y);
        });
        bs.resize(keep);
      }
      const std::vector<int>& ls = side[limb];
      auto residuals = [&](const std::vector<int>& fitset, std::vector<double>& r2) {
        r2.assign(ls.size(), 0.0);
        Eigen::Matrix3d rr;
        Eigen::Vector3d tt;
        for (std::size_t t = 1; t < n_frames; ++t) {
          rigid_fit(fitset, t, rr, tt);
          const std::vector<Vec3>& pt = anim.frames[t];
          for (std::size_t i = 0; i < ls.size(); ++i) {
            const int u = ls[i];
            r2[i] += (rr * Eigen::Vector3d(p0[u][0], p0[u][1], p0[u][2]) + tt - Eigen::Vector3d(pt[u][0], pt[u][1], pt[u][2]))
                         .squaredNorm();
          }
        }
      };
      std::vector<double> rb2, rm2;
      residuals(bs, rb2);
      std::vector<double> sorted = rb2;
      std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2), sorted.end());
      const double med = sorted[sorted.size() / 2];
      std::vector<int> cl;
      for (std::size_t i = 0; i < ls.size(); ++i)
        if (rb2[i] > med) cl.push_back(ls[i]);
      for (int it = 0; it < 4 && cl.size() >= 4; ++it) {
        residuals(cl, rm2);
        std::vector<int> nc;
        for (std::size_t i = 0; i < ls.size(); ++i)
          if (rm2[i] < rb2[i]) nc.push_back(ls[i]);
        if (nc == cl) break;
        cl.swap(nc);
      }
      if (cl.size() >= 4) side[limb].swap(cl);
    }
    // The rigid fits take the most rigid part of each side: the fraction rigid_fraction of its
    // vertices with the lowest L_d (LBS blend zones reach into the sides).
    if (rigid_fraction < 1)
      for (auto& sd : side) {
        const std::size_t keep = std::max<std::size_t>(
            4, static_cast<std::size_t>(std::ceil(rigid_fraction * static_cast<double>(sd.size()))));
        if (keep >= sd.size()) continue;
        std::nth_element(sd.begin(), sd.begin() + static_cast<std::ptrdiff_t>(keep), sd.end(), [&](int x, int y) {
          return res.deviation[x] < res.deviation[y] || (res.deviation[x] == res.deviation[y] && x < y);
        });
        sd.resize(keep);
      }
    Eigen::Matrix3d ra, rb;
    Eigen::Vector3d ta, tb;
    // Trimmed sides (end_trim_fraction): a first Kabsch fit of the whole side per frame, then the side keeps
    // the vertices that fit carries best (a blended vertex follows a mix of two motions).
    if (trim < 1)
      for (auto& sd : side) {
        const std::size_t keep =
            std::max<std::size_t>(4, static_cast<std::size_t>(std::ceil(trim * static_cast<double>(sd.size()))));
        if (keep >= sd.size()) continue;
        std::vector<double> r2(sd.size(), 0.0);
        for (std::size_t t = 1; t < n_frames; ++t) {
          rigid_fit(sd, t, ra, ta);
          const std::vector<Vec3>& pt = anim.frames[t];
          for (std::size_t i = 0; i < sd.size(); ++i) {
            const int u = sd[i];
            const Eigen::Vector3d q = ra * Eigen::Vector3d(p0[u][0], p0[u][1], p0[u][2]) + ta;
            r2[i] += (q - Eigen::Vector3d(pt[u][0], pt[u][1], pt[u][2])).squaredNorm();
          }
        }
        std::vector<std::size_t> order(sd.size());
        std::iota(order.begin(), order.end(), 0);
        std::nth_element(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(keep), order.end(),
                         [&](std::size_t x, std::size_t y) { return r2[x] < r2[y] || (r2[x] == r2[y] && x < y); });
        std::vector<int> kept;
        kept.reserve(keep);
        for (std::size_t i = 0; i < keep; ++i) kept.push_back(sd[order[i]]);
        sd.swap(kept);
      }
    Eigen::Matrix3d ata = Eigen::Matrix3d::Zero();
    Eigen::Vector3d atb = Eigen::Vector3d::Zero();
    double btb = 0;
    for (std::size_t t = 1; t < n_frames; ++t) {
      rigid_fit(side[0], t, ra, ta);
      rigid_fit(side[1], t, rb, tb);
      const Eigen::Matrix3d m3 = ra - rb;
      ata += m3.transpose() * m3;
      atb += m3.transpose() * (tb - ta);
      btb += (tb - ta).squaredNorm();
    }
    // body_motion: for a node with one side on the arc only (arc-end and saddle-side fits), the mean squared
    // displacement over the frames of the other side (the body's) as the fits took it.
    if (own == 1 || own == 2) {
      const std::vector<int>& bsd = side[own == 2 ? 0 : 1];
      body_motion = 0;
      for (std::size_t t = 1; t < n_frames; ++t)
        for (int u : bsd) body_motion += (anim.frames[t][u] - p0[u]).sqrnorm();
      body_motion /= static_cast<double>(bsd.size() * (n_frames - 1));
    }
    const double lambda = 1e-3 * std::max(ata.trace(), 1e-300);
    const Eigen::Vector3d pr(prior[0], prior[1], prior[2]);
    const Eigen::Vector3d x = (ata + lambda * Eigen::Matrix3d::Identity()).ldlt().solve(atb + lambda * pr);
    // Two sides that move as one rigid body (no relative rotation beyond round-off: sum over the frames of
    // |R_a - R_b|^2 = 4 (1 - cos theta) per frame) have no joint between them; the misfit per unit of rotation
    // would be 0 / 0.
    if (ata.trace() < 1e-10 * static_cast<double>(n_frames - 1)) return centroid;
    if (!x.allFinite() || (Vec3(x[0], x[1], x[2]) - c0).norm() > (point_radius > 0 ? point_radius : radius)) return centroid;
    fitted = true;
    // |A x - b|^2 summed over the frames = x^T ata x - 2 x^T atb + b^T b.
    misfit = std::max(0.0, x.dot(ata * x) - 2.0 * x.dot(atb) + btb) / std::max(ata.trace(), 1e-300);
    if (blend && own != 3) {
      // Blend-aware placement (end_blend_fit): a blended vertex follows a mix of the body's and the limb's motions,
      // so a limb side holding the blend zone turns about a point displaced into the limb. In the frame of the body
      // side (the side open past the saddle), the displacement of every band vertex of the limb's arc is a scaled
      // chord of the relative rotation whatever its weight: (displacement) . (midpoint - c) = 0, least squares over
      // vertices and frames. Along the rotation axis (the direction the two-side fit leaves open, the least
      // eigenvector of its normal matrix) the point of that fit is kept.
      const int ref = (own & 1) == 0 ? 0 : 1;
      Eigen::Matrix3d mm = Eigen::Matrix3d::Zero();
      Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
      for (std::size_t t = 1; t < n_frames; ++t) {
        rigid_fit(side[ref], t, ra, ta);
        const std::vector<Vec3>& pt = anim.frames[t];
        for (int u : queue) {
          if ((ref == 0 ? fi[u] < flo : fi[u] > fhi) || graph.vertex_arc[u] != ai) continue;
          const Eigen::Vector3d pu(p0[u][0], p0[u][1], p0[u][2]);
          const Eigen::Vector3d d = ra.transpose() * (Eigen::Vector3d(pt[u][0], pt[u][1], pt[u][2]) - ta) - pu;
          mm += d * d.transpose();
          rhs += d * d.dot(pu + 0.5 * d);
        }
      }
      const double lb = 1e-3 * std::max(mm.trace(), 1e-300);
      const Eigen::Vector3d xb = (mm + lb * Eigen::Matrix3d::Identity()).ldlt().solve(rhs + lb * x);
      const Eigen::Vector3d axis = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(ata).eigenvectors().col(0);
      const Eigen::Vector3d xc = xb - axis * axis.dot(xb - x);
      if (xc.allFinite() && (Vec3(xc[0], xc[1], xc[2]) - c0).norm() <= radius) return Vec3(xc[0], xc[1], xc[2]);
    }
    return Vec3(x[0], x[1], x[2]);
  };
  auto is_saddle = [&](int node) {
    return gnodes[node].type == reebgraph::NodeType::split_saddle || gnodes[node].type == reebgraph::NodeType::merge_saddle;
  };
  // Re-centred fits of an interior node fitted at `pos` on arc `ai` (refit_iterations): the band of half-width `half`
  // moved to the fitted point's level (the arc's vertex nearest to it), fitted again; the new point replaces `pos`
  // when it fits (and, with refit_keep_better, when its misfit is below `best_misfit`, which is updated).
  auto recentre = [&](const reebgraph::Arc& a, int ai, Vec3& pos, double& best_misfit, double half, double r) {
    double level = NAN;
    for (int it = 0; it < params.refit_iterations; ++it) {
      int near = -1;
      double bd = INFINITY;
      for (int u : a.vertices) {
        const double d = (p0[u] - pos).sqrnorm();
        if (d < bd) bd = d, near = u;
      }
      if (near < 0 || fi[near] == level) break;
      level = fi[near];
      const double rn = graph.contour_perimeter[near] / (2.0 * kPi);
      bool refitted = false;
      const Vec3 q = place_node(near, level - half, level + half, 3.0 * std::max(r, rn), ai, 3,
                                params.fit_rigid_fraction, 1.0, refitted);
      if (!refitted) break;
      if (params.refit_keep_better && !(misfit < best_misfit)) break;
      best_misfit = misfit;
      pos = q;
    }
  };

  // Elastic maxima: interior maxima of g_hat above thr are the negative minima of thr - g_hat;
  // with end_drop > 0, also maxima at a saddle end of the arc.
  struct Candidate {
    int idx;          // arc vertex index of the elastic contour
    std::size_t k;    // grid index of the measure
    double flo, fhi;  // f_I band of the weighted position
    bool end;
    int crit;         // end: the saddle's critical node
    bool split = false;  // merge_above_threshold: merge_ratio alone would have joined it to the previous band
    bool root = false;   // end_reach: the limb root's arc-end node, added next to the maximum's own node
    bool weak = false;   // a band whose maximum only the scaled threshold admits, or an end only end_drop_deepest
    bool level = false;  // end_limb_level: a limb's saddle end admitted by its level alone (dropped when it fits an interior node)
  };
  std::vector<std::vector<int>> cuts(n_arcs);  // arc vertex indices of the elastic contours, increasing
  std::vector<Candidate> cand;
  std::vector<std::pair<int, int>> end_nodes;  // (critical node, elastic node) of the arc-end elastic nodes
  for (int ai = 0; ai < n_arcs; ++ai) {
    report_progress(params.progress, "elastic contours", 0.5 + 0.5 * ai / std::max(1, n_arcs));
    const auto& a = arcs[ai];
    ElasticSignal& sig = res.signals[ai];
    const std::size_t m = a.vertices.size();
    if (gmax <= floor || static_cast<int>(m) < params.min_arc_vertices || sig.g_hat.values.size() < 3) continue;
    const std::vector<double>& gh = sig.g_hat.values;
    const double thr = arc_threshold(ai, false);
    // threshold_radius_power: the scale-free threshold admits maxima only; bands, merges and saddle ends keep thr.
    const double thr_peak = arc_threshold(ai, true);
    skeleton::UniformSignal inv = sig.g_hat;
    for (double& x : inv.values) x = std::isfinite(x) ? thr_peak - x : 0.0;
    // Consecutive maxima with no deep dip between them bound one elastic band: merged at their midpoint.
    std::vector<std::size_t> peaks = skeleton::negative_minima(inv, params.delta);
    // Limb roots (end_reach): on a limb's arc (a saddle at one end, an extremity at the other), the maximum
    // nearest the saddle end, within end_reach of it, with g_hat rising all the way from the end to it (one
    // bump cut by the saddle), is the limb-body joint's: an arc-end elastic contour, not an interior one.
    std::size_t root_peak[2] = {SIZE_MAX, SIZE_MAX};
    if (params.end_reach > 0 && !peaks.empty() && sig.g_hat.step > 0) {
      const std::size_t n = gh.size();
      for (int end = 0; end < 2 && !peaks.empty(); ++end) {
        const int node = end == 0 ? a.from : a.to, other = end == 0 ? a.to : a.from;
        if (!is_saddle(node) || is_saddle(other)) continue;
        const std::size_t k = end == 0 ? peaks.front() : peaks.back(), ke = end == 0 ? 0 : n - 1;
        if (std::abs(sig.g_hat.position(k) - sig.g_hat.position(ke)) > params.end_reach) continue;
        if (!std::isfinite(gh[ke]) || gh[ke] < thr) continue;
        bool rising = true;
        for (std::size_t i = std::min(k, ke); i < std::max(k, ke) && rising; ++i)
          rising = end == 0 ? !(gh[i] > gh[i + 1]) : !(gh[i] < gh[i + 1]);
        if (!rising) continue;
        // The maximum stays an elastic contour of its own (an interior maximum of the measure, thesis 8.3): a
        // joint up the limb (an elbow when the arm's saddle lies low) keeps its node; the limb root's node is
        // added at the saddle end, and dropped below when it fits the maximum's point (one joint).
        root_peak[end] = k;
      }
    }
    std::vector<std::pair<std::size_t, std::size_t>> groups;  // first and last peak of each band
    std::vector<char> split;  // per band: separated from the previous one by merge_above_threshold alone
    for (std::size_t k : peaks) {
      bool by_threshold = false;
      if (!groups.empty() && params.merge_ratio > 0) {
        const std::size_t g0 = groups.back().second;
        double dip = INFINITY;
        for (std::size_t i = g0; i <= k; ++i) dip = std::min(dip, gh[i]);
        const bool close = params.merge_span <= 0 ||
                           sig.g_hat.position(k) - sig.g_hat.position(groups.back().first) <= params.merge_span;
        // merge_above_threshold: one band is one run of elastic contours; a dip below the arc's threshold
        // separates two elastic regions, however small the smaller maximum.
        const bool connected = !params.merge_above_threshold || dip >= thr;
        const bool shallow = close && dip >= params.merge_ratio * std::min(gh[g0], gh[k]);
        if (shallow && connected) {
          groups.back().second = k;
          continue;
        }
        by_threshold = shallow;
      }
      groups.push_back({k, k});
      split.push_back(by_threshold);
    }
    cand.clear();
    auto index_at = [&](double x) {
      auto idx = static_cast<std::size_t>(std::lower_bound(mono[ai].begin(), mono[ai].end(), x) - mono[ai].begin());
      return static_cast<int>(std::min(idx, m - 1));
    };
    std::vector<char> lobe(groups.size(), 0);  // bands with no unfiltered deformation under them (filter lobes)
    for (std::size_t g = 0; g < groups.size(); ++g) {
      const auto [k0, k1] = groups[g];
      const double x0 = sig.g_hat.position(k0), x1 = sig.g_hat.position(k1);
      std::size_t k = k0;
      for (std::size_t i = k0; i <= k1; ++i)
        if (gh[i] > gh[k]) k = i;
      cand.push_back({index_at(0.5 * (x0 + x1)), k, x0 - params.band, x1 + params.band, false, -1, split[g] != 0});
      cand.back().weak = gh[k] < thr;
      // A weak band must also be elastic before filtering: the unfiltered measure between its first and last
      // maximum is not rigid (at least floor_relative of the largest measure somewhere). The low-pass filter
      // rings next to a strong band (a knee's ~20 % of the largest measure gives lobes of +-1-2 % on the rigid
      // shin beyond it, where the unfiltered measure is 0), and a positive lobe is a maximum above a lowered
      // threshold with no deformation under it.
      // unfiltered_support: every band (thirteenth session), not only the weak ones.
      if ((cand.back().weak || params.unfiltered_support) && sig.g.values.size() == gh.size()) {
        double raw = 0;
        for (std::size_t i = k0; i <= k1; ++i)
          if (std::isfinite(sig.g.values[i])) raw = std::max(raw, sig.g.values[i]);
        if (raw < params.floor_relative * gmax) cand.pop_back(), lobe[g] = 1;
      }
    }
    for (int end = 0; end < 2; ++end)
      if (root_peak[end] != SIZE_MAX) {
        const int node = end == 0 ? a.from : a.to;
        const double fe = fi[gnodes[node].vertex];
        cand.push_back({end == 0 ? 1 : static_cast<int>(m) - 1, root_peak[end], fe - params.band, fe + params.band, true,
                        node_of[node], false, true});
      }
    // Saddle ends: the end sample is the largest within delta, above thr, and falls by end_drop within delta.
    // end_drop_deepest: the fall is measured at the deepest sample within delta (the end the largest up to it), not
    // at delta itself, where the next joint's band may have risen again (a quadruped's hind hip whose band ends
    // 0.06 f_I below the saddle, the knee's blend rising from there); such an end also needs a fitted node.
    if (params.end_drop > 0 && sig.g_hat.step > 0) {
      const std::size_t n = gh.size();
      const std::size_t w = std::min(n - 1, static_cast<std::size_t>(std::lround(params.delta / sig.g_hat.step)));
      for (int end = 0; end < 2; ++end) {
        const int node = end == 0 ? a.from : a.to;
        if (root_peak[end] != SIZE_MAX) continue;
        if (!is_saddle(node) || w < 1) continue;
        const std::size_t ke = end == 0 ? 0 : n - 1;
        std::size_t kf = end == 0 ? w : n - 1 - w;
        const bool at_delta = gh[kf] <= params.end_drop * gh[ke];
        if (params.end_drop_deepest)
          for (std::size_t i = std::min(ke, kf), i1 = std::max(ke, kf); i <= i1; ++i)
            if (std::isfinite(gh[i]) && gh[i] < gh[kf]) kf = i;
        if (!std::isfinite(gh[ke]) || gh[ke] < thr) continue;
        bool shape = gh[kf] <= params.end_drop * gh[ke];
        if (shape) {
          bool top = true, near_peak = false;
          for (std::size_t i = std::min(ke, kf); i <= std::max(ke, kf); ++i) top = top && !(gh[i] > gh[ke]);
          for (std::size_t g = 0; g < groups.size(); ++g)
            near_peak = near_peak || (!lobe[g] &&
                                      std::abs(sig.g_hat.position(end == 0 ? groups[g].first : groups[g].second) -
                                               sig.g_hat.position(ke)) < params.delta);
          shape = top && !near_peak;
        }
        // end_limb_level (thirteenth session, second round): the saddle end of a limb's arc whose measure reaches the
        // threshold but fails the shape tests above (the next joint's blend rising from the end: a shoulder whose
        // elbow's peak lies 0.074 f_I up the arm) is an elastic contour too; it needs a fitted node, unfiltered
        // support within `band` of the end (unfiltered_support), and is dropped when it fits an interior node's point.
        bool level = false;
        if (!shape && params.end_limb_level && !is_saddle(end == 0 ? a.to : a.from)) {
          level = !params.unfiltered_support;
          if (!level && sig.g.values.size() == n) {
            const std::size_t wb = std::min(n - 1, static_cast<std::size_t>(std::lround(params.band / sig.g_hat.step)));
            for (std::size_t i = 0; i <= wb && !level; ++i) {
              const double x = sig.g.values[end == 0 ? i : n - 1 - i];
              level = std::isfinite(x) && x >= params.floor_relative * gmax;
            }
          }
        }
        if (!shape && !level) continue;
        const double fe = fi[gnodes[node].vertex];
        cand.push_back({end == 0 ? 1 : static_cast<int>(m) - 1, ke, fe - params.band, fe + params.band, true, node_of[node]});
        // Admitted by end_drop_deepest or end_limb_level alone: needs a fitted node, as a weak band.
        cand.back().weak = !shape || !at_delta;
        cand.back().level = !shape;
      }
    }
    std::sort(cand.begin(), cand.end(), [](const Candidate& x, const Candidate& y) { return x.idx < y.idx; });
    // Positions, then consecutive nodes of the arc that fit the same point (within the smaller contour
    // radius: the two deformation peaks of one blend zone) become one node, cut midway between them.
    struct Placed {
      Candidate c;
      Vec3 position;
      double r;
      bool fitted;
      double misfit = INFINITY;
    };
    std::vector<Placed> placed;
    for (const Candidate& c : cand) {
      if (c.idx <= 0 || (!placed.empty() && c.idx <= placed.back().c.idx)) continue;
      const int v = a.vertices[c.idx];
      const double r = graph.contour_perimeter[v] / (2.0 * kPi);
      Vec3 pos = graph.contour_barycenter[v];
      bool fitted = false;
      int own = !c.end ? 3 : (c.idx == 1 ? 2 : 1);
      // An interior node whose side reaches past a saddle end of the arc (a thumb's CMC, inside the
      // palm): that side may take the vertices beyond the saddle (the palm), within the radius.
      if (!c.end && params.open_saddle_sides) {
        if (is_saddle(a.from) && c.flo - 2.0 * params.band < fi[gnodes[a.from].vertex]) own &= ~1;
        if (is_saddle(a.to) && c.fhi + 2.0 * params.band > fi[gnodes[a.to].vertex]) own &= ~2;
      }
      // end_axis_step: at a saddle shared by two or more limb arcs, the prior on the limb's axis.
      axis_prior_on = false;
      if (c.end && params.end_axis_step > 0 && need_band) {
        const int sn = c.idx == 1 ? a.from : a.to;
        int limbs = 0;
        for (const auto& aa : arcs)
          if ((aa.from == sn && !is_saddle(aa.to)) || (aa.to == sn && !is_saddle(aa.from))) ++limbs;
        if (limbs >= 2) {
          Vec3 q[3], mean(0, 0, 0);
          for (int k = 0; k < 3; ++k) {
            const double fk = c.idx == 1 ? c.fhi + (k + 1) * params.end_axis_step : c.flo - (k + 1) * params.end_axis_step;
            q[k] = graph.contour_barycenter[a.vertices[index_at(fk)]];
            mean += q[k] / 3.0;
          }
          Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
          for (const Vec3& x : q) {
            const Eigen::Vector3d d(x[0] - mean[0], x[1] - mean[1], x[2] - mean[2]);
            cov += d * d.transpose();
          }
          const Eigen::Vector3d dir = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(cov).eigenvectors().col(2);
          const Vec3 cb = graph.contour_barycenter[v];
          const Eigen::Vector3d m3(mean[0], mean[1], mean[2]);
          const Eigen::Vector3d pr = m3 + dir * dir.dot(Eigen::Vector3d(cb[0], cb[1], cb[2]) - m3);
          if (pr.allFinite() && cov.trace() > 0) axis_prior = Vec3(pr[0], pr[1], pr[2]), axis_prior_on = true;
        }
      }
      if (need_band)
        pos = place_node(v, c.flo, c.fhi, 3.0 * r, ai, own, params.fit_rigid_fraction,
                         c.end ? params.end_trim_fraction : 1.0, fitted, c.end && params.end_blend_fit);
      const double first_body_motion = fitted ? body_motion : INFINITY;
      axis_prior_on = false;
      // Re-centred fits: the band moved to the fitted point's level (the arc's vertex nearest to it).
      double best_misfit = misfit;
      if (fitted && !c.end) recentre(a, ai, pos, best_misfit, 0.5 * (c.fhi - c.flo), r);
      // end_saddle_side_fit (thirteenth session): an arc-end node of a saddle-end band (a hip inside the pelvis) is
      // fitted again with the band from the saddle's level to where the measure falls below the arc's threshold, plus
      // `band`: the first fit's limb side (within two band widths of the saddle) lies in the blend zone, which
      // reaches on up the limb; this fit's limb side lies past the elastic region, on the rigid limb, and its body
      // side next to the saddle. Kept when it fits, its misfit is lower (as saddle_side_fit 2) and its body side
      // moves less than the first fit's: the body next to a limb's saddle can lie in another limb's blend (the
      // belly between a quadruped's hind legs moves with the other hind leg), and a body side that follows some
      // limb's motion moves more than one that does not.
      if (params.end_saddle_side_fit && params.saddle_side_fit > 0 && params.joint_fit && need_band && c.end &&
          !c.root && (params.saddle_side_fit == 2 || !fitted)) {
        const int end = c.idx == 1 ? 0 : 1;
        const double fs = fi[gnodes[end == 0 ? a.from : a.to].vertex];
        const std::size_t n = gh.size();
        std::size_t kb = SIZE_MAX;  // first sample from the saddle end below the threshold
        for (std::size_t i = 0; i < n && kb == SIZE_MAX; ++i) {
          const std::size_t k = end == 0 ? i : n - 1 - i;
          if (!(gh[k] >= thr)) kb = k;
        }
        const double xb = kb == SIZE_MAX ? NAN : sig.g_hat.position(kb);
        if (std::abs(xb - fs) <= params.saddle_side_reach) {
          const double lo = end == 0 ? fs : xb - params.band, hi = end == 0 ? xb + params.band : fs;
          // Neighbourhood: 3 contour radii plus the way from the end contour to the band's far edge; the fitted point
          // stays within the first fit's 3 radii (the hinge axis of a gallop's hind legs, which swing together, is
          // left to the prior and the point ran 0.4 along it, outside the horse).
          const Vec3 far = graph.contour_barycenter[a.vertices[index_at(end == 0 ? hi : lo)]];
          const double reach = 3.0 * r + (far - graph.contour_barycenter[v]).norm();
          bool sfit = false;
          for (int var = 0; var < (params.saddle_side_split ? 2 : 1); ++var) {
            split_sides_on = var == 1;
            point_radius = 3.0 * r;
            const Vec3 q = place_node(v, lo, hi, reach, ai, own, params.saddle_side_rigid_fraction, 1.0, sfit);
            point_radius = 0;
            split_sides_on = false;
            if (!sfit || (fitted && (!(misfit < best_misfit) || !(body_motion < first_body_motion)))) continue;
            pos = q, fitted = true, best_misfit = misfit;
          }
        }
      }
      // Saddle-side fit (eighth session): an interior node whose band lies within saddle_side_reach of a
      // saddle end of its arc, where a limb leaves the body (a finger's MCP inside the palm). The blend zone
      // runs from the saddle to the L_d peak, so both sides of the peak's band lie in it and the first fit
      // falls back or lands off. Fitted again with the band from the saddle's level to the peak's far
      // edge: one side beyond the saddle (the body, other arcs allowed), the other past the peak on the
      // arc, each side's most rigid fraction saddle_side_rigid_fraction (the body next to the saddle is
      // still in the blend).
      if (params.saddle_side_fit > 0 && params.joint_fit && !c.end && (params.saddle_side_fit == 2 || !fitted)) {
        for (int end = 0; end < 2; ++end) {
          const int sn = end == 0 ? a.from : a.to;
          if (!is_saddle(sn)) continue;
          const double fs = fi[gnodes[sn].vertex];
          const double gap = end == 0 ? c.flo - fs : fs - c.fhi;
          if (!(gap > 0) || gap > params.saddle_side_reach) continue;
          // Neighbourhood: 3 contour radii plus the way from the node's contour to the arc's end.
          const int ve = a.vertices[end == 0 ? 1 : m - 1];
          const double reach = 3.0 * r + (graph.contour_barycenter[ve] - graph.contour_barycenter[v]).norm();
          bool sfit = false;
          const double rf = params.saddle_side_rigid_fraction;
          // saddle_side_split: also with the limb side cut down to the vertices one rigid motion other than the
          // body's carries; each variant is kept when its misfit is the lowest so far.
          for (int var = 0; var < (params.saddle_side_split ? 2 : 1); ++var) {
            split_sides_on = var == 1;
            const Vec3 q = end == 0 ? place_node(v, fs, c.fhi, reach, ai, 2, rf, 1.0, sfit)
                                    : place_node(v, c.flo, fs, reach, ai, 1, rf, 1.0, sfit);
            split_sides_on = false;
            if (!sfit || (fitted && !(misfit < best_misfit))) continue;
            pos = q, fitted = true, best_misfit = misfit;
          }
        }
      }
      if (params.joint_fit && !placed.empty() && !c.end && !placed.back().c.end &&
          (placed.back().position - pos).norm() < std::min(r, placed.back().r)) {
        Placed& q = placed.back();
        // merge_prefer_fit: when one of the two fits carries its point far better (misfit below merge_prefer_fit
        // times the other's), the merged joint is that fit's point, not the midpoint.
        const double mp = params.merge_prefer_fit;
        if (mp > 0 && fitted && q.fitted && (best_misfit < mp * q.misfit || q.misfit < mp * best_misfit)) {
          if (best_misfit < q.misfit) q.position = pos, q.misfit = best_misfit;
        } else {
          q.position = 0.5 * (q.position + pos);
          q.misfit = std::max(q.misfit, fitted ? best_misfit : INFINITY);
        }
        if (params.merge_cut_at_point) {
          // The cut through the merged point: the contour of the arc's vertex nearest to it, between
          // the two contours (the joint lies between the two deformation peaks of its blend zone).
          int best = (q.c.idx + c.idx) / 2;
          double bd = INFINITY;
          for (int i = q.c.idx; i <= c.idx; ++i) {
            const double d = (p0[a.vertices[i]] - q.position).sqrnorm();
            if (d < bd) bd = d, best = i;
          }
          q.c.idx = best;
        } else {
          q.c.idx = (q.c.idx + c.idx) / 2;
        }
        if (gh[c.k] > gh[q.c.k]) q.c.k = c.k;
        q.r = graph.contour_perimeter[a.vertices[q.c.idx]] / (2.0 * kPi);
        q.fitted = q.fitted && fitted;
        // merge_above_threshold: two bands whose nodes fit one point are one joint's blend zone (its two
        // deformation peaks, the dip between them below the threshold): fitted once from the union band,
        // whose sides lie beyond both peaks, as a merged band is.
        if (params.merge_above_threshold && c.split && need_band) {
          q.c.fhi = c.fhi;
          int own_u = 3;
          if (params.open_saddle_sides) {
            if (is_saddle(a.from) && q.c.flo - 2.0 * params.band < fi[gnodes[a.from].vertex]) own_u &= ~1;
            if (is_saddle(a.to) && q.c.fhi + 2.0 * params.band > fi[gnodes[a.to].vertex]) own_u &= ~2;
          }
          bool ufit = false;
          const Vec3 u = place_node(a.vertices[q.c.idx], q.c.flo, q.c.fhi, 3.0 * q.r, ai, own_u, params.fit_rigid_fraction,
                                    1.0, ufit);
          if (ufit) {
            Vec3 up = u;
            double um = misfit;
            recentre(a, ai, up, um, 0.5 * (q.c.fhi - q.c.flo), q.r);
            q.position = up, q.fitted = true, q.misfit = um;
          }
        }
        continue;
      }
      // A maximum only the scaled threshold admits (or a saddle end only end_drop_deepest admits) needs a joint: two
      // sides that rotate relative to each other about a point in the neighbourhood (fitted); a thin tip's
      // deformation has none.
      if (c.weak && !fitted) continue;
      placed.push_back({c, pos, r, fitted, fitted ? best_misfit : INFINITY});
    }
    // A limb root's node (or an end_limb_level node) that fits within a contour radius of an interior node of the arc is
    // that node's joint: dropped (the interior node's fit stands).
    for (std::size_t i = 0; i < placed.size(); ++i) {
      if (!placed[i].c.root && !placed[i].c.level) continue;
      for (const Placed& o : placed)
        if (!o.c.end && (o.position - placed[i].position).norm() < std::min(placed[i].r, o.r)) {
          placed.erase(placed.begin() + static_cast<std::ptrdiff_t>(i--));
          break;
        }
    }
    for (const Placed& pl : placed) {
      const Candidate& c = pl.c;
      if (c.idx <= 0 || (!cuts[ai].empty() && c.idx <= cuts[ai].back())) continue;
      Node node;
      node.vertex = a.vertices[c.idx];
      node.contour_barycenter = graph.contour_barycenter[node.vertex];
      node.position = pl.position;
      node.fitted = pl.fitted;
      if (c.end) {
        // One arc-end node per joint: arcs meeting at a saddle whose arc-end nodes fall within the
        // smaller contour radius of each other are one joint (kept: the larger measure).
        bool dup = false;
        for (auto& [cn, en] : end_nodes) {
          if (cn != c.crit) continue;
          Node& o = res.nodes[en];
          const double ro = graph.contour_perimeter[o.vertex] / (2.0 * kPi);
          if ((o.position - node.position).norm() < std::min(pl.r, ro)) {
            bool replace = gh[c.k] > o.measure;
            if (params.end_merge_prefer_limb) {
              // A limb's arc runs from the saddle to an extremity; an arc between two saddles is body.
              auto limb = [&](int arc_id) {
                const auto& aa = arcs[arc_id];
                return !is_saddle(node_of[aa.from] == c.crit ? aa.to : aa.from);
              };
              const bool mine = limb(ai), theirs = limb(o.arc);
              if (mine != theirs) replace = mine;
            }
            if (replace) o.position = node.position, o.measure = gh[c.k], o.fitted = node.fitted;
            dup = true;
            break;
          }
        }
        if (dup) continue;
        end_nodes.push_back({c.crit, static_cast<int>(res.nodes.size())});
      }
      cuts[ai].push_back(c.idx);
      sig.maxima.push_back(c.k);
      node.id = static_cast<int>(res.nodes.size());
      node.type = NodeType::elastic;
      node.arc = ai;
      node.arc_end = c.end;
      node.component = gnodes[a.from].component;
      node.f_initial = fi[node.vertex];
      node.measure = gh[c.k];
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
  reebgraph::ReebCharts charts;
  if (params.exact_charts) charts = reebgraph::compute_reeb_charts(mesh, f, graph);
  // The arc piece of each face: its chart arc (the curve holding it just before its
  // middle vertex is swept) and that vertex's level against the arc's cuts.
  std::vector<int> face_piece(nf, -1);
  for (auto fh : mesh.faces()) {
    const int fid = fh.idx();
    int ai = fid < static_cast<int>(graph.face_chart.size()) ? graph.face_chart[fid] : -1;
    if (!charts.face_offset.empty()) {  // exact charts: the chart of the face's largest piece
      int best = charts.face_offset[fid];
      for (int q = best + 1; q < charts.face_offset[fid + 1]; ++q)
        if (charts.piece_area[q] > charts.piece_area[best]) best = q;
      ai = charts.piece_chart[best];
    }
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
