#include "reeb/skeleton/inside.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>

#include "reeb/mesh/big_vector.h"
#include "reeb/mesh/errors.h"

namespace reeb::skeleton {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kEdgeEps = 1e-9;  // barycentric margin that counts as grazing an edge

// Moller-Trumbore. Returns false when the line misses the triangle (with a
// kEdgeEps margin); `grazing` is set when the hit is within that margin of an
// edge, and when the line runs within the triangle's plane (it may slide along
// the surface: no crossing is counted, but the caller must not trust the
// count). `exiting` is set when d points to the front of the triangle
// (counter-clockwise a, b, c seen from the front).
bool intersect(const Vec3& o, const Vec3& d, const Vec3& a, const Vec3& b, const Vec3& c, double& t,
               bool& grazing, bool& exiting) {
  const Vec3 e1 = b - a, e2 = c - a;
  const Vec3 pv = OpenMesh::cross(d, e2);
  const double det = OpenMesh::dot(e1, pv);
  if (std::abs(det) <= 1e-14 * e1.norm() * e2.norm()) {  // parallel to the plane
    const Vec3 n = OpenMesh::cross(e1, e2);
    grazing = std::abs(OpenMesh::dot(o - a, n)) <= 1e-12 * n.norm() * (e1.norm() + e2.norm());
    return false;
  }
  exiting = det < 0;  // det = e1 . (d x e2) = -d . (e1 x e2)
  const double inv = 1.0 / det;
  const Vec3 tv = o - a;
  const double u = OpenMesh::dot(tv, pv) * inv;
  if (u < -kEdgeEps || u > 1 + kEdgeEps) return false;
  const Vec3 qv = OpenMesh::cross(tv, e1);
  const double v = OpenMesh::dot(d, qv) * inv;
  if (v < -kEdgeEps || u + v > 1 + kEdgeEps) return false;
  t = OpenMesh::dot(e2, qv) * inv;
  grazing = u < kEdgeEps || v < kEdgeEps || u + v > 1 - kEdgeEps;
  return true;
}

// Ray directions for the inside test: far from the axes and from each other,
// so that two of them rarely graze the same edge.
const std::array<Vec3, 3> kRayDirections = {Vec3(0.8017, 0.4632, 0.3779).normalized(),
                                               Vec3(-0.3179, 0.8581, -0.4032).normalized(),
                                               Vec3(0.2741, -0.5306, 0.8021).normalized()};

// The 14 directions to a cube's faces and corners (at most 55 degrees from any direction).
std::vector<Vec3> cube_directions() {
  std::vector<Vec3> dirs;
  for (int x = -1; x <= 1; ++x)
    for (int y = -1; y <= 1; ++y)
      for (int z = -1; z <= 1; ++z)
        if (std::abs(x) + std::abs(y) + std::abs(z) == 1 || (x && y && z)) dirs.push_back(Vec3(x, y, z).normalized());
  return dirs;
}

}  // namespace

SurfaceIndex::Faces SurfaceIndex::gather(const Mesh& mesh) {
  Faces g;
  g.points = mesh.points();
  detail::reserve_huge(g.triangles, mesh.n_faces());
  for (auto f : mesh.faces()) {
    if (mesh.status(f).deleted()) continue;
    auto h = mesh.halfedge_handle(f);
    const auto hn = mesh.next_halfedge_handle(h);
    g.triangles.push_back(
        {mesh.from_vertex_handle(h).idx(), mesh.to_vertex_handle(h).idx(), mesh.to_vertex_handle(hn).idx()});
  }
  if (g.triangles.empty()) throw InvalidInputError("keep_inside: the mesh has no faces");
  g.lo = Vec3(kInf, kInf, kInf);
  g.hi = -g.lo;
  for (auto v : mesh.vertices()) {
    g.lo.minimize(g.points[v.idx()]);
    g.hi.maximize(g.points[v.idx()]);
  }
  return g;
}

inline int SurfaceIndex::clamp_cell(double coordinate, int axis) const {
  const double r = (coordinate - lo_[axis]) / cell_[axis];
  if (!(r > 0)) return 0;  // also NaN
  if (r >= dims_[axis] - 1) return dims_[axis] - 1;
  return static_cast<int>(r);
}

SurfaceIndex::SurfaceIndex(const Mesh& mesh) : SurfaceIndex(gather(mesh)) {}

