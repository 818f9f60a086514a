#include "reeb/skeleton/cross_section.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "reeb/mesh/errors.h"

namespace reeb::skeleton {

namespace {

int find_root(std::vector<int>& uf, int x) {
  while (uf[x] != x) x = uf[x] = uf[uf[x]];
  return x;
}

constexpr double kPi = 3.14159265358979323846;

/// A triangle copied out of the mesh (contiguous, no circulators in the plane loop) with its f_I range.
struct Tri {
  double lo, hi;
  int v[3];
  Vec3 x[3];
};

SectionLoop cut_triangles(const Tri* begin, const Tri* end, double min_hi, const Vec3& p, const Vec3& normal, SectionScratch& s);

Tri make_tri(const Mesh& mesh, FaceHandle fh, const VertexValues* fi) {
  Tri t{INFINITY, -INFINITY, {-1, -1, -1}, {}};
  int k = 0;
  for (auto fv : mesh.fv_range(fh)) {
    if (k == 3) break;
    t.v[k] = fv.idx();
    t.x[k] = mesh.point(fv);
    if (fi) t.lo = std::min(t.lo, (*fi)[fv.idx()]), t.hi = std::max(t.hi, (*fi)[fv.idx()]);
    ++k;
  }
  if (k != 3) t.v[0] = -1;
  if (!fi) t.lo = t.hi = 0;
  return t;
}

}  // namespace

SectionLoop section_loop(const Mesh& mesh, const std::vector<int>& faces, const Vec3& p, const Vec3& normal,
                         SectionScratch& s) {
  std::vector<Tri> tris;
  tris.reserve(faces.size());
  for (int f : faces) tris.push_back(make_tri(mesh, FaceHandle(f), nullptr));
  return cut_triangles(tris.data(), tris.data() + tris.size(), -INFINITY, p, normal, s);
}

double section_perimeter(const Mesh& mesh, const std::vector<int>& faces, const Vec3& p, const Vec3& normal,
                         SectionScratch& s) {
  return section_loop(mesh, faces, p, normal, s).perimeter;
}

namespace {

SectionLoop cut_triangles(const Tri* begin, const Tri* end, double min_hi, const Vec3& p, const Vec3& normal, SectionScratch& s) {
  const double nn = normal.norm();
  if (!(nn > 0)) return {};
  const Vec3 n = normal / nn;
  s.keys.clear();
  s.ends.clear();
  for (const Tri* t = begin; t != end; ++t) {
    if (t->hi < min_hi || t->v[0] < 0) continue;
    const double d[3] = {OpenMesh::dot(n, t->x[0] - p), OpenMesh::dot(n, t->x[1] - p), OpenMesh::dot(n, t->x[2] - p)};
    const bool up[3] = {d[0] >= 0, d[1] >= 0, d[2] >= 0};
    if (up[0] == up[1] && up[1] == up[2]) continue;
    // Along the face's orientation one edge goes from the positive to the negative side and one back: the segment
    // runs from the first to the second, so consecutive segments of a loop chain head to tail.
    int out = -1, in = -1;
    for (int i = 0; i < 3; ++i) {
      const int j = (i + 1) % 3;
      if (up[i] && !up[j]) out = i;
      else if (!up[i] && up[j]) in = i;
    }
    for (int e : {out, in}) {
      const int j = (e + 1) % 3;
      const double u = d[e] / (d[e] - d[j]);
      s.ends.push_back(t->x[e] + (t->x[j] - t->x[e]) * u);
      auto a = static_cast<std::uint64_t>(std::min(t->v[e], t->v[j])), b = static_cast<std::uint64_t>(std::max(t->v[e], t->v[j]));
      s.keys.push_back(a << 32 | b);
    }
  }
  const int ends = static_cast<int>(s.keys.size()), segs = ends / 2;
  if (segs < 3) return {};
  s.order.resize(ends);
  std::iota(s.order.begin(), s.order.end(), 0);
  std::sort(s.order.begin(), s.order.end(), [&](int a, int b) { return s.keys[a] < s.keys[b]; });
  s.uf.resize(segs);
  std::iota(s.uf.begin(), s.uf.end(), 0);
  std::vector<char> open(segs, 0);  // small next to the keys; per call
  for (int i = 0; i < ends;) {
    int j = i + 1;
    while (j < ends && s.keys[s.order[j]] == s.keys[s.order[i]]) ++j;
    if (j - i == 2) {
      s.uf[find_root(s.uf, s.order[i] / 2)] = find_root(s.uf, s.order[i + 1] / 2);
    } else {  // an edge crossed once within `faces` (the loop leaves them) or more than twice (non-manifold)
      for (int k = i; k < j; ++k) open[s.order[k] / 2] = 1;
    }
    i = j;
  }
  s.length.assign(segs, 0.0);
  s.angle.assign(segs, 0.0);
  s.area.assign(segs, 0.0);
  std::vector<char> comp_open(segs, 0);
  for (int k = 0; k < segs; ++k) {
    const int r = find_root(s.uf, k);
    const Vec3 a = s.ends[2 * k] - p, b = s.ends[2 * k + 1] - p;
    s.length[r] += (b - a).norm();
    const double cr = OpenMesh::dot(n, OpenMesh::cross(a, b));
    s.angle[r] += std::atan2(cr, OpenMesh::dot(a, b));
    s.area[r] += 0.5 * cr;
    if (open[k]) comp_open[r] = 1;
  }
  SectionLoop best;
  for (int k = 0; k < segs; ++k) {
    if (find_root(s.uf, k) != k || comp_open[k] || std::abs(s.angle[k]) < 1.5 * kPi) continue;
    if (!(best.perimeter <= s.length[k])) best.perimeter = s.length[k], best.area = std::abs(s.area[k]);
  }
  return best;
}

}  // namespace

SectionSignal arc_sections(const Mesh& mesh, const reebgraph::ReebGraph& graph, int arc, VertexValues fi,
                           const SectionParams& params, LowPassFilter& filter, SectionScratch& s) {
  if (arc < 0 || arc >= static_cast<int>(graph.arcs.size()))
    throw InvalidInputError("arc_sections: arc " + std::to_string(arc) + " does not exist");
  if (fi.size() != mesh.n_vertices() || graph.contour_barycenter.size() != mesh.n_vertices() ||
      graph.contour_perimeter.size() != mesh.n_vertices())
    throw InvalidInputError("arc_sections: f_I or the Reeb graph does not match the mesh");
  if (!(params.samples_per_unit > 0) || !(params.sections_per_unit > 0) || !(params.window > 0) ||
      !(params.axis_cutoff >= 0))
    throw InvalidInputError("arc_sections: samples_per_unit, sections_per_unit and window must be > 0, axis_cutoff >= 0");
  SectionSignal out;
  const auto& verts = graph.arcs[arc].vertices;
  const std::size_t m = verts.size();
  if (m < 3) return out;
  std::vector<double> pos(m), c[3], per(m);
  for (auto& v : c) v.resize(m);
  for (std::size_t i = 0; i < m; ++i) {
    const int v = verts[i];
    pos[i] = fi[v];
    for (int d = 0; d < 3; ++d) c[d][i] = graph.contour_barycenter[v][d];
    per[i] = graph.contour_perimeter[v];
  }
  UniformSignal axis[3];
  for (int d = 0; d < 3; ++d) axis[d] = filter.apply_gaussian(resample_arc(pos, c[d], params.samples_per_unit), params.axis_cutoff);
  out.contour = resample_arc(pos, per, params.samples_per_unit);
  const std::size_t n = out.contour.values.size();
  if (n < 3 || !(out.contour.step > 0)) return SectionSignal{};
  const double step = out.contour.step;
  out.axis.resize(n);
  for (std::size_t i = 0; i < n; ++i) out.axis[i] = Vec3(axis[0].values[i], axis[1].values[i], axis[2].values[i]);

  // The arc's faces (a vertex on the arc), sorted by their lowest f_I.
  if (s.face_stamp.size() != mesh.n_faces()) s.face_stamp.assign(mesh.n_faces(), 0);
  std::vector<Tri> fs;
  for (int v : verts)
    for (auto fh : mesh.vf_range(VertexHandle(v))) {
      int& st = s.face_stamp[fh.idx()];
      if (st == arc + 1) continue;
      st = arc + 1;
      fs.push_back(make_tri(mesh, fh, &fi));
    }
  std::sort(fs.begin(), fs.end(), [](const Tri& a, const Tri& b) { return a.lo < b.lo; });
  double extent = 0;
  for (const auto& f : fs) extent = std::max(extent, f.hi - f.lo);

  const auto stride = static_cast<std::size_t>(std::max(1L, std::lround(1.0 / (params.sections_per_unit * step))));
  const auto half = static_cast<std::size_t>(std::max(1L, std::lround(0.01 / step)));  // tangent over +-0.01 of f_I
  std::vector<std::size_t> at;
  std::vector<double> val;
  std::vector<Vec3> where;  // the axis point of each closed section
  for (std::size_t i = 0; i < n; i += stride) {
    const std::size_t lo = i >= half ? i - half : 0, hi = std::min(n - 1, i + half);
    const Vec3 tangent = out.axis[hi] - out.axis[lo];
    const double speed = tangent.norm() / (static_cast<double>(hi - lo) * step);
    if (!(speed > 0)) continue;
    const double x = out.contour.position(i);
    const double w = params.window * out.contour.values[i] / (2 * kPi) / speed;
    auto first = std::lower_bound(fs.begin(), fs.end(), x - w - extent, [](const Tri& f, double t) { return f.lo < t; });
    auto last = std::upper_bound(first, fs.end(), x + w, [](double t, const Tri& f) { return t < f.lo; });
    ++out.sections;
    out.faces_tested += static_cast<long>(last - first);
    const SectionLoop loop = cut_triangles(fs.data() + (first - fs.begin()), fs.data() + (last - fs.begin()), x - w,
                                           out.axis[i], tangent, s);
    // The circumference of the disc of the section's area: the polygon's length would grow with the surface's
    // roughness (with +-0.5 % noise it is 2-3 times the smooth one), its area hardly does.
    const double g = 2 * std::sqrt(kPi * loop.area);
    if (!std::isfinite(g)) continue;
    ++out.closed;
    at.push_back(i);
    val.push_back(g);
    where.push_back(out.axis[i]);
  }
  // At an extremum end (a tip, or the root) there is no limb to cut across: the axis (contour barycenters) runs
  // to the extremum's vertex, which lies on the surface, so the planes tilt and the last ones cut the cap
  // lengthwise (on a straight capsule the girth rose from 0.15 to 0.30 over the last 0.02 of f_I, a false
  // minimum at the tip). The sections whose axis point lies within their own radius (girth / 2 pi) of the
  // extremum's vertex are dropped, walking in from that end; the first one that does not is kept with all beyond.
  auto drop_cap = [&](int node, bool from_front) {
    const auto type = graph.nodes[node].type;
    if (type != reebgraph::NodeType::minimum && type != reebgraph::NodeType::maximum) return;
    const Vec3 tip = mesh.point(VertexHandle(graph.nodes[node].vertex));
    std::size_t k = 0;
    while (k < at.size()) {
      const std::size_t j = from_front ? k : at.size() - 1 - k;
      if ((where[j] - tip).norm() >= val[j] / (2 * kPi)) break;
      ++k;
    }
    out.cap_dropped += static_cast<int>(k);
    if (from_front) {
      at.erase(at.begin(), at.begin() + k), val.erase(val.begin(), val.begin() + k), where.erase(where.begin(), where.begin() + k);
    } else {
      at.resize(at.size() - k), val.resize(val.size() - k), where.resize(where.size() - k);
    }
  };
  drop_cap(graph.arcs[arc].from, true);
  drop_cap(graph.arcs[arc].to, false);
  out.closed -= out.cap_dropped;
  out.kept_at = at;
  out.kept_girth = val;
  // Interpolate the grid between the sections that closed; constant beyond the first and the last.
  out.girth.start = out.contour.start;
  out.girth.step = step;
  out.girth.values.assign(n, NAN);
  if (at.empty()) {
    out.girth.values = out.contour.values;  // no section closed: fall back on the contours
    return out;
  }
  for (std::size_t i = 0; i <= at.front(); ++i) out.girth.values[i] = val.front();
  for (std::size_t k = 0; k + 1 < at.size(); ++k)
    for (std::size_t i = at[k]; i <= at[k + 1]; ++i) {
      const double t = static_cast<double>(i - at[k]) / static_cast<double>(at[k + 1] - at[k]);
      out.girth.values[i] = (1 - t) * val[k] + t * val[k + 1];
    }
  for (std::size_t i = at.back(); i < n; ++i) out.girth.values[i] = val.back();
  return out;
}

UniformSignal section_girth(const Mesh& mesh, const reebgraph::ReebGraph& graph, int arc, VertexValues fi,
                            double samples_per_unit, double cutoff, LowPassFilter& filter, SectionScratch& scratch,
                            std::pair<std::size_t, std::size_t>* measured, std::vector<Vec3>* axis) {
  SectionParams sp;
  sp.samples_per_unit = samples_per_unit;
  sp.axis_cutoff = cutoff;
  SectionSignal sig = arc_sections(mesh, graph, arc, fi, sp, filter, scratch);
  if (measured) *measured = sig.kept_at.empty() ? std::pair<std::size_t, std::size_t>{1, 0}
                                                : std::pair<std::size_t, std::size_t>{sig.kept_at.front(), sig.kept_at.back()};
  if (axis) *axis = sig.axis;
  if (sig.girth.values.size() < 3) return sig.girth;
  return filter.apply_gaussian(sig.girth, cutoff);
}

AxisTurning axis_turning(const UniformSignal& girth, const std::vector<Vec3>& axis, std::size_t lo, std::size_t hi,
                         double reach) {
  const std::size_t n = axis.size();
  AxisTurning out;
  out.angle.assign(n, NAN);
  out.from.assign(n, 0);
  out.to.assign(n, 0);
  if (girth.values.size() != n || n < 3 || lo > hi || hi >= n) return out;
  // Cumulative arc length along the axis, to find the samples `reach` radii away.
  std::vector<double> len(n, 0.0);
  for (std::size_t i = 1; i < n; ++i) len[i] = len[i - 1] + (axis[i] - axis[i - 1]).norm();
  for (std::size_t i = lo; i <= hi; ++i) {
    const double r = reach * girth.values[i] / (2 * kPi);
    if (!(r > 0)) continue;
    std::size_t a = i, b = i;
    while (a > lo && len[i] - len[a] < r) --a;
    while (b < hi && len[b] - len[i] < r) ++b;
    if (len[i] - len[a] < r || len[b] - len[i] < r) continue;  // a chord would leave the measured range
    const Vec3 u = axis[i] - axis[a], w = axis[b] - axis[i];
    const double nu = u.norm(), nw = w.norm();
    if (!(nu > 0) || !(nw > 0)) continue;
    out.angle[i] = std::acos(std::clamp(u.dot(w) / (nu * nw), -1.0, 1.0));
    out.from[i] = a;
    out.to[i] = b;
  }
  return out;
}

std::vector<std::size_t> bend_maxima(const AxisTurning& turning, double step, double delta, double min_angle,
                                     const std::vector<std::size_t>& taken) {
  const auto& t = turning.angle;
  std::vector<std::size_t> cand;
  const std::size_t n = t.size();
  if (turning.from.size() != n || turning.to.size() != n) return cand;
  for (std::size_t i = 1; i + 1 < n; ++i) {
    if (!(t[i] >= min_angle)) continue;
    // Strict on the left, non-strict on the right: a flat top counts once.
    if (!(t[i] > t[i - 1] || std::isnan(t[i - 1])) || !(t[i] >= t[i + 1] || std::isnan(t[i + 1]))) continue;
    // A girth minimum within the bend's own chords and half again: the same joint, its waist beside its turn (a
    // knee's girth minimum and the turn of its axis lay 0.18 apart, just outside the chords of two radii).
    const double lo_w = static_cast<double>(turning.from[i]) - 0.5 * static_cast<double>(i - turning.from[i]);
    const double hi_w = static_cast<double>(turning.to[i]) + 0.5 * static_cast<double>(turning.to[i] - i);
    bool own = false;
    for (std::size_t k : taken) own = own || (static_cast<double>(k) >= lo_w && static_cast<double>(k) <= hi_w);
    if (!own) cand.push_back(i);
  }
  std::sort(cand.begin(), cand.end(), [&](std::size_t a, std::size_t b) { return t[a] > t[b]; });
  std::vector<std::size_t> kept = taken, out;
  const double gap = step > 0 ? delta / step : 0;
  for (std::size_t c : cand) {
    bool near = false;
    for (std::size_t k : kept)
      if (std::abs(static_cast<double>(c) - static_cast<double>(k)) < gap) near = true;
    if (near) continue;
    kept.push_back(c);
    out.push_back(c);
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace reeb::skeleton
