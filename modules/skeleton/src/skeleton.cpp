#include "reeb/skeleton/skeleton.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

#include "reeb/mesh/attributes.h"
#include "reeb/mesh/big_vector.h"
#include "reeb/mesh/errors.h"
#include "reeb/skeleton/evaluate.h"
#include "reeb/skeleton/cross_section.h"

namespace reeb::skeleton {

const char* joint_type_name(JointType type) {
  switch (type) {
    case JointType::root: return "root";
    case JointType::branch: return "branch";
    case JointType::extremity: return "extremity";
    case JointType::constriction: return "constriction";
  }
  return "?";
}

JointType parse_joint_type(const std::string& name) {
  for (JointType t : {JointType::root, JointType::branch, JointType::extremity, JointType::constriction})
    if (name == joint_type_name(t)) return t;
  throw InvalidInputError("unknown joint type '" + name + "' (expected root, branch, extremity or constriction)");
}

int ControlSkeleton::count(JointType type) const {
  return static_cast<int>(std::count_if(joints.begin(), joints.end(), [&](const Joint& j) { return j.type == type; }));
}

std::vector<int> ControlSkeleton::children(int joint) const {
  std::vector<int> out;
  for (const auto& j : joints)
    if (j.parent == joint) out.push_back(j.id);
  return out;
}

namespace {

int find(std::vector<int>& uf, int x) {
  while (uf[x] != x) x = uf[x] = uf[uf[x]];
  return x;
}

/// A joint-to-joint segment of one arc before orientation: arc vertex indices [lo, hi).
struct Segment {
  int a = -1, b = -1;  // joints at the low-f and high-f ends
  int arc = -1;
  std::size_t lo = 0, hi = 0;
};

/// Beyond the thesis (SkeletonParams::joint_merge_radius, base_merge_radius): whether a joint at the contour of
/// arc vertex `v` duplicates a joint at `other`, i.e. lies within `radii` radii of that contour (its perimeter over
/// 2 pi) of it. A cross-section's radius is the scale of one articulation: two joints closer than that cannot bend
/// the limb independently. Negative `radii`: never.
bool duplicates_joint(const reebgraph::ReebGraph& graph, int v, const Vec3& other, double radii, double distance = -1) {
  const double d = (graph.contour_barycenter[v] - other).norm();
  if (distance >= 0 && d <= distance) return true;
  if (radii < 0) return false;
  return d <= radii * graph.contour_perimeter[v] / (2.0 * M_PI);
}


}  // namespace

ControlSkeleton compute_skeleton(Mesh& mesh, const reebgraph::ReebGraph& graph, const SkeletonParams& params) {
  const std::size_t nv = mesh.n_vertices();
  auto fail = [](const std::string& what) { throw InvalidInputError("compute_skeleton: " + what); };
  if (graph.vertex_arc.size() != nv || graph.vertex_node.size() != nv || graph.contour_barycenter.size() != nv ||
      graph.contour_perimeter.size() != nv || graph.contour_size.size() != nv)
    fail("the Reeb graph was computed for another mesh (" + std::to_string(graph.vertex_arc.size()) +
         " vertices, mesh has " + std::to_string(nv) + ")");
  if (graph.contour_field_sum.empty() || graph.contour_field_sum[0].size() != nv)
    fail("the Reeb graph has no contour field 0 (compute it with the curvature index as field 0)");
  if (!(params.cutoff >= 0) || !(params.delta >= 0) || !(params.end_margin >= 0) || !(params.tip_offset >= 0) ||
      !(params.samples_per_unit > 0) || std::isnan(params.min_depth) || !(params.depth_window >= 0) ||
      std::isnan(params.min_persistence) || std::isnan(params.junction_offset) ||
      std::isnan(params.perimeter_prominence) || std::isnan(params.joint_merge_radius) || std::isnan(params.joint_merge_distance) ||
      std::isnan(params.base_merge_radius) || std::isnan(params.section_prominence) ||
      std::isnan(params.section_taper) || std::isnan(params.section_bend) || std::isnan(params.section_open_end) ||
      !(params.section_bend_reach > 0) || !(params.section_taper_window > 0) || std::isnan(params.root_merge_radius))
    fail("cutoff, delta, end_margin, tip_offset and depth_window must be >= 0, samples_per_unit, section_taper_window "
         "and section_bend_reach > 0, and min_depth, section_bend, section_open_end and the merge radii numbers");
  auto f_prop = require(mesh, attr::morse_f_initial);
  detail::BigVector<double> fi(nv);
  for (auto v : mesh.vertices()) fi[v.idx()] = f_prop[v];

  ControlSkeleton sk;
  const auto& nodes = graph.nodes;
  const auto& arcs = graph.arcs;
  const int n_nodes = static_cast<int>(nodes.size());
  const int n_arcs = static_cast<int>(arcs.size());

  // --- node joints: nodes sharing a vertex (unfolded degenerate saddles) collapse.
  std::vector<int> uf(n_nodes);
  std::iota(uf.begin(), uf.end(), 0);
  for (const auto& a : arcs)
    if (a.vertices.empty() && nodes[a.from].vertex == nodes[a.to].vertex) uf[find(uf, a.from)] = find(uf, a.to);
  {
    detail::BigVector<int> first_at(nv, -1);
    for (const auto& n : nodes) {
      if (n.vertex < 0 || static_cast<std::size_t>(n.vertex) >= nv) fail("a Reeb node has an invalid vertex");
      int& f = first_at[n.vertex];
      if (f < 0) f = n.id;
      else uf[find(uf, n.id)] = find(uf, f);
    }
  }
  // The lowest minimum of each component is its root.
  std::vector<int> comp_root_node(std::max(graph.components, 1), -1);
  for (const auto& n : nodes) {
    if (n.type != reebgraph::NodeType::minimum) continue;
    int c = std::clamp(n.component, 0, static_cast<int>(comp_root_node.size()) - 1);
    int& r = comp_root_node[c];
    if (r < 0 || n.f < nodes[r].f) r = n.id;
  }
  // --- beyond the thesis (root_merge_radius): a root on the body's surface (a cap around the minimum, within that
  // many radii of the saddle its only arc reaches) joins that saddle.
  std::vector<char> collapsed(n_arcs, 0);
  std::vector<int> cap_saddle(n_nodes, -1);  // per root node: the saddle it joined
  if (params.root_merge_radius >= 0) {
    auto points = mesh.points();
    for (int ai = 0; ai < n_arcs; ++ai) {
      const auto& a = arcs[ai];
      const int r = a.from, sd = a.to;
      if (nodes[r].type != reebgraph::NodeType::minimum || a.vertices.empty()) continue;
      const int c = std::clamp(nodes[r].component, 0, static_cast<int>(comp_root_node.size()) - 1);
      if (comp_root_node[c] != r) continue;
      if (nodes[sd].type != reebgraph::NodeType::split_saddle && nodes[sd].type != reebgraph::NodeType::merge_saddle) continue;
      if (find(uf, r) == find(uf, sd)) continue;
      const Vec3 tip(points[nodes[r].vertex][0], points[nodes[r].vertex][1], points[nodes[r].vertex][2]);
      const double d = (tip - graph.contour_barycenter[nodes[sd].vertex]).norm();
      if (d > params.root_merge_radius * graph.contour_perimeter[nodes[sd].vertex] / (2.0 * M_PI)) continue;
      uf[find(uf, sd)] = find(uf, r);
      collapsed[ai] = 1;
      cap_saddle[r] = sd;
    }
  }
  std::vector<int> node_joint(n_nodes, -1);
  std::vector<int> group_joint(n_nodes, -1);
  for (const auto& n : nodes) {
    int g = find(uf, n.id);
    if (group_joint[g] < 0) {
      Joint j;
      j.id = static_cast<int>(sk.joints.size());
      j.vertex = n.vertex;
      j.component = n.component;
      j.f_initial = fi[n.vertex];
      j.position = graph.contour_barycenter[n.vertex];
      j.type = JointType::branch;
      sk.joints.push_back(j);
      group_joint[g] = j.id;
    }
    node_joint[n.id] = group_joint[g];
    Joint& j = sk.joints[group_joint[g]];
    // Precedence when several nodes collapse: root > branch > extremity.
    if (n.type == reebgraph::NodeType::split_saddle || n.type == reebgraph::NodeType::merge_saddle) {
      if (j.type != JointType::root) j.type = JointType::branch;
    } else if (n.type == reebgraph::NodeType::minimum &&
               comp_root_node[std::clamp(n.component, 0, static_cast<int>(comp_root_node.size()) - 1)] == n.id) {
      j.type = JointType::root;
    }
  }
  std::vector<char> cap_root(sk.joints.size(), 0);  // roots that joined their saddle: protrusions may leave them
  for (int r = 0; r < n_nodes; ++r) {
    if (cap_saddle[r] < 0) continue;
    Joint& j = sk.joints[node_joint[r]];
    j.vertex = nodes[cap_saddle[r]].vertex;
    j.f_initial = fi[j.vertex];
    j.position = graph.contour_barycenter[j.vertex];
    cap_root[j.id] = 1;
  }
  // Extrema alone in their group: extremity (maxima, and minima that are not the root).
  {
    std::vector<int> group_size(n_nodes, 0), saddles(n_nodes, 0);
    for (const auto& n : nodes) {
      ++group_size[find(uf, n.id)];
      if (n.type == reebgraph::NodeType::split_saddle || n.type == reebgraph::NodeType::merge_saddle)
        ++saddles[find(uf, n.id)];
    }
    for (const auto& n : nodes) {
      int g = find(uf, n.id);
      Joint& j = sk.joints[group_joint[g]];
      if (j.type == JointType::root) continue;
      if (saddles[g] == 0) j.type = JointType::extremity;
    }
  }

  // --- beyond the thesis: protrusion bases. An arc from a saddle to a maximum spanning limb_base_min_length
  // of f_I gets a branch joint at base_index (its first contour limb_base_offset above the saddle). When every
  // arc leaving a saddle is such a protrusion, the saddle's own joint moves to the base nearest to it instead.
  std::vector<std::size_t> base_index(n_arcs, 0);  // 0: no base joint on the arc
  if (params.limb_base_offset >= 0) {
    std::vector<int> leaving(sk.joints.size(), 0), protrusions(sk.joints.size(), 0);
    for (int ai = 0; ai < n_arcs; ++ai) {
      const auto& a = arcs[ai];
      const int ja = node_joint[a.from], jb = node_joint[a.to];
      if (ja == jb) continue;
      ++leaving[ja];
      const std::size_t m = a.vertices.size();
      if (m < 2 || (sk.joints[ja].type != JointType::branch && !cap_root[ja]) || sk.joints[jb].type != JointType::extremity)
        continue;
      const double f0 = fi[nodes[a.from].vertex];
      double top = f0;
      for (int v : a.vertices) top = std::max(top, fi[v]);
      if (top - f0 < params.limb_base_min_length) continue;
      std::size_t idx = 1;
      while (idx + 1 < m && fi[a.vertices[idx]] - f0 < params.limb_base_offset) ++idx;
      ++protrusions[ja];
      base_index[ai] = idx;
    }
    if (params.limb_base_merge >= 0) {
      // Girth of a protrusion: the median perimeter of its contours; per saddle, the thinnest and widest.
      std::vector<double> girth(n_arcs, 0), thin(sk.joints.size(), INFINITY), wide(sk.joints.size(), 0);
      std::vector<double> per;
      for (int ai = 0; ai < n_arcs; ++ai) {
        if (base_index[ai] == 0) continue;
        per.clear();
        for (int v : arcs[ai].vertices) per.push_back(graph.contour_perimeter[v]);
        std::nth_element(per.begin(), per.begin() + per.size() / 2, per.end());
        girth[ai] = per[per.size() / 2];
        const int ja = node_joint[arcs[ai].from];
        thin[ja] = std::min(thin[ja], girth[ai]), wide[ja] = std::max(wide[ja], girth[ai]);
      }
      std::vector<int> nearest(sk.joints.size(), -1);
      std::vector<double> nearest_d(sk.joints.size(), INFINITY);
      for (int ai = 0; ai < n_arcs; ++ai) {
        if (base_index[ai] == 0) continue;
        const int ja = node_joint[arcs[ai].from];
        if (protrusions[ja] < 2 || protrusions[ja] != leaving[ja] || thin[ja] < params.limb_base_merge * wide[ja]) continue;
        double d = (graph.contour_barycenter[arcs[ai].vertices[base_index[ai]]] - sk.joints[ja].position).norm();
        if (d < nearest_d[ja]) nearest_d[ja] = d, nearest[ja] = ai;
      }
      for (std::size_t j = 0; j < nearest.size(); ++j) {
        if (nearest[j] < 0) continue;
        sk.joints[j].position = graph.contour_barycenter[arcs[nearest[j]].vertices[base_index[nearest[j]]]];
        base_index[nearest[j]] = 0;
      }
    }
  }

  // --- per-arc signals and constrictions.
  const double merge_distance = params.joint_merge_distance >= 0 ? params.joint_merge_distance * bbox_diagonal(mesh) : -1;
  sk.signals.resize(n_arcs);
  LowPassFilter filter;
  SectionScratch section_scratch;  // section_prominence only
  std::vector<Segment> segments;
  std::vector<double> pos, val;
  for (int ai = 0; ai < n_arcs; ++ai) {
    const auto& a = arcs[ai];
    report_progress(params.progress, "skeleton: arcs", static_cast<double>(ai) / std::max(1, n_arcs));
    ArcSignal& sig = sk.signals[ai];
    sig.arc = ai;
    const int ja = node_joint[a.from], jb = node_joint[a.to];
    const std::size_t m = a.vertices.size();
    if (m == 0 && ja == jb) continue;  // zero-length arc of an unfolded saddle
    if (collapsed[ai]) continue;       // a root's cap (root_merge_radius): no bone of its own
    // Monotone positions (f_I is not exactly monotone in the sweep order f).
    std::vector<double> mono(m);
    pos.assign(m, 0.0);
    val.assign(m, 0.0);
    double run = -INFINITY;
    for (std::size_t i = 0; i < m; ++i) {
      int v = a.vertices[i];
      pos[i] = fi[v];
      double per = graph.contour_perimeter[v];
      val[i] = per > 0 ? graph.contour_field_sum[0][v] / (2.0 * per) : NAN;
      run = std::max(run, fi[v]);
      mono[i] = run;
    }
    std::vector<std::size_t> cuts;  // arc vertex indices where a constriction joint starts a new segment
    if (base_index[ai] > 0 &&
        duplicates_joint(graph, a.vertices[base_index[ai]], sk.joints[ja].position, params.base_merge_radius))
      base_index[ai] = 0;  // the saddle's joint is already at the protrusion's base
    if (base_index[ai] > 0) {  // the protrusion's base (see above)
      const std::size_t idx = base_index[ai];
      cuts.push_back(idx);
      Joint j;
      j.id = static_cast<int>(sk.joints.size());
      j.type = JointType::branch;
      j.vertex = a.vertices[idx];
      j.arc = ai;
      j.component = nodes[a.from].component;
      j.f_initial = fi[j.vertex];
      j.position = graph.contour_barycenter[j.vertex];
      sk.joints.push_back(j);
    }
    if (m > 0) {
      double lo = *std::min_element(pos.begin(), pos.end()), hi = *std::max_element(pos.begin(), pos.end());
      sig.g = resample_arc(pos, val, params.samples_per_unit);
      sig.g_hat = filter.apply(sig.g, params.cutoff);
      if (params.min_depth > 0) sig.g_smooth = filter.apply_gaussian(sig.g, params.cutoff);
      if (static_cast<int>(m) >= params.min_arc_vertices && !sig.g_hat.values.empty()) {
        std::vector<std::size_t> minima, bends;  // bends: the minima that are section_bend's (sorted)
        if (params.section_prominence > 0) {
          std::pair<std::size_t, std::size_t> measured;
          std::vector<Vec3> axis;
          sig.section = section_girth(mesh, graph, ai, fi, params.samples_per_unit, params.cutoff, filter, section_scratch,
                                      &measured, params.section_bend > 0 ? &axis : nullptr);
          if (sig.section.values.size() == sig.g_hat.values.size()) {
            minima = girth_minima(sig.section, params.delta, params.section_prominence, params.section_taper,
                                  params.section_taper_window, measured.first, measured.second);
            if (params.section_open_end > 0 && graph.nodes[a.from].type != reebgraph::NodeType::minimum &&
                graph.nodes[a.to].type == reebgraph::NodeType::maximum && measured.first < measured.second &&
                open_end_minimum(sig.section, measured.first, measured.second, params.section_open_end)) {
              bool near = false;
              for (std::size_t k : minima)
                near = near || std::abs(sig.section.position(k) - sig.section.position(measured.first)) < params.delta;
              if (!near) {
                minima.push_back(measured.first);
                std::sort(minima.begin(), minima.end());
              }
            }
            if (params.section_bend > 0 && axis.size() == sig.section.values.size()) {
              const AxisTurning turning =
                  axis_turning(sig.section, axis, measured.first, measured.second, params.section_bend_reach);
              sig.turning = turning.angle;
              bends = bend_maxima(turning, sig.section.step, params.delta,
                                  params.section_bend * (3.14159265358979323846 / 180), minima);
              minima.insert(minima.end(), bends.begin(), bends.end());
              std::sort(minima.begin(), minima.end());
            }
          }
        } else if (params.perimeter_prominence > 0) {
          // Same positions and density as g, hence the same grid: indices are interchangeable.
          std::vector<double> per(m);
          for (std::size_t i = 0; i < m; ++i) per[i] = graph.contour_perimeter[a.vertices[i]];
          sig.perimeter = filter.apply_gaussian(resample_arc(pos, per, params.samples_per_unit), params.cutoff);
          if (sig.perimeter.values.size() == sig.g_hat.values.size())
            minima = shortest_contour_minima(sig.perimeter, params.delta, params.perimeter_prominence);
        } else {
          minima = constriction_minima(sig.g_hat, sig.g_smooth, params.delta, params.min_depth, params.depth_window,
                                       params.min_persistence);
        }
        const double f_lo = std::min(fi[nodes[a.from].vertex], lo), f_hi = std::max(fi[nodes[a.to].vertex], hi);
        for (std::size_t k : minima) {
          double x = sig.g_hat.position(k);
          if (x - f_lo < params.end_margin || f_hi - x < params.end_margin) continue;
          auto idx = static_cast<std::size_t>(std::lower_bound(mono.begin(), mono.end(), x) - mono.begin());
          idx = std::min(idx, m - 1);
          if (!cuts.empty() && idx <= cuts.back()) continue;
          if (idx == 0) continue;  // would give an empty segment
          {
            // A bend less than delta (f_I) from a branch joint (the protrusion's base or the saddle before it, or
            // the branch above) is that branch's turn (a limb leaving the body at an angle), not an articulation of
            // its own: the spacing the thesis asks between constrictions, with the branch as one.
            const Joint& prev = cuts.empty() ? sk.joints[ja] : sk.joints.back();
            if (std::binary_search(bends.begin(), bends.end(), k) &&
                ((prev.type == JointType::branch && x - prev.f_initial < params.delta) ||
                 (sk.joints[jb].type == JointType::branch && fi[nodes[a.to].vertex] - x < params.delta)))
              continue;
            const bool dup_prev = duplicates_joint(graph, a.vertices[idx], prev.position, params.joint_merge_radius,
                                                   merge_distance);
            const bool dup_next = sk.joints[jb].type == JointType::branch &&
                                  duplicates_joint(graph, a.vertices[idx], sk.joints[jb].position, params.joint_merge_radius,
                                                   merge_distance);
            // The earlier joint stays: letting a constriction replace a protrusion base instead was measured
            // worse (hand seeds 6-10 at 0.75 radii: recall 87.3 -> 80.0 %, docs/skeleton.md, "Seventh session").
            if (dup_prev || dup_next) continue;  // the same articulation as the previous joint or the saddle above
          }
          cuts.push_back(idx);
          sig.minima.push_back(k);
          Joint j;
          j.id = static_cast<int>(sk.joints.size());
          j.type = JointType::constriction;
          j.vertex = a.vertices[idx];
          j.arc = ai;
          j.component = nodes[a.from].component;
          j.f_initial = fi[j.vertex];
          j.g_hat = sig.g_hat.values[k];
          j.position = graph.contour_barycenter[j.vertex];
          sk.joints.push_back(j);
        }
      }
    }
    // Segments along the arc: [from-node, c1, c2, ..., to-node].
    int prev = ja;
    std::size_t start = 0;
    int first_constriction = static_cast<int>(sk.joints.size()) - static_cast<int>(cuts.size());
    for (std::size_t c = 0; c < cuts.size(); ++c) {
      segments.push_back({prev, first_constriction + static_cast<int>(c), ai, start, cuts[c]});
      prev = first_constriction + static_cast<int>(c);
      start = cuts[c];
    }
    segments.push_back({prev, jb, ai, start, m});
  }
  report_progress(params.progress, "skeleton: arcs", 1.0);

  // First contour of segment `s`, walking from its end `end` (0: low f) at most half of it, that is at least
  // `offset` (f_I) from `f0` and whose perimeter reaches half the segment's median perimeter (a full cross-section).
  auto full_section = [&](const Segment& s, int end, double f0, double offset) -> std::size_t {
    const auto& verts = arcs[s.arc].vertices;
    std::size_t n = s.hi - s.lo, best = end == 0 ? s.lo : s.hi - 1;
    std::vector<double> per;
    per.reserve(n);
    for (std::size_t i = s.lo; i < s.hi; ++i) per.push_back(graph.contour_perimeter[verts[i]]);
    std::nth_element(per.begin(), per.begin() + per.size() / 2, per.end());
    const double girth = 0.5 * per[per.size() / 2];
    for (std::size_t k = 0; k < (n + 1) / 2; ++k) {
      std::size_t idx = end == 0 ? s.lo + k : s.hi - 1 - k;
      best = idx;
      if (std::abs(fi[verts[idx]] - f0) >= offset && graph.contour_perimeter[verts[idx]] >= girth) break;
    }
    return best;
  };
  auto median_perimeter = [&](const Segment& s) {
    const auto& verts = arcs[s.arc].vertices;
    std::vector<double> per;
    for (std::size_t i = s.lo; i < s.hi; ++i) per.push_back(graph.contour_perimeter[verts[i]]);
    std::nth_element(per.begin(), per.begin() + per.size() / 2, per.end());
    return per[per.size() / 2];
  };

  // --- beyond the thesis: a branch joint with one protrusion moves to the protrusion's base.
  if (params.junction_offset >= 0) {
    const int nj0 = static_cast<int>(sk.joints.size());
    std::vector<std::vector<std::pair<int, int>>> incident(nj0);  // joint -> (segment, end of the segment at the joint)
    for (int si = 0; si < static_cast<int>(segments.size()); ++si) {
      const Segment& s = segments[si];
      if (s.hi <= s.lo || s.a == s.b) continue;
      incident[s.a].push_back({si, 0});
      incident[s.b].push_back({si, 1});
    }
    std::vector<Vec3> moved(nj0);
    std::vector<char> move(nj0, 0);
    for (int j = 0; j < nj0; ++j) {
      if (sk.joints[j].type != JointType::branch || incident[j].size() < 3) continue;
      std::vector<double> width;
      for (auto [si, end] : incident[j]) width.push_back(median_perimeter(segments[si]));
      auto body = static_cast<std::size_t>(std::max_element(width.begin(), width.end()) - width.begin());
      // The protrusion: the narrowest arc, when it is clearly narrower than every other one.
      auto thin = static_cast<std::size_t>(std::min_element(width.begin(), width.end()) - width.begin());
      bool unique = true;
      for (std::size_t k = 0; k < width.size(); ++k)
        if (k != thin && k != body && width[k] < 1.5 * width[thin]) unique = false;
      if (!unique || thin == body || width[thin] > params.junction_ratio * width[body]) continue;
      auto [si, end] = incident[j][thin];
      std::size_t idx = full_section(segments[si], end, sk.joints[j].f_initial, params.junction_offset);
      moved[j] = graph.contour_barycenter[arcs[segments[si].arc].vertices[idx]];
      move[j] = 1;
    }
    for (int j = 0; j < nj0; ++j)
      if (move[j]) sk.joints[j].position = moved[j];
  }

  // --- extremity and root joints move inside the shape, tip_offset along their arc.
  {
    const int nj = static_cast<int>(sk.joints.size());
    std::vector<int> degree(nj, 0);
    for (const auto& s : segments) ++degree[s.a], ++degree[s.b];
    for (const auto& s : segments) {
      for (int end = 0; end < 2; ++end) {
        int jid = end == 0 ? s.a : s.b;
        Joint& j = sk.joints[jid];
        if ((j.type != JointType::extremity && j.type != JointType::root) || degree[jid] != 1) continue;
        const auto& verts = arcs[s.arc].vertices;
        if (s.hi <= s.lo) continue;
        // The first full cross-section at least tip_offset from the joint: its
        // barycenter lies on the protrusion's axis rather than just under the
        // surface (noise would push it outside).
        const std::size_t best = full_section(s, end, j.f_initial, params.tip_offset);
        j.position = graph.contour_barycenter[verts[best]];
      }
    }
  }

  // --- hierarchy: breadth-first tree from each root over the segments.
  const int nj = static_cast<int>(sk.joints.size());
  std::vector<std::vector<int>> adj(nj);
  for (int s = 0; s < static_cast<int>(segments.size()); ++s) {
    adj[segments[s].a].push_back(s);
    if (segments[s].b != segments[s].a) adj[segments[s].b].push_back(s);
  }
  std::vector<int> depth(nj, -1), parent_seg(nj, -1);
  std::vector<int> queue;
  auto bfs_from = [&](int r) {
    depth[r] = 0;
    queue.assign(1, r);
    for (std::size_t q = 0; q < queue.size(); ++q) {
      int u = queue[q];
      for (int s : adj[u]) {
        int w = segments[s].a == u ? segments[s].b : segments[s].a;
        if (depth[w] >= 0) continue;
        depth[w] = depth[u] + 1;
        parent_seg[w] = s;
        sk.joints[w].parent = u;
        queue.push_back(w);
      }
    }
  };
  for (int j = 0; j < nj; ++j)
    if (sk.joints[j].type == JointType::root && depth[j] < 0) bfs_from(j);
  for (int j = 0; j < nj; ++j)
    if (depth[j] < 0) bfs_from(j);  // a component without minimum (should not happen)

  // --- bones, oriented parent -> child.
  std::vector<int> seg_bone(segments.size(), -1);
  for (int s = 0; s < static_cast<int>(segments.size()); ++s) {
    const Segment& seg = segments[s];
    Bone b;
    b.id = static_cast<int>(sk.bones.size());
    b.arc = seg.arc;
    bool forward;  // parent at the low-f end
    if (parent_seg[seg.b] == s) {
      forward = true, b.tree = true;
    } else if (parent_seg[seg.a] == s) {
      forward = false, b.tree = true;
    } else {
      forward = depth[seg.a] <= depth[seg.b], b.tree = false;
    }
    b.from = forward ? seg.a : seg.b;
    b.to = forward ? seg.b : seg.a;
    const auto& verts = arcs[seg.arc].vertices;
    b.polyline.reserve(seg.hi - seg.lo + 2);
    b.polyline.push_back(sk.joints[seg.a].position);
    for (std::size_t i = seg.lo; i < seg.hi; ++i) {
      if (i == seg.lo && seg.lo > 0) continue;  // the constriction vertex is the joint itself
      b.polyline.push_back(graph.contour_barycenter[verts[i]]);
    }
    b.polyline.push_back(sk.joints[seg.b].position);
    // Moving average of the interior points: consecutive contour barycenters
    // zigzag with a period of about one contour (the sweep advances one vertex
    // at a time around it), so the half-window is half the contour's vertex
    // count (at least polyline_smoothing, at most 64), by prefix sums: O(n).
    if (params.polyline_smoothing > 0 && b.polyline.size() > 2) {
      const std::vector<Vec3> raw = b.polyline;
      const long n = static_cast<long>(raw.size());
      std::vector<Vec3> prefix(n + 1, Vec3(0, 0, 0));
      for (long i = 0; i < n; ++i) prefix[i + 1] = prefix[i] + raw[i];
      for (long i = 1; i + 1 < n; ++i) {
        std::size_t vi = seg.lo + static_cast<std::size_t>(i) - (seg.lo > 0 ? 0 : 1);
        long cs = vi < seg.hi ? graph.contour_size[verts[vi]] : 0;
        long h = std::clamp(cs / 2, static_cast<long>(params.polyline_smoothing), 64L);
        long w = std::min({h, i, n - 1 - i});  // symmetric window, shrinking at the ends
        b.polyline[i] = (prefix[i + w + 1] - prefix[i - w]) / static_cast<double>(2 * w + 1);
      }
    }
    if (!forward) std::reverse(b.polyline.begin(), b.polyline.end());
    seg_bone[s] = b.id;
    sk.bones.push_back(std::move(b));
  }

  // --- vertex -> bone.
  detail::assign_huge(sk.vertex_bone, nv, -1);
  detail::assign_huge(sk.vertex_point, nv, Vec3(0, 0, 0));
  for (std::size_t v = 0; v < nv; ++v) sk.vertex_point[v] = graph.contour_barycenter[v];
  for (int s = 0; s < static_cast<int>(segments.size()); ++s) {
    const auto& verts = arcs[segments[s].arc].vertices;
    for (std::size_t i = segments[s].lo; i < segments[s].hi; ++i) sk.vertex_bone[verts[i]] = seg_bone[s];
  }
  std::vector<int> joint_bone(nj, -1);  // the bone reaching each joint from the root side
  for (const auto& b : sk.bones)
    if (b.tree) joint_bone[b.to] = b.id;
  for (const auto& b : sk.bones)
    if (joint_bone[b.from] < 0) joint_bone[b.from] = b.id;  // roots: any bone leaving them
  for (const auto& n : nodes) sk.vertex_bone[n.vertex] = joint_bone[node_joint[n.id]];
  for (int ai = 0; ai < n_arcs; ++ai)
    if (collapsed[ai])
      for (int v : arcs[ai].vertices) sk.vertex_bone[v] = joint_bone[node_joint[arcs[ai].from]];

  auto bone_prop = publish(mesh, attr::skeleton_bone);
  for (auto v : mesh.vertices()) bone_prop[v] = sk.vertex_bone[v.idx()];
  return sk;
}

}  // namespace reeb::skeleton