SurfaceIndex::SurfaceIndex(Faces faces)
    : pos_(faces.points), tri_(std::move(faces.triangles)), lo_(faces.lo), hi_(faces.hi) {
  const int n = static_cast<int>(tri_.size());
  if (n == 0) throw InvalidInputError("keep_inside: the mesh has no faces");
  // Orientation: the sign of the enclosed volume (divergence theorem), so
  // that an inward-oriented mesh still reads +1 inside.
  double volume6 = 0;
  for (const auto& t : tri_)
    volume6 += OpenMesh::dot(pos_[t[0]] - lo_, OpenMesh::cross(pos_[t[1]] - lo_, pos_[t[2]] - lo_));
  orientation_ = volume6 < 0 ? -1 : 1;
  const double diag = std::max((hi_ - lo_).norm(), 1e-300);
  const Vec3 pad(1e-6 * diag, 1e-6 * diag, 1e-6 * diag);
  lo_ -= pad;
  hi_ += pad;
  const Vec3 ext = hi_ - lo_;
  // About one cell per triangle.
  const double side = std::cbrt(ext[0] * ext[1] * ext[2] / n);
  for (int k = 0; k < 3; ++k) {
    const double d = std::ceil(ext[k] / std::max(side, 1e-300));
    dims_[k] = d >= 512 ? 512 : d <= 1 ? 1 : static_cast<int>(d);  // compare before the cast (no overflow)
    cell_[k] = ext[k] / dims_[k];
  }
  const int cells = dims_[0] * dims_[1] * dims_[2];
  detail::assign_huge(cell_start_, static_cast<std::size_t>(cells) + 1, 0);
  // Cell range of each triangle's bounding box (lo x, y, z, hi x, y, z; at
  // most 512 cells per axis), computed once for both passes.
  detail::BigVector<std::array<std::uint16_t, 6>> ranges(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k) {
      const double x0 = pos_[tri_[i][0]][k], x1 = pos_[tri_[i][1]][k], x2 = pos_[tri_[i][2]][k];
      const double mn = std::min({x0, x1, x2}), mx = std::max({x0, x1, x2});
      ranges[i][k] = static_cast<std::uint16_t>(clamp_cell(mn, k));
      ranges[i][3 + k] = static_cast<std::uint16_t>(clamp_cell(mx, k));
    }
  int lo[3], hi[3];
  for (int pass = 0; pass < 2; ++pass) {
    std::vector<int> fill;
    if (pass == 1) {
      for (int c = 0; c < cells; ++c) cell_start_[c + 1] += cell_start_[c];
      detail::assign_huge(cell_tri_, static_cast<std::size_t>(cell_start_[cells]), 0);
      detail::copy_huge(fill, cell_start_.begin(), cell_start_.end() - 1);
    }
    for (int i = 0; i < n; ++i) {
      for (int k = 0; k < 3; ++k) {
        lo[k] = ranges[i][k];
        hi[k] = ranges[i][3 + k];
      }
      for (int z = lo[2]; z <= hi[2]; ++z)
        for (int y = lo[1]; y <= hi[1]; ++y)
          for (int x = lo[0]; x <= hi[0]; ++x) {
            const int c = cell_index(x, y, z);
            if (pass == 0)
              ++cell_start_[c + 1];
            else
              cell_tri_[fill[c]++] = i;
          }
    }
  }
  detail::assign_huge(stamp_, static_cast<std::size_t>(n), std::uint32_t(0));
}

