#include "reeb/segmentation/segment.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <limits>
#include <cmath>
#include <numeric>
#include <string>
#include <utility>

#include "reeb/mesh/attributes.h"
#include "reeb/mesh/curvature.h"
#include "reeb/mesh/errors.h"
#include "reeb/reebgraph/reeb_charts.h"

namespace reeb::segmentation {

namespace {

class Stopwatch {
 public:
  double lap() {
    auto now = std::chrono::steady_clock::now();
    double s = std::chrono::duration<double>(now - last_).count();
    last_ = now;
    return s;
  }

 private:
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
};

/// Undirected graph over n nodes as sorted adjacency lists.
using Graph = std::vector<std::vector<int>>;

void dedupe(Graph& g) {
  for (auto& nb : g) {
    std::sort(nb.begin(), nb.end());
    nb.erase(std::unique(nb.begin(), nb.end()), nb.end());
  }
}

NodeKind kind_of(std::size_t degree) {
  if (degree <= 1) return NodeKind::extremity;
  if (degree == 2) return NodeKind::tubular;
  return NodeKind::junction;
}

/// Connected components of `nodes` in the subgraph of `g` they induce;
/// `member` is a scratch array (#g) that must be all -1 on entry and is left so.
std::vector<std::vector<int>> components_within(const Graph& g, const std::vector<int>& nodes,
                                                std::vector<int>& member) {
  for (int n : nodes) member[n] = -2;  // in the set, not yet reached
  std::vector<std::vector<int>> out;
  for (int s : nodes) {
    if (member[s] != -2) continue;
    const int id = static_cast<int>(out.size());
    out.emplace_back();
    std::vector<int> stack{s};
    member[s] = id;
    while (!stack.empty()) {
      int n = stack.back();
      stack.pop_back();
      out[id].push_back(n);
      for (int m : g[n])
        if (member[m] == -2) {
          member[m] = id;
          stack.push_back(m);
        }
    }
  }
  for (int n : nodes) member[n] = -1;
  for (auto& c : out) std::sort(c.begin(), c.end());
  return out;
}


/// Area of the part of the planar convex polygon P (n corners, f linear with
/// corner values F) where lo <= f <= hi (Sutherland-Hodgman, two half-planes).
double clipped_area(const Vec3* P, const double* F, int n, double lo, double hi) {
  Vec3 a[8], b[8];
  double fa[8], fb[8];
  int na = n;
  for (int i = 0; i < n; ++i) {
    a[i] = P[i];
    fa[i] = F[i];
  }
  auto clip = [&](double level, double sign) {
    int k = 0;
    for (int i = 0; i < na && k < 7; ++i) {
      const int j = (i + 1) % na;
      const double di = sign * (fa[i] - level), dj = sign * (fa[j] - level);
      if (di >= 0) {
        b[k] = a[i];
        fb[k++] = fa[i];
      }
      if ((di >= 0) != (dj >= 0) && k < 8) {
        const double u = di / (di - dj);
        b[k] = a[i] + u * (a[j] - a[i]);
        fb[k++] = fa[i] + u * (fa[j] - fa[i]);
      }
    }
    na = k;
    for (int i = 0; i < na; ++i) {
      a[i] = b[i];
      fa[i] = fb[i];
    }
  };
  if (std::isfinite(lo)) clip(lo, 1.0);
  if (na >= 3 && std::isfinite(hi)) clip(hi, -1.0);
  if (na < 3) return 0;
  Vec3 sum(0, 0, 0);
  for (int i = 1; i + 1 < na; ++i) sum += (a[i] - a[0]) % (a[i + 1] - a[0]);
  return 0.5 * sum.norm();
}

/// Makes every class of `face_class` (values 0 .. nclasses-1) edge-connected:
/// a class in several edge-connected groups of faces keeps its largest group;
/// the faces of the others take the class of the neighbouring faces (outside
/// the group) they share most edges with. Repeated until every class is one
/// group (a group that joins a class may itself be a smaller group of it).
/// O(F) per round; the rounds stop when nothing changes.
void merge_class_slivers(const Mesh& mesh, std::vector<int>& face_class, int nclasses) {
  const int nf = static_cast<int>(face_class.size());
  std::vector<int> group(nf), stack, best_group(nclasses), best_size(nclasses);
  std::vector<std::vector<int>> members;
  for (int round = 0; round < 64; ++round) {
    std::fill(group.begin(), group.end(), -1);
    members.clear();
    for (int s = 0; s < nf; ++s) {
      if (group[s] >= 0) continue;
      const int id = static_cast<int>(members.size());
      members.emplace_back();
      group[s] = id;
      stack.push_back(s);
      while (!stack.empty()) {
        const int t = stack.back();
        stack.pop_back();
        members[id].push_back(t);
        for (auto h : mesh.fh_range(FaceHandle(t))) {
          const FaceHandle g = mesh.opposite_face_handle(h);
          if (g.is_valid() && group[g.idx()] < 0 && face_class[g.idx()] == face_class[t]) {
            group[g.idx()] = id;
            stack.push_back(g.idx());
          }
        }
      }
    }
    std::fill(best_group.begin(), best_group.end(), -1);
    std::fill(best_size.begin(), best_size.end(), 0);
    for (std::size_t g = 0; g < members.size(); ++g) {
      const int c = face_class[members[g].front()];
      if (static_cast<int>(members[g].size()) > best_size[c]) {
        best_size[c] = static_cast<int>(members[g].size());
        best_group[c] = static_cast<int>(g);
      }
    }
    bool changed = false;
    std::vector<std::pair<int, int>> count;  // (class, shared edges)
    for (std::size_t g = 0; g < members.size(); ++g) {
      const int c = face_class[members[g].front()];
      if (best_group[c] == static_cast<int>(g)) continue;
      count.clear();
      for (int t : members[g])
        for (auto h : mesh.fh_range(FaceHandle(t))) {
          const FaceHandle o = mesh.opposite_face_handle(h);
          if (o.is_valid() && group[o.idx()] != static_cast<int>(g)) count.push_back({face_class[o.idx()], 1});
        }
      if (count.empty()) continue;  // a whole component of the mesh
      std::sort(count.begin(), count.end());
      int to = -1, most = 0;
      for (std::size_t i = 0; i < count.size();) {
        std::size_t j = i;
        while (j < count.size() && count[j].first == count[i].first) ++j;
        if (static_cast<int>(j - i) > most) {
          most = static_cast<int>(j - i);
          to = count[i].first;
        }
        i = j;
      }
      for (int t : members[g]) face_class[t] = to;
      changed = true;
    }
    if (!changed) return;
  }
}
}  // namespace

const char* to_string(NodeKind kind) {
  switch (kind) {
    case NodeKind::extremity: return "extremity";
    case NodeKind::tubular: return "tubular";
    case NodeKind::junction: return "junction";
  }
  return "?";
}

int default_level(const SegmentationResult& result) { return static_cast<int>(result.levels.size()) - 1; }

std::string level_attribute_name(int k) { return "segmentation:level_" + std::to_string(k); }

SegmentationResult segment_mesh(Mesh& mesh, const SegmentParams& params) {
  Stopwatch total, clock;
  SegmentationResult res;
  const int nv = static_cast<int>(mesh.n_vertices());
  const int nf = static_cast<int>(mesh.n_faces());
  if (nf == 0) throw InvalidInputError("segmentation: the mesh has no faces");
  if (!std::isfinite(params.g0) || !(params.delta >= 0) || !std::isfinite(params.delta))
    throw InvalidInputError("segmentation: g0 must be finite and delta finite and >= 0");

  // 1. Curvature index (signed: concave < 0).
  report_progress(params.progress, "segmentation: curvature", 0);
  if (!has(mesh, attr::curvature_index)) compute_curvature(mesh);
  std::vector<double> kappa(nv);
  {
    auto ci = require(mesh, attr::curvature_index);
    for (auto v : mesh.vertices()) kappa[v.idx()] = ci[v];
  }
  res.timings.curvature = clock.lap();

  // 2. f_δκ: features as usual, f_I through the eq. 8.1 metric, then Algorithm 1.
  morse::MorseParams mp = params.morse;
  mp.initial_edge_length = curvature_edge_length(mesh, kappa, params.metric);
  if (!mp.progress) mp.progress = params.progress;
  const morse::MorseResult mr = morse::compute_morse_function(mesh, mp);
  res.features = static_cast<int>(mr.features.size());
  res.timings.morse = clock.lap();

  // 3. Enhanced Reeb graph of f_δκ, keeping curvature-index contour sums.
  reebgraph::ReebParams rp;
  rp.fields = {&kappa};
  rp.charts = true;  // face_chart: the arc of each face
  rp.progress = params.progress;
  const reebgraph::ReebGraph rg = reebgraph::compute_reeb_graph(mesh, mr.f, rp);
  res.timings.reeb = clock.lap();

  // 4. Boundaries: saddle contours (topological), then constrictions (concavity).
  report_progress(params.progress, "segmentation: boundaries", 0);
  std::vector<std::pair<int, bool>> sources;
  std::vector<char> taken(nv, 0);
  for (const auto& node : rg.nodes)
    if ((node.type == reebgraph::NodeType::split_saddle || node.type == reebgraph::NodeType::merge_saddle) &&
        !taken[node.vertex]) {
      taken[node.vertex] = 1;
      sources.push_back({node.vertex, true});
    }
  if (params.constrictions) {
    // Constrictions of f_δκ: the skeleton reads f_I from attr::morse_f_initial,
    // which compute_morse_function just published for f_δκ.
    skeleton::SkeletonParams sp = params.skeleton;
    if (!sp.progress) sp.progress = params.progress;
    const skeleton::ControlSkeleton sk = skeleton::compute_skeleton(mesh, rg, sp);
    for (const auto& j : sk.joints) {
      if (j.type != skeleton::JointType::constriction || j.vertex < 0 || j.vertex >= nv || taken[j.vertex]) continue;
      taken[j.vertex] = 1;
      sources.push_back({j.vertex, false});
      ++res.constrictions;
    }
  }
  std::vector<int> boundary_of_vertex(nv, -1);
  // Outward orientation per component (sign of its signed volume), for Boundary::cross.
  std::vector<double> orient;
  std::vector<int> vertex_component(nv, 0);
  {
    std::vector<int> comp(nv, -1), stack;
    int nc = 0;
    for (int s = 0; s < nv; ++s) {
      if (comp[s] >= 0) continue;
      comp[s] = nc;
      stack.push_back(s);
      while (!stack.empty()) {
        const VertexHandle v(stack.back());
        stack.pop_back();
        for (auto w : mesh.vv_range(v))
          if (comp[w.idx()] < 0) {
            comp[w.idx()] = nc;
            stack.push_back(w.idx());
          }
      }
      ++nc;
    }
    orient.assign(nc, 0.0);
    for (auto f : mesh.faces()) {
      Vec3 p[3];
      int k = 0, c = -1;
      for (auto v : mesh.fv_range(f))
        if (k < 3) {
          c = comp[v.idx()];
          p[k++] = mesh.point(v);
        }
      if (k == 3) orient[c] += (p[0] | (p[1] % p[2]));
    }
    for (double& o : orient) o = o < 0 ? -1.0 : 1.0;
    vertex_component = std::move(comp);
  }
  auto cross_concavity = [&](const std::vector<std::array<int, 2>>& edges) {
    double num = 0, len = 0;
    for (const auto& e : edges) {
      const HalfedgeHandle h = mesh.find_halfedge(VertexHandle(e[0]), VertexHandle(e[1]));
      if (!h.is_valid()) continue;
      const HalfedgeHandle o = mesh.opposite_halfedge_handle(h);
      if (mesh.is_boundary(h) || mesh.is_boundary(o)) continue;
      const Vec3 a = mesh.point(VertexHandle(e[0])), b = mesh.point(VertexHandle(e[1]));
      const Vec3 c1 = mesh.point(mesh.to_vertex_handle(mesh.next_halfedge_handle(h)));
      const Vec3 c2 = mesh.point(mesh.to_vertex_handle(mesh.next_halfedge_handle(o)));
      const Vec3 n1 = (b - a) % (c1 - a), n2 = (a - b) % (c2 - b);
      const double l = (b - a).norm(), a1 = n1.norm(), a2 = n2.norm();
      if (!(l > 0) || !(a1 > 0) || !(a2 > 0)) continue;
      double theta = std::atan2((n1 % n2).norm(), n1 | n2);
      if (((c2 - a) | n1) > 0) theta = -theta;  // c2 above f1's plane: concave (for outward normals)
      theta *= orient[vertex_component[e[0]]];
      const double height = 0.5 * (a1 + a2) / l;  // mean of the two face heights over the edge
      num += theta / height * l;
      len += l;
    }
    return num / (2 * M_PI);  // (length-weighted mean) x perimeter / 2π
  };
  for (const auto& [v, topological] : sources) {
    reebgraph::Contour c = reebgraph::extract_contour(mesh, mr.f, VertexHandle(v));
    Boundary b;
    b.vertex = v;
    b.topological = topological;
    b.f_initial = mr.f_initial[v];
    double num = 0, len = 0;
    const int id = static_cast<int>(res.boundaries.size());
    for (const auto& e : c.edges) {
      const double l = (mesh.point(VertexHandle(e[0])) - mesh.point(VertexHandle(e[1]))).norm();
      num += (kappa[e[0]] + kappa[e[1]]) * l;
      len += l;
    }
    boundary_of_vertex[v] = id;
    b.g = len > 0 ? num / (2 * len) : kappa[v];
    b.cross = cross_concavity(c.edges);
    b.edges = std::move(c.edges);
    res.boundaries.push_back(std::move(b));
  }
  res.timings.boundaries = clock.lap();

  // 5. Pieces. A class is an (arc, interval between consecutive constrictions
  // of the arc) pair: the part of the arc's chart between two boundaries, an
  // annulus (or a disk at an extremity), hence connected. Faces crossed by a
  // boundary are assigned by geometry, not by sweep rank (ranks change with
  // the rounding of f under a rotation): each face is cut into pieces along
  // the critical contours (reebgraph::compute_reeb_charts, exact charts) and
  // along the constriction levels f = f(v) of the piece's arc, and takes the
  // class holding the largest area of it. Cutting the faces along the edge
  // polygons instead leaves slivers where a polygon touches itself (18 pieces
  // instead of 9 on PSB model 1). Each class is then split into edge-connected
  // pieces; a class in several pieces (its faces along a boundary form a strip
  // of single faces cut off from the rest) keeps its largest one and the
  // others join the neighbouring class they share most edges with.
  report_progress(params.progress, "segmentation: graph", 0);
  if (static_cast<int>(rg.face_chart.size()) != nf) throw ComputationError("segmentation: Reeb graph has no charts");
  const int na = static_cast<int>(rg.arcs.size());
  std::vector<std::vector<std::pair<int, int>>> arc_cuts(na);  // (rank, boundary) of the constrictions of each arc
  for (int b = 0; b < static_cast<int>(res.boundaries.size()); ++b) {
    const Boundary& B = res.boundaries[b];
    if (B.topological) continue;
    const int a = rg.vertex_arc[B.vertex];
    if (a >= 0) arc_cuts[a].push_back({mr.order[B.vertex], b});
  }
  std::vector<int> arc_offset(na + 1, 0);
  std::vector<std::vector<double>> arc_levels(na);  // f of the constrictions of each arc, increasing
  for (int a = 0; a < na; ++a) {
    std::sort(arc_cuts[a].begin(), arc_cuts[a].end());
    for (const auto& c : arc_cuts[a]) arc_levels[a].push_back(mr.f[res.boundaries[c.second].vertex]);
    arc_offset[a + 1] = arc_offset[a] + static_cast<int>(arc_cuts[a].size()) + 1;
  }
  const reebgraph::ReebCharts charts = reebgraph::compute_reeb_charts(mesh, mr.f, rg);
  std::vector<int> face_class(nf);
  {
    std::vector<Vec3> pts;
    pts.reserve(8);
    std::vector<std::pair<int, double>> votes;  // (class, area)
    for (auto f : mesh.faces()) {
      const int t = f.idx();
      votes.clear();
      for (int j = 0; j < charts.pieces(t); ++j) {
        const int a = charts.piece_chart[charts.face_offset[t] + j];
        if (a < 0 || a >= na) throw ComputationError("segmentation: face piece without a Reeb chart");
        const reebgraph::PiecePolygon poly = reebgraph::piece_polygon(mesh, mr.f, charts, t, j);
        Vec3 corner[3];
        double fc[3];
        for (int c = 0; c < 3; ++c) {
          corner[c] = mesh.point(VertexHandle(poly.vertex[c]));
          fc[c] = mr.f[poly.vertex[c]];
        }
        std::array<Vec3, 5> P;
        std::array<double, 5> F;
        for (int k = 0; k < poly.size; ++k) {
          P[k] = Vec3(0, 0, 0);
          F[k] = 0;
          for (int c = 0; c < 3; ++c) {
            P[k] += poly.weight[k][c] * corner[c];
            F[k] += poly.weight[k][c] * fc[c];
          }
        }
        const auto& lv = arc_levels[a];
        const double fmin = *std::min_element(F.begin(), F.begin() + poly.size);
        const double fmax = *std::max_element(F.begin(), F.begin() + poly.size);
        // Intervals of the arc overlapping [fmin, fmax]: interval k lies between lv[k-1] and lv[k].
        const int k0 = static_cast<int>(std::upper_bound(lv.begin(), lv.end(), fmin) - lv.begin());
        const int k1 = static_cast<int>(std::upper_bound(lv.begin(), lv.end(), fmax) - lv.begin());
        for (int k = k0; k <= k1; ++k) {
          const double lo = k > 0 ? lv[k - 1] : -std::numeric_limits<double>::infinity();
          const double hi = k < static_cast<int>(lv.size()) ? lv[k] : std::numeric_limits<double>::infinity();
          const double area = clipped_area(P.data(), F.data(), poly.size, lo, hi);
          votes.push_back({arc_offset[a] + k, area});
        }
      }
      int best = -1;
      double best_area = 0;
      std::sort(votes.begin(), votes.end());
      for (std::size_t i = 0; i < votes.size();) {
        double sum = 0;
        std::size_t j = i;
        for (; j < votes.size() && votes[j].first == votes[i].first; ++j) sum += votes[j].second;
        if (sum > best_area) {
          best_area = sum;
          best = votes[i].first;
        }
        i = j;
      }
      if (best < 0) {
        // Zero-area face: the class of its middle vertex by rank (reebgraph's chart rule).
        int r[3], k = 0;
        for (auto v : mesh.fv_range(f))
          if (k < 3) r[k++] = mr.order[v.idx()];
        std::sort(r, r + 3);
        const int a = rg.face_chart[t];
        if (a < 0 || a >= na) throw ComputationError("segmentation: face without a Reeb chart");
        const auto& cuts = arc_cuts[a];
        best = arc_offset[a] + static_cast<int>(std::upper_bound(cuts.begin(), cuts.end(),
                                                                 std::make_pair(r[1], std::numeric_limits<int>::max())) -
                                                cuts.begin());
      }
      face_class[t] = best;
    }
  }
  merge_class_slivers(mesh, face_class, arc_offset[na]);
  // Boundaries below and above each class: constrictions, or the contour of the arc's end node.
  std::vector<int> class_lower(arc_offset[na], -1), class_upper(arc_offset[na], -1);
  for (int a = 0; a < na; ++a) {
    const int nc = static_cast<int>(arc_cuts[a].size());
    for (int k = 0; k <= nc; ++k) {
      class_lower[arc_offset[a] + k] =
          k > 0 ? arc_cuts[a][k - 1].second : boundary_of_vertex[rg.nodes[rg.arcs[a].from].vertex];
      class_upper[arc_offset[a] + k] = k < nc ? arc_cuts[a][k].second : boundary_of_vertex[rg.nodes[rg.arcs[a].to].vertex];
    }
  }
  std::vector<int> piece(nf, -1);
  std::vector<int> piece_lower, piece_upper;
  int np = 0;
  {
    std::vector<int> stack;
    for (int s = 0; s < nf; ++s) {
      if (piece[s] >= 0) continue;
      piece[s] = np;
      piece_lower.push_back(class_lower[face_class[s]]);
      piece_upper.push_back(class_upper[face_class[s]]);
      stack.push_back(s);
      while (!stack.empty()) {
        const FaceHandle f(stack.back());
        stack.pop_back();
        for (auto h : mesh.fh_range(f)) {
          const FaceHandle g = mesh.opposite_face_handle(h);
          if (g.is_valid() && piece[g.idx()] < 0 && face_class[g.idx()] == face_class[f.idx()]) {
            piece[g.idx()] = np;
            stack.push_back(g.idx());
          }
        }
      }
      ++np;
    }
  }
  res.fine_face_node = piece;
  res.fine_nodes = np;

  // Not-concave boundaries (ours, SegmentParams::max_boundary_g): the pieces
  // on the two sides of a dropped boundary become one piece (union-find), and
  // each piece keeps the list of the kept boundaries it touches.
  const int nb = static_cast<int>(res.boundaries.size());
  std::vector<std::vector<int>> upper_of(nb), lower_of(nb);
  for (int p = 0; p < np; ++p) {
    if (piece_upper[p] >= 0) upper_of[piece_upper[p]].push_back(p);
    if (piece_lower[p] >= 0) lower_of[piece_lower[p]].push_back(p);
  }
  for (auto& b : res.boundaries)
    b.kept = !(b.g > params.max_boundary_g) && (b.topological || !(b.cross > params.max_boundary_cross));
  {
    std::vector<int> root(np);
    std::iota(root.begin(), root.end(), 0);
    auto find = [&](int x) {
      while (root[x] != x) x = root[x] = root[root[x]];
      return x;
    };
    bool any = false;
    for (int b = 0; b < nb; ++b) {
      if (res.boundaries[b].kept) continue;
      int first = -1;
      for (const auto* side : {&upper_of[b], &lower_of[b]})
        for (int p : *side) {
          const int r = find(p);
          if (first < 0) first = r;
          else if (r != first) root[r] = first;
          any = true;
        }
    }
    if (any) {
      std::vector<int> id(np, -1);
      int n2 = 0;
      for (int p = 0; p < np; ++p)
        if (id[find(p)] < 0) id[find(p)] = n2++;
      for (int& x : piece) x = id[find(x)];
      for (int b = 0; b < nb; ++b)
        for (auto* side : {&upper_of[b], &lower_of[b]}) {
          for (int& p : *side) p = id[find(p)];
          std::sort(side->begin(), side->end());
          side->erase(std::unique(side->begin(), side->end()), side->end());
        }
      np = n2;
    }
  }
  std::vector<std::vector<int>> piece_bounds(np);  // kept boundaries of each piece
  for (int b = 0; b < nb; ++b) {
    if (!res.boundaries[b].kept) continue;
    for (const auto* side : {&upper_of[b], &lower_of[b]})
      for (int p : *side) piece_bounds[p].push_back(b);
  }
  for (auto& pb : piece_bounds) {
    std::sort(pb.begin(), pb.end());
    pb.erase(std::unique(pb.begin(), pb.end()), pb.end());
  }

  // Piece adjacency across (kept) boundaries: a piece whose upper boundary is B is
  // adjacent to every piece whose lower boundary is B (the arcs reaching and
  // leaving a saddle, or the two sides of a constriction). Touching faces are
  // not enough: the two arcs leaving a split saddle touch around the saddle
  // vertex without sharing a boundary, and a thin piece may touch its
  // neighbour only at vertices.
  Graph fine(np);
  for (int b = 0; b < nb; ++b) {
    if (!res.boundaries[b].kept) continue;
    for (int p : upper_of[b])
      for (int q : lower_of[b])
        if (p != q) {
          fine[p].push_back(q);
          fine[q].push_back(p);
        }
  }
  dedupe(fine);

  // Per-piece extent of f_I, lowest sweep rank, size.
  std::vector<double> pf_min(np, 1e300), pf_max(np, -1e300);
  std::vector<int> p_order(np, nv), p_faces(np, 0);
  for (auto f : mesh.faces()) {
    const int p = piece[f.idx()];
    ++p_faces[p];
    for (auto v : mesh.fv_range(f)) {
      pf_min[p] = std::min(pf_min[p], mr.f_initial[v.idx()]);
      pf_max[p] = std::max(pf_max[p], mr.f_initial[v.idx()]);
      p_order[p] = std::min(p_order[p], mr.order[v.idx()]);
    }
  }

  // 6. Cores: the junction area holding each component's minimum.
  std::vector<char> in_core(np, 0);
  std::vector<int> core_id(np, -1);
  std::vector<int> core_seeds;
  for (const auto& node : rg.nodes) {
    if (node.type != reebgraph::NodeType::minimum) continue;
    int p = -1;
    for (auto f : mesh.vf_range(VertexHandle(node.vertex))) {
      p = piece[f.idx()];
      break;
    }
    if (p < 0 || in_core[p]) continue;
    const int cid = static_cast<int>(core_seeds.size());
    core_seeds.push_back(p);
    std::vector<int> stack{p};
    in_core[p] = 1;
    core_id[p] = cid;
    // The junction area holding the minimum: the minimum's piece (a junction, or
    // the small disk below the first saddle) and the junction pieces connected to it.
    while (!stack.empty()) {
      int n = stack.back();
      stack.pop_back();
      for (int m : fine[n])
        if (!in_core[m] && kind_of(fine[m].size()) == NodeKind::junction) {
          in_core[m] = 1;
          core_id[m] = cid;
          stack.push_back(m);
        }
    }
  }

  // 7. Merging rules for tubes next to a core, iterated until stable.
  for (bool changed = true; changed;) {
    changed = false;
    for (int p = 0; p < np; ++p) {
      if (in_core[p] || fine[p].size() != 2) continue;
      int core_nb = -1;
      for (int m : fine[p])
        if (in_core[m]) core_nb = m;
      if (core_nb < 0) continue;
      if (piece_bounds[p].size() != 2) continue;
      const int b0 = piece_bounds[p][0], b1 = piece_bounds[p][1];
      const Boundary* bi = &res.boundaries[b0];
      const Boundary* bo = &res.boundaries[b1];
      if (bo->f_initial < bi->f_initial) std::swap(bi, bo);  // inner = towards the centre (lower f)
      bool merge = false;
      if (bo->g < params.g0 && bi->g > params.g0) {
        merge = true;
        ++res.merged_by_concavity;
      } else if (bo->f_initial - bi->f_initial < params.delta) {
        merge = true;
        ++res.merged_by_length;
      }
      if (merge) {
        in_core[p] = 1;
        core_id[p] = core_id[core_nb];
        changed = true;
      }
    }
  }

  // 8. Simplified abstract graph: one node per core, one per remaining piece.
  std::vector<int> node_of_piece(np, -1);
  int nn = 0;
  for (std::size_t c = 0; c < core_seeds.size(); ++c) res.cores.push_back(nn++);
  for (int p = 0; p < np; ++p) node_of_piece[p] = in_core[p] ? res.cores[core_id[p]] : nn++;
  Graph g(nn);
  res.nodes.assign(nn, SegmentNode{});
  for (int n = 0; n < nn; ++n) {
    res.nodes[n].f_min = 1e300;
    res.nodes[n].f_max = -1e300;
    res.nodes[n].order = nv;
  }
  for (int p = 0; p < np; ++p) {
    SegmentNode& node = res.nodes[node_of_piece[p]];
    node.parts.push_back(p);
    node.core = in_core[p];
    node.f_min = std::min(node.f_min, pf_min[p]);
    node.f_max = std::max(node.f_max, pf_max[p]);
    node.order = std::min(node.order, p_order[p]);
    node.faces += p_faces[p];
    for (int m : fine[p])
      if (node_of_piece[m] != node_of_piece[p]) g[node_of_piece[p]].push_back(node_of_piece[m]);
  }
  dedupe(g);
  for (int n = 0; n < nn; ++n) {
    res.nodes[n].neighbors = g[n];
    res.nodes[n].kind = kind_of(g[n].size());
  }
  res.face_node.resize(nf);
  for (int f = 0; f < nf; ++f) res.face_node[f] = node_of_piece[piece[f]];
  res.timings.graph = clock.lap();

  // 9. Hierarchy over the simplified nodes.
  report_progress(params.progress, "segmentation: hierarchy", 0);
  std::vector<int> member(nn, -1);
  std::vector<std::vector<int>> segs;  // current level: node lists
  {
    std::vector<int> rest;
    for (int n = 0; n < nn; ++n)
      if (res.nodes[n].core)
        segs.push_back({n});
      else
        rest.push_back(n);
    for (auto& c : components_within(g, rest, member)) segs.push_back(std::move(c));
  }
  std::vector<int> parents(segs.size(), -1);
  // A level is emitted from its node sets; each set is then split into
  // edge-connected groups of faces (two pieces can be adjacent across a
  // boundary yet touch only at vertices), which keeps every segment connected
  // and each level nested in the previous one. Parents come from the faces.
  auto emit = [&](const std::vector<std::vector<int>>& level, const std::vector<int>& /*par*/) {
    std::vector<int> by_node(nn, -1);
    for (std::size_t s = 0; s < level.size(); ++s)
      for (int n : level[s]) by_node[n] = static_cast<int>(s);
    SegmentationLevel L;
    L.face_labels.assign(nf, -1);
    std::vector<int> stack;
    for (int s0 = 0; s0 < nf; ++s0) {
      if (L.face_labels[s0] >= 0) continue;
      const int id = L.segments++;
      const int set = by_node[res.face_node[s0]];
      L.face_labels[s0] = id;
      stack.push_back(s0);
      while (!stack.empty()) {
        const FaceHandle f(stack.back());
        stack.pop_back();
        for (auto h : mesh.fh_range(f)) {
          const FaceHandle g2 = mesh.opposite_face_handle(h);
          if (g2.is_valid() && L.face_labels[g2.idx()] < 0 && by_node[res.face_node[g2.idx()]] == set) {
            L.face_labels[g2.idx()] = id;
            stack.push_back(g2.idx());
          }
        }
      }
    }
    if (!res.levels.empty() && L.segments <= res.levels.back().segments) return;  // nothing new after splitting
    L.node_labels.assign(nn, -1);
    L.parents.assign(L.segments, -1);
    for (int f = 0; f < nf; ++f) {
      if (L.node_labels[res.face_node[f]] < 0) L.node_labels[res.face_node[f]] = L.face_labels[f];
      if (!res.levels.empty()) L.parents[L.face_labels[f]] = res.levels.back().face_labels[f];
    }
    res.levels.push_back(std::move(L));
  };
  emit(segs, parents);
  auto is_junction = [&](int n) { return res.nodes[n].kind == NodeKind::junction; };
  while (true) {
    bool split = false;
    std::vector<std::vector<int>> next;
    std::vector<int> next_parent;
    for (std::size_t s = 0; s < segs.size(); ++s) {
      const auto& S = segs[s];
      std::vector<std::vector<int>> parts;
      if (S.size() > 1) {
        std::vector<int> sorted(S);
        std::sort(sorted.begin(), sorted.end(), [&](int a, int b) { return res.nodes[a].order < res.nodes[b].order; });
        std::size_t k = 0;
        while (k < sorted.size() && !is_junction(sorted[k])) ++k;
        std::vector<int> A, B;
        if (k < sorted.size() && k > 0) {
          A.assign(sorted.begin(), sorted.begin() + k);
          B.assign(sorted.begin() + k, sorted.end());
        } else if (k == 0) {
          // The sweep starts in a junction area: it becomes one segment, the rest the other.
          std::vector<int> in_s(S);
          for (int n : in_s) member[n] = -3;
          std::vector<int> stack{sorted[0]};
          member[sorted[0]] = -4;
          while (!stack.empty()) {
            int n = stack.back();
            stack.pop_back();
            A.push_back(n);
            for (int m : g[n])
              if (member[m] == -3 && is_junction(m)) {
                member[m] = -4;
                stack.push_back(m);
              }
          }
          for (int n : in_s) {
            if (member[n] == -3) B.push_back(n);
            member[n] = -1;
          }
        }
        if (A.empty() || B.empty()) {
          for (int n : S) parts.push_back({n});
        } else {
          for (auto* X : {&A, &B})
            for (auto& c : components_within(g, *X, member)) parts.push_back(std::move(c));
        }
        split = true;
      } else {
        parts.push_back(S);
      }
      for (auto& p : parts) {
        next.push_back(std::move(p));
        next_parent.push_back(static_cast<int>(s));
      }
    }
    if (!split) break;
    segs = std::move(next);
    emit(segs, next_parent);
  }
  res.timings.hierarchy = clock.lap();

  // 10. Publish.
  {
    auto node_prop = publish(mesh, attr::segment_node);
    auto coarse = publish(mesh, attr::segment_coarsest);
    auto finest = publish(mesh, attr::segment_finest);
    for (auto f : mesh.faces()) {
      node_prop[f] = res.face_node[f.idx()];
      coarse[f] = res.levels.front().face_labels[f.idx()];
      finest[f] = res.levels.back().face_labels[f.idx()];
    }
    for (std::size_t k = 0; k < res.levels.size(); ++k) {
      auto prop = OpenMesh::getOrMakeProperty<FaceHandle, int>(mesh, level_attribute_name(static_cast<int>(k)).c_str());
      prop.set_persistent(true);
      for (auto f : mesh.faces()) prop[f] = res.levels[k].face_labels[f.idx()];
    }
  }
  res.timings.total = total.lap();
  report_progress(params.progress, "segmentation: done", 1);
  return res;
}

}  // namespace reeb::segmentation
