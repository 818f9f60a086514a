// GCC 12 reports a false -Wmaybe-uninitialized inside OpenMesh::add_vertex when inlined here.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <catch2/catch.hpp>

#include <array>
#include <map>
#include <random>

#include "reeb/mesh/errors.h"
#include "reeb/morse/morse.h"
#include "test_support.h"

using namespace reeb;
using namespace reeb::morse;

namespace {

// Closed surface of genus g: the boundary of a one-voxel-thick plate of
// (3g+1) x 3 voxels with g one-voxel holes, every voxel face split into
// s x s quads (2 triangles each). Manifold (no two voxels touch only along an edge).
Mesh voxel_plate(int g, int s) {
  const int W = 3 * g + 1, H = 3, D = 1;
  auto solid = [&](int x, int y, int z) {
    if (x < 0 || y < 0 || z < 0 || x >= W || y >= H || z >= D) return false;
    return !(y == 1 && x % 3 == 2);  // holes at x = 2, 5, 8, ...
  };
  Mesh m;
  std::map<std::array<int, 3>, VertexHandle> ids;
  auto vertex = [&](std::array<int, 3> p) {  // p in units of 1/s
    auto it = ids.find(p);
    if (it != ids.end()) return it->second;
    return ids[p] = m.add_vertex(Vec3(p[0], p[1], p[2]) / s);
  };
  for (int x = 0; x < W; ++x)
    for (int y = 0; y < H; ++y)
      for (int z = 0; z < D; ++z) {
        if (!solid(x, y, z)) continue;
        for (int axis = 0; axis < 3; ++axis)
          for (int dir = -1; dir <= 1; dir += 2) {
            std::array<int, 3> n{x, y, z};
            n[axis] += dir;
            if (solid(n[0], n[1], n[2])) continue;
            const int u = (axis + 1) % 3, w = (axis + 2) % 3;
            std::array<int, 3> base{x * s, y * s, z * s};
            if (dir > 0) base[axis] += s;
            for (int i = 0; i < s; ++i)
              for (int j = 0; j < s; ++j) {
                auto corner = [&](int di, int dj) {
                  std::array<int, 3> p = base;
                  p[u] += i + di;
                  p[w] += j + dj;
                  return vertex(p);
                };
                VertexHandle a = corner(0, 0), b = corner(1, 0), c = corner(1, 1), d = corner(0, 1);
                // (u, w, axis) is right-handed: ccw seen from +axis.
                if (dir > 0) {
                  m.add_face(a, b, c);
                  m.add_face(a, c, d);
                } else {
                  m.add_face(a, c, b);
                  m.add_face(a, d, c);
                }
              }
          }
      }
  return m;
}

int euler(const Mesh& m) {
  return static_cast<int>(m.n_vertices()) - static_cast<int>(m.n_edges()) + static_cast<int>(m.n_faces());
}

}  // namespace

TEST_CASE("morse: voxel plates are closed manifolds of genus g", "[morse]") {
  for (int g = 0; g <= 3; ++g) {
    Mesh m = voxel_plate(g, 2);
    for (auto h : m.halfedges()) REQUIRE_FALSE(m.is_boundary(h));
    CHECK(euler(m) == 2 - 2 * g);
  }
}

TEST_CASE("morse: height function on a torus has 1 minimum, 2 saddles, 1 maximum", "[morse]") {
  Mesh m = test::torus(2.0, 0.7, 48, 24);
  std::vector<double> f(m.n_vertices());
  for (auto v : m.vertices()) f[v.idx()] = m.point(v)[0] + 1e-3 * m.point(v)[1];  // standing torus, axis z, height x
  const CriticalPoints cp = classify_critical(m, f);
  CHECK(cp.minima == 1);
  CHECK(cp.saddles == 2);
  CHECK(cp.maxima == 1);
  int saddle_vertices = 0;
  for (auto t : cp.type) saddle_vertices += t == CriticalType::saddle;
  CHECK(saddle_vertices == 2);
}

TEST_CASE("morse: Morse-Euler holds for random injective functions on genus-g surfaces", "[morse]") {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> uni(0, 1);
  std::vector<Mesh> meshes;
  for (int g = 0; g <= 4; ++g) meshes.push_back(voxel_plate(g, 2));
  meshes.push_back(test::torus(2.0, 0.5, 20, 12));
  meshes.push_back(test::icosphere(2));
  meshes.push_back(test::tetrahedron());
  for (const Mesh& m : meshes) {
    const int chi = euler(m);
    for (int trial = 0; trial < 20; ++trial) {
      std::vector<double> f(m.n_vertices());
      // Every third trial: heavy ties (values in {0,1,2}), resolved by vertex index.
      for (auto& x : f) x = trial % 3 == 0 ? std::floor(3 * uni(rng)) : uni(rng);
      const CriticalPoints cp = classify_critical(m, f);
      INFO("chi " << chi << " trial " << trial);
      CHECK(cp.minima - cp.saddles + cp.maxima == chi);
      CHECK(cp.minima >= 1);
      CHECK(cp.maxima >= 1);
    }
  }
}

TEST_CASE("morse: a monkey saddle has multiplicity 2", "[morse]") {
  // Centre vertex with 6 neighbours alternately up and down: lower link has 3 components.
  Mesh m;
  std::vector<VertexHandle> ring;
  auto c = m.add_vertex(Vec3(0, 0, 0));
  for (int i = 0; i < 6; ++i) ring.push_back(m.add_vertex(Vec3(std::cos(i * M_PI / 3), std::sin(i * M_PI / 3), 0)));
  for (int i = 0; i < 6; ++i) m.add_face(c, ring[i], ring[(i + 1) % 6]);
  std::vector<double> f{0, 1, -1, 1, -1, 1, -1};
  const CriticalPoints cp = classify_critical(m, f);
  CHECK(cp.type[0] == CriticalType::saddle);
  CHECK(cp.multiplicity[0] == 2);
}

TEST_CASE("morse: open grid boundary rules keep Morse-Euler with boundary", "[morse]") {
  Mesh m = test::grid(12, 9);  // a disk, χ = 1
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> uni(0, 1);
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<double> f(m.n_vertices());
    for (auto& x : f) x = uni(rng);
    const CriticalPoints cp = classify_critical(m, f);
    int boundary_maxima = 0;
    for (auto v : m.vertices())
      if (m.is_boundary(v) && cp.type[v.idx()] == CriticalType::maximum) ++boundary_maxima;
    CHECK(cp.minima - cp.saddles + (cp.maxima - boundary_maxima) == 1);
  }
}

TEST_CASE("morse: classify_critical rejects bad input", "[morse]") {
  Mesh m = test::tetrahedron();
  CHECK_THROWS_AS(classify_critical(m, std::vector<double>(3, 0.0)), InvalidInputError);
  std::vector<double> f(m.n_vertices(), 0.0);
  f[1] = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_AS(classify_critical(m, f), InvalidInputError);
}