// Amanatides-Woo walk through the cells the ray meets within [0, t_max];
// visit(cell, t_exit) returns false to stop.
template <class Visit>
void SurfaceIndex::traverse(const Vec3& origin, const Vec3& dir, double t_max, Visit&& visit) const {
  double t0 = 0, t1 = t_max;
  for (int k = 0; k < 3; ++k) {
    if (dir[k] == 0) {
      if (origin[k] < lo_[k] || origin[k] > hi_[k]) return;
      continue;
    }
    double ta = (lo_[k] - origin[k]) / dir[k], tb = (hi_[k] - origin[k]) / dir[k];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  if (!(t0 <= t1)) return;
  const Vec3 entry = origin + dir * t0;
  int c[3], step[3];
  double next[3], delta[3];
  for (int k = 0; k < 3; ++k) {
    c[k] = clamp_cell(entry[k], k);
    if (dir[k] > 0) {
      step[k] = 1;
      next[k] = (lo_[k] + (c[k] + 1) * cell_[k] - origin[k]) / dir[k];
      delta[k] = cell_[k] / dir[k];
    } else if (dir[k] < 0) {
      step[k] = -1;
      next[k] = (lo_[k] + c[k] * cell_[k] - origin[k]) / dir[k];
      delta[k] = -cell_[k] / dir[k];
    } else {
      step[k] = 0;
      next[k] = kInf;
      delta[k] = kInf;
    }
  }
  for (int guard = dims_[0] + dims_[1] + dims_[2] + 3; guard > 0; --guard) {
    const int axis = next[0] < next[1] ? (next[0] < next[2] ? 0 : 2) : (next[1] < next[2] ? 1 : 2);
    const double exit = next[axis];
    if (!visit(cell_index(c[0], c[1], c[2]), std::min(exit, t1))) return;
    if (exit > t1) return;
    c[axis] += step[axis];
    if (c[axis] < 0 || c[axis] >= dims_[axis]) return;
    next[axis] += delta[axis];
  }
}

template <class OnHit, class Done>
void SurfaceIndex::walk(const Vec3& origin, const Vec3& dir, double t_max, OnHit&& on_hit, Done&& done) const {
  if (++query_ == 0) {  // the stamp wrapped: clear it
    std::fill(stamp_.begin(), stamp_.end(), 0u);
    query_ = 1;
  }
  traverse(origin, dir, t_max, [&](int cell, double t_exit) {
    for (int k = cell_start_[cell]; k < cell_start_[cell + 1]; ++k) {
      const int i = cell_tri_[k];
      if (stamp_[i] == query_) continue;
      stamp_[i] = query_;
      double t = 0;
      bool grazing = false, exiting = false;
      const bool hit =
          intersect(origin, dir, pos_[tri_[i][0]], pos_[tri_[i][1]], pos_[tri_[i][2]], t, grazing, exiting);
      on_hit(hit, t, grazing, exiting);
    }
    return !done(t_exit);
  });
}

SurfaceIndex::Crossings SurfaceIndex::ray_crossings(const Vec3& origin, const Vec3& dir, double t_max) const {
  Crossings out;
  const double tiny = 1e-12 * diagonal();
  walk(
      origin, dir, t_max,
      [&](bool hit, double t, bool grazing, bool exiting) {
        if (!hit) {
          if (grazing) out.degenerate = true;  // sliding along a face's plane
          return;
        }
        if (t > t_max) return;
        if (t <= tiny) {
          if (t > -tiny) out.degenerate = out.origin_on_surface = true;
          return;
        }
        ++out.count;
        out.winding += exiting == (orientation_ > 0) ? 1 : -1;
        if (grazing || t_max - t <= tiny) out.degenerate = true;
      },
      [](double) { return false; });
  return out;
}

SurfaceIndex::Crossings SurfaceIndex::crossings(const Vec3& a, const Vec3& b) const {
  const Vec3 d = b - a;
  const double len = d.norm();
  if (!(len > 0)) return {};
  return ray_crossings(a, d / len, len);
}

int SurfaceIndex::winding(const Vec3& p, bool* on_surface) const {
  if (on_surface) *on_surface = false;
  int w[3];
  for (int k = 0; k < 3; ++k) {
    const Crossings c = ray_crossings(p, kRayDirections[k], kInf);
    if (c.origin_on_surface) {
      if (on_surface) *on_surface = true;
      return 0;
    }
    if (!c.degenerate) return c.winding;
    w[k] = c.winding;
  }
  // Every direction grazed an edge: the median of the three counts.
  std::sort(w, w + 3);
  return w[1];
}

int SurfaceIndex::side(const Vec3& p) const {
  bool on_surface = false;
  const int w = winding(p, &on_surface);
  if (on_surface) return 0;
  return w > 0 ? 1 : -1;
}

int SurfaceIndex::first_hits(const Vec3& origin, const Vec3& dir, int k, double* t_out, double max_first) const {
  const double tiny = 1e-12 * diagonal(), merge = 1e-9 * diagonal();
  k = std::max(0, std::min(k, kMaxHits));
  double h[kMaxHits];
  std::fill(h, h + kMaxHits, kInf);
  if (k == 0) return 0;
  walk(
      origin, dir, kInf,
      [&](bool hit, double t, bool, bool) {
        if (!hit || t <= tiny) return;
        for (int i = 0; i < k; ++i)
          if (std::abs(t - h[i]) <= merge) return;  // same crossing, other triangle
        if (!(t < h[k - 1])) return;
        int i = k - 1;
        for (; i > 0 && h[i - 1] > t; --i) h[i] = h[i - 1];  // sorted insertion
        h[i] = t;
      },
      [&](double t_exit) {
        if (h[0] == kInf && t_exit > max_first) return true;  // nothing before max_first
        return h[k - 1] <= t_exit;  // all k hits found before the ray leaves this cell
      });
  if (h[0] > max_first) std::fill(h, h + k, kInf);
  int n = 0;
  for (int i = 0; i < k; ++i) {
    t_out[i] = h[i];
    n += h[i] < kInf;
  }
  return n;
}

InsideRepair keep_inside(const Mesh& mesh, ControlSkeleton& skeleton) {
  if (skeleton.joints.empty() && skeleton.bones.empty()) return {};
  const SurfaceIndex index(mesh);
  return keep_inside(index, skeleton);
}

InsideRepair keep_inside(const SurfaceIndex& index, ControlSkeleton& skeleton) {
  InsideRepair repair;
  if (skeleton.joints.empty() && skeleton.bones.empty()) return repair;
  const std::vector<Vec3> dirs = cube_directions();
  struct Candidate {
    double entry, exit;
    std::size_t dir;
  };
  // Moves an outside point inside; false when no direction gives an inside
  // midpoint. Each direction offers the intervals between its consecutive
  // hits (the first is the solid it enters; the later ones matter when the
  // point sits in a pocket where a self-intersecting surface folds through
  // itself, whose first exit leads outside, not in), and for a point on the
  // surface also the one up to its first hit (the solid it starts in).
  // Intervals are tried by the distance of their midpoint (the nearest
  // mid-thickness point first: a ray that enters the solid at once but runs
  // along it for half the shape must not win); the first pass only looks as
  // far as the entry of the direction that worked for the previous point
  // (consecutive polyline points usually share it), the second looks
  // everywhere.
  constexpr int kHits = SurfaceIndex::kMaxHits;
  std::size_t last = 0;
  std::vector<Candidate> cands;
  auto move_inside = [&](Vec3& p) {
    const bool on_surface = index.side(p) == 0;
    double t[kHits];
    for (int pass = 0; pass < 2; ++pass) {
      cands.clear();
      double limit = kInf;
      if (pass == 0 && !on_surface && index.first_hits(p, dirs[last], 2, t) == 2) limit = t[0];
      for (std::size_t k = 0; k < dirs.size(); ++k) {
        const int hits = index.first_hits(p, dirs[k], kHits, t, limit);
        if (on_surface && hits >= 1) cands.push_back({0.0, t[0], k});
        for (int i = 0; i + 1 < hits; ++i) cands.push_back({t[i], t[i + 1], k});
      }
      std::sort(cands.begin(), cands.end(), [](const Candidate& x, const Candidate& y) {
        const double mx = x.entry + x.exit, my = y.entry + y.exit;  // twice the midpoint's distance
        return mx < my || (mx == my && x.dir < y.dir);
      });
      for (const Candidate& c : cands) {
        const Vec3 q = p + dirs[c.dir] * (0.5 * (c.entry + c.exit));
        if (index.inside(q)) {
          p = q;
          last = c.dir;
          return true;
        }
      }
      if (limit == kInf) break;  // the first pass already looked everywhere
    }
    return false;
  };

  std::vector<Vec3> old_position;
  for (auto& j : skeleton.joints) {
    old_position.push_back(j.position);
    if (index.inside(j.position)) continue;
    if (move_inside(j.position))
      ++repair.joints_moved;
    else
      ++repair.unresolved;
  }
  // Polylines: the inside state is carried along consecutive segments; their
  // ends are their joints (compute_skeleton) and follow them.
  std::vector<char> outside;
  for (auto& b : skeleton.bones) {
    auto& pl = b.polyline;
    if (pl.size() < 3) continue;
    outside.assign(pl.size(), 0);
    // Winding number along the polyline: a segment's crossings change it by
    // their signed count, w(b) = w(a) - winding(a -> b).
    bool on_surface = false;
    int w = index.winding(pl[1], &on_surface);
    outside[1] = on_surface || w <= 0;
    for (std::size_t i = 2; i + 1 < pl.size(); ++i) {
      const SurfaceIndex::Crossings c = index.crossings(pl[i - 1], pl[i]);
      if (c.degenerate || on_surface) {
        w = index.winding(pl[i], &on_surface);
      } else {
        w -= c.winding;
      }
      outside[i] = on_surface || w <= 0;
    }
    for (std::size_t i = 1; i + 1 < pl.size(); ++i) {
      if (!outside[i]) continue;
      if (move_inside(pl[i]))
        ++repair.points_moved;
      else
        ++repair.unresolved;
    }
    for (std::size_t i : {std::size_t{0}, pl.size() - 1})
      for (int j : {b.from, b.to})
        if (j >= 0 && j < static_cast<int>(old_position.size()) && pl[i] == old_position[j]) {
          pl[i] = skeleton.joints[j].position;
          break;
        }
  }
  return repair;
}

}  // namespace reeb::skeleton
