#pragma once
// Independent checks of generated surfaces, written against the raw face
// list (not OpenMesh's connectivity), so they can disagree with the generator.

#include <algorithm>
#include <array>
#include <cstdint>
#include <numeric>
#include <string>
#include <vector>

#include "reeb/mesh/mesh.h"

namespace reeb::test {

struct SurfaceFacts {
  long vertices = 0, edges = 0, faces = 0;
  int components = 0;           ///< through shared edges
  bool closed_manifold = true;  ///< every edge in exactly two faces, with opposite directions
  bool vertex_links_ok = true;  ///< the link of every vertex is one cycle
  long degenerate = 0;          ///< faces with 2 area <= 1e-12 * longest edge^2
  long euler = 0;
  std::string problem;
};

inline std::vector<std::array<int, 3>> face_list(const Mesh& mesh) {
  std::vector<std::array<int, 3>> faces;
  for (auto fh : mesh.faces()) {
    std::array<int, 3> f{};
    int k = 0;
    for (auto vh : mesh.fv_range(fh)) f[k++] = vh.idx();
    faces.push_back(f);
  }
  return faces;
}

/// Edge-connected components of the faces, where two faces sharing an edge
/// are joined only when their labels agree (all faces when `label` is empty);
/// returns the count and the component of each face.
inline int face_patches(const std::vector<std::array<int, 3>>& faces, const std::vector<int>& label,
                        std::vector<int>& comp) {
  std::vector<std::pair<std::uint64_t, int>> edges;  // (undirected edge key, face)
  edges.reserve(faces.size() * 3);
  for (int f = 0; f < static_cast<int>(faces.size()); ++f)
    for (int k = 0; k < 3; ++k) {
      std::uint64_t a = static_cast<std::uint64_t>(faces[f][k]), b = static_cast<std::uint64_t>(faces[f][(k + 1) % 3]);
      edges.push_back({std::min(a, b) << 32 | std::max(a, b), f});
    }
  std::sort(edges.begin(), edges.end());
  std::vector<int> parent(faces.size());
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  for (std::size_t i = 1; i < edges.size(); ++i)
    if (edges[i].first == edges[i - 1].first) {
      int f = edges[i - 1].second, g = edges[i].second;
      if (label.empty() || label[f] == label[g]) parent[find(f)] = find(g);
    }
  comp.assign(faces.size(), -1);
  std::vector<int> id(faces.size(), -1);
  int count = 0;
  for (std::size_t f = 0; f < faces.size(); ++f) {
    int r = find(static_cast<int>(f));
    if (id[r] < 0) id[r] = count++;
    comp[f] = id[r];
  }
  return count;
}

inline SurfaceFacts surface_facts(const Mesh& mesh) {
  SurfaceFacts s;
  auto faces = face_list(mesh);
  s.vertices = static_cast<long>(mesh.n_vertices());
  s.faces = static_cast<long>(faces.size());
  // directed edges: each exactly once, each with its opposite
  std::vector<std::uint64_t> directed;
  directed.reserve(faces.size() * 3);
  for (const auto& f : faces)
    for (int k = 0; k < 3; ++k)
      directed.push_back(static_cast<std::uint64_t>(f[k]) << 32 | static_cast<std::uint64_t>(f[(k + 1) % 3]));
  std::sort(directed.begin(), directed.end());
  for (std::size_t i = 0; i < directed.size(); ++i) {
    std::uint64_t e = directed[i];
    if (i > 0 && directed[i - 1] == e) {
      s.closed_manifold = false;
      s.problem = "directed edge used twice";
    }
    std::uint64_t opp = (e & 0xffffffffULL) << 32 | e >> 32;
    if (!std::binary_search(directed.begin(), directed.end(), opp)) {
      s.closed_manifold = false;
      s.problem = "edge without an opposite";
    }
    if ((e >> 32) < (e & 0xffffffffULL)) ++s.edges;
  }
  // vertex links: the edges opposite each vertex must form one cycle
  const std::size_t nv = mesh.n_vertices();
  std::vector<int> start(nv + 1, 0);
  for (const auto& f : faces)
    for (int k = 0; k < 3; ++k) ++start[f[k] + 1];
  for (std::size_t v = 0; v < nv; ++v) start[v + 1] += start[v];
  std::vector<std::pair<int, int>> link(start[nv]);
  std::vector<int> fill(start.begin(), start.end() - 1);
  for (const auto& f : faces)
    for (int k = 0; k < 3; ++k) link[fill[f[k]]++] = {f[(k + 1) % 3], f[(k + 2) % 3]};
  for (std::size_t v = 0; v < nv; ++v) {
    auto first = link.begin() + start[v], last = link.begin() + start[v + 1];
    std::size_t n = static_cast<std::size_t>(last - first);
    if (n < 3) {
      s.vertex_links_ok = false;
      s.problem = "vertex with fewer than 3 faces";
      continue;
    }
    std::sort(first, last);
    int cur = first->first;
    std::size_t steps = 0;
    do {
      auto it = std::lower_bound(first, last, std::make_pair(cur, -1));
      if (it == last || it->first != cur || (it + 1 != last && (it + 1)->first == cur)) {
        steps = n + 1;  // missing or branching link vertex
        break;
      }
      cur = it->second;
      ++steps;
    } while (cur != first->first && steps <= n);
    if (steps != n) {
      s.vertex_links_ok = false;
      s.problem = "vertex link is not one cycle";
    }
  }
  for (const auto& f : faces) {
    Vec3 a = mesh.point(VertexHandle(f[0])), b = mesh.point(VertexHandle(f[1])), c = mesh.point(VertexHandle(f[2]));
    double area2 = OpenMesh::cross(b - a, c - a).norm();
    double longest = std::max({(b - a).sqrnorm(), (c - b).sqrnorm(), (a - c).sqrnorm()});
    if (area2 <= 1e-12 * longest) ++s.degenerate;
  }
  std::vector<int> comp;
  s.components = face_patches(faces, {}, comp);
  s.euler = s.vertices - s.edges + s.faces;
  return s;
}

}  // namespace reeb::test
