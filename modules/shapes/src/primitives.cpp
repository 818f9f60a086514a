#include "reeb/shapes/primitives.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "reeb/mesh/errors.h"

namespace reeb::shapes {

namespace {

using Tri = std::array<int, 3>;

Mesh build(const std::vector<Vec3>& pts, const std::vector<Tri>& tris) {
  Mesh m;
  m.reserve(pts.size(), 3 * tris.size() / 2 + 3, tris.size());
  std::vector<VertexHandle> vh;
  vh.reserve(pts.size());
  for (const auto& p : pts) vh.push_back(m.add_vertex(p));
  for (const auto& f : tris) m.add_face(vh[f[0]], vh[f[1]], vh[f[2]]);
  return m;
}

// Unit-sphere icosphere points and faces after `levels` subdivisions.
void icosphere_lists(int levels, std::vector<Vec3>& pts, std::vector<Tri>& tris) {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  pts = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
         {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  tris = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
          {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
          {3, 8, 9},  {4, 9, 5},  {2, 4, 11},  {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  for (auto& p : pts) p.normalize();
  for (int l = 0; l < levels; ++l) {
    std::map<std::pair<int, int>, int> mid;
    auto midpoint = [&](int a, int b) {
      auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      pts.push_back((pts[a] + pts[b]).normalized());
      return mid[key] = static_cast<int>(pts.size()) - 1;
    };
    std::vector<Tri> next;
    next.reserve(tris.size() * 4);
    for (const auto& f : tris) {
      const int a = midpoint(f[0], f[1]), b = midpoint(f[1], f[2]), c = midpoint(f[2], f[0]);
      next.push_back({f[0], a, c});
      next.push_back({f[1], b, a});
      next.push_back({f[2], c, b});
      next.push_back({a, b, c});
    }
    tris.swap(next);
  }
}

}  // namespace

Mesh tetrahedron() {
  return build({{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}}, {{0, 1, 2}, {0, 3, 1}, {0, 2, 3}, {1, 3, 2}});
}

Mesh cube() {
  std::vector<Vec3> pts;
  for (int i = 0; i < 8; ++i) pts.emplace_back(i & 1, (i >> 1) & 1, (i >> 2) & 1);
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  std::vector<Tri> tris;
  for (const auto& q : quads) {
    tris.push_back({q[0], q[1], q[2]});
    tris.push_back({q[0], q[2], q[3]});
  }
  return build(pts, tris);
}

Mesh icosphere(int levels, double radius, const Vec3& center) {
  if (levels < 0 || levels > 10) throw InvalidInputError("icosphere: levels must be in 0..10, got " + std::to_string(levels));
  std::vector<Vec3> pts;
  std::vector<Tri> tris;
  icosphere_lists(levels, pts, tris);
  for (auto& p : pts) p = center + radius * p;
  return build(pts, tris);
}

Mesh uv_torus(double R, double r, int nu, int nv) {
  if (nu < 3 || nv < 3) throw InvalidInputError("uv_torus: nu and nv must be at least 3");
  std::vector<Vec3> pts;
  pts.reserve(std::size_t(nu) * nv);
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      const double u = 2 * M_PI * i / nu, v = 2 * M_PI * j / nv;
      pts.emplace_back((R + r * std::cos(v)) * std::cos(u), (R + r * std::cos(v)) * std::sin(u), r * std::sin(v));
    }
  auto id = [&](int i, int j) { return ((i + nu) % nu) * nv + (j + nv) % nv; };
  std::vector<Tri> tris;
  tris.reserve(2 * std::size_t(nu) * nv);
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      tris.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      tris.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return build(pts, tris);
}

Mesh grid(int nx, int ny, double w, double h, double skew) {
  if (nx < 2 || ny < 2) throw InvalidInputError("grid: nx and ny must be at least 2");
  std::vector<Vec3> pts;
  pts.reserve(std::size_t(nx) * ny);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) pts.emplace_back(w * (i + (j % 2) * skew) / (nx - 1), h * j / (ny - 1), 0);
  std::vector<Tri> tris;
  tris.reserve(2 * std::size_t(nx - 1) * (ny - 1));
  for (int j = 0; j + 1 < ny; ++j)
    for (int i = 0; i + 1 < nx; ++i) {
      const int a = j * nx + i, b = j * nx + i + 1, c = (j + 1) * nx + i + 1, d = (j + 1) * nx + i;
      tris.push_back({a, b, c});
      tris.push_back({a, c, d});
    }
  return build(pts, tris);
}

Mesh star_sphere(int levels, int arms) {
  std::vector<Vec3> pts;
  std::vector<Tri> tris;
  icosphere_lists(levels, pts, tris);
  std::vector<Vec3> dirs;
  for (int k = 0; k < arms; ++k) {  // spiral directions
    const double z = 1 - 2 * (k + 0.5) / arms, r = std::sqrt(1 - z * z), phi = k * 2.399963;
    dirs.emplace_back(r * std::cos(phi), r * std::sin(phi), z);
  }
  for (auto& p : pts) {
    double s = 1;
    for (const auto& d : dirs) s += 1.5 * std::pow(std::max(0.0, p | d), 12);
    p *= s;
  }
  return build(pts, tris);
}

}  // namespace reeb::shapes
