// OpenMesh::PropertyT<Vec3d>::push_back value-initializes a VectorT that has no
// constructor; GCC flags it once add_vertex is inlined here.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"

#include "reeb_test_util.h"
#include "test_support.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <queue>
#include <stdexcept>
#include <tuple>

namespace reeb::test {

Mesh genus_plate(int g, int s, double jitter, unsigned seed) {
  // Plate of (3g + 2) x 3 voxels (one layer); holes at x = 3i + 2, y = 1.
  const int nx = 3 * std::max(g, 0) + 2 + (g == 0 ? 1 : 0), ny = 3;
  auto filled = [&](int x, int y, int z) {
    if (x < 0 || y < 0 || z != 0 || x >= nx || y >= ny) return false;
    if (y == 1 && x % 3 == 2 && x / 3 < g) return false;
    return true;
  };
  Mesh m;
  std::map<std::tuple<int, int, int>, VertexHandle> verts;  // in units of 1/s
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-jitter, jitter);
  auto vert = [&](int X, int Y, int Z) -> VertexHandle {
    auto key = std::make_tuple(X, Y, Z);
    auto it = verts.find(key);
    if (it != verts.end()) return it->second;
    Vec3 p(double(X) / s + u(rng) / s, double(Y) / s + u(rng) / s, double(Z) / s + u(rng) / s);
    auto vh = m.add_vertex(p);
    verts[key] = vh;
    return vh;
  };
  const int dirs[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  for (int x = 0; x < nx; ++x)
    for (int y = 0; y < ny; ++y) {
      if (!filled(x, y, 0)) continue;
      for (auto& d : dirs) {
        if (filled(x + d[0], y + d[1], d[2])) continue;
        // Face of the voxel with outward normal d; axes a, b spanning it.
        int axis = d[0] ? 0 : d[1] ? 1 : 2;
        int a = (axis + 1) % 3, b = (axis + 2) % 3;
        int base[3] = {x * s, y * s, 0};
        if (d[axis] > 0) base[axis] += s;
        for (int i = 0; i < s; ++i)
          for (int j = 0; j < s; ++j) {
            int c[4][3];
            const int off[4][2] = {{i, j}, {i + 1, j}, {i + 1, j + 1}, {i, j + 1}};
            for (int q = 0; q < 4; ++q) {
              for (int r = 0; r < 3; ++r) c[q][r] = base[r];
              c[q][a] += off[q][0];
              c[q][b] += off[q][1];
            }
            // (a, b, axis) is right-handed: a x b = axis direction. Flip for -axis.
            VertexHandle vh[4];
            for (int q = 0; q < 4; ++q) vh[q] = vert(c[q][0], c[q][1], c[q][2]);
            if (d[axis] < 0) std::swap(vh[1], vh[3]);
            m.add_face(vh[0], vh[1], vh[2]);
            m.add_face(vh[0], vh[2], vh[3]);
          }
      }
    }
  return m;
}

Mesh sphere_and_torus() {
  Mesh m = icosphere(1);
  append(m, torus(2.0, 0.5, 12, 8), Vec3(5, 0, 0));
  return m;
}

std::vector<double> random_height(const Mesh& mesh, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0, 1);
  Vec3 dir(n(rng), n(rng), n(rng));
  dir.normalize();
  std::uniform_real_distribution<double> u(0, 1e-9);
  std::vector<double> f(mesh.n_vertices());
  for (auto v : mesh.vertices()) f[v.idx()] = dot(mesh.point(v), dir) + u(rng);
  return f;
}

std::vector<double> random_permutation(const Mesh& mesh, unsigned seed) {
  std::vector<double> f(mesh.n_vertices());
  std::iota(f.begin(), f.end(), 0.0);
  std::mt19937 rng(seed);
  std::shuffle(f.begin(), f.end(), rng);
  return f;
}

std::vector<double> flood(const Mesh& mesh, const std::vector<double>& f0) {
  const int nv = static_cast<int>(mesh.n_vertices());
  std::vector<double> f(nv, -1);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> pq;
  std::vector<char> queued(nv, 0);
  int rank = 0;
  for (int s = 0; s < nv; ++s) {  // one flood per component, from its lowest vertex
    if (queued[s]) continue;
    // find the component's minimum first
    std::vector<int> comp = {s}, st = {s};
    std::vector<char> seen(nv, 0);
    seen[s] = 1;
    while (!st.empty()) {
      int x = st.back();
      st.pop_back();
      for (auto w : mesh.vv_range(VertexHandle(x)))
        if (!seen[w.idx()]) {
          seen[w.idx()] = 1;
          comp.push_back(w.idx());
          st.push_back(w.idx());
        }
    }
    int m = *std::min_element(comp.begin(), comp.end(), [&](int a, int b) { return f0[a] < f0[b]; });
    pq.push({f0[m], m});
    queued[m] = 1;
    while (!pq.empty()) {
      const int x = pq.top().second;
      pq.pop();
      f[x] = rank++;
      for (auto w : mesh.vv_range(VertexHandle(x)))
        if (!queued[w.idx()]) {
          queued[w.idx()] = 1;
          pq.push({f0[w.idx()], w.idx()});
        }
    }
  }
  for (auto& x : f) x /= nv;
  return f;
}

std::vector<int> sweep_rank(const std::vector<double>& f) {
  std::vector<int> order(f.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return f[a] < f[b] || (f[a] == f[b] && a < b); });
  std::vector<int> rank(f.size());
  for (std::size_t i = 0; i < order.size(); ++i) rank[order[i]] = static_cast<int>(i);
  return rank;
}

namespace {
struct UF {
  std::vector<int> p;
  explicit UF(int n) : p(n) { std::iota(p.begin(), p.end(), 0); }
  int find(int x) { return p[x] == x ? x : p[x] = find(p[x]); }
  void unite(int a, int b) { p[find(a)] = find(b); }
};
}  // namespace

Oracle run_oracle(const Mesh& mesh, const std::vector<double>& f,
                  const std::vector<const std::vector<double>*>& fields) {
  const int nv = static_cast<int>(mesh.n_vertices());
  const int ne = static_cast<int>(mesh.n_edges());
  const auto rank = sweep_rank(f);
  std::vector<int> order(nv);
  for (int v = 0; v < nv; ++v) order[rank[v]] = v;
  std::vector<std::array<int, 2>> ev(ne);
  for (auto e : mesh.edges()) {
    ev[e.idx()] = {mesh.to_vertex_handle(mesh.halfedge_handle(e, 0)).idx(),
                   mesh.to_vertex_handle(mesh.halfedge_handle(e, 1)).idx()};
  }
  struct FaceInfo {
    std::array<int, 3> v;
    std::array<int, 3> e;  // edge opposite... just the three edges
  };
  std::vector<FaceInfo> faces;
  for (auto fh : mesh.faces()) {
    FaceInfo fi;
    int q = 0;
    for (auto h : mesh.fh_range(fh)) {
      fi.v[q] = mesh.from_vertex_handle(h).idx();
      fi.e[q] = mesh.edge_handle(h).idx();
      ++q;
    }
    faces.push_back(fi);
  }
  // Link components (lower / upper) of every vertex, from its cyclic link.
  Oracle o;
  o.contour.resize(nv);
  o.arc_label.assign(nv, -1);
  o.lower_comps.assign(nv, 0);
  o.upper_comps.assign(nv, 0);
  for (auto vh : mesh.vertices()) {
    std::vector<int> ring;
    for (auto w : mesh.vv_range(vh)) ring.push_back(w.idx());
    const int v = vh.idx(), d = static_cast<int>(ring.size());
    int lo = 0, up = 0, nlow = 0;
    for (int i = 0; i < d; ++i) {
      const bool s = rank[ring[i]] < rank[v], sp = rank[ring[(i + d - 1) % d]] < rank[v];
      nlow += s;
      if (s && !sp) ++lo;
      if (!s && sp) ++up;
    }
    if (nlow == d) lo = 1;
    if (nlow == 0) up = 1;
    o.lower_comps[v] = lo;
    o.upper_comps[v] = up;
  }

  std::vector<int> edge_arc(ne, -1);
  int next_label = 0;
  int prev_critical = -1;
  for (int t = 0; t < nv; ++t) {
    const int v = order[t];
    auto swept = [&](int u) { return rank[u] < t; };
    UF uf(ne);
    std::vector<char> crossing(ne, 0);
    for (int e = 0; e < ne; ++e) crossing[e] = swept(ev[e][0]) != swept(ev[e][1]);
    for (auto& fi : faces) {
      int ce[3], n = 0;
      for (int q = 0; q < 3; ++q)
        if (crossing[fi.e[q]]) ce[n++] = fi.e[q];
      if (n == 2) uf.unite(ce[0], ce[1]);
      if (n != 0 && n != 2) throw std::logic_error("oracle: a face with an odd number of crossing edges");
    }
    // Fresh arc labels for the curves that come out of the previous critical vertex.
    if (prev_critical >= 0) {
      std::map<int, int> fresh;
      for (int e = 0; e < ne; ++e)
        if (crossing[e] && (ev[e][0] == prev_critical || ev[e][1] == prev_critical)) {
          const int r = uf.find(e);
          if (!fresh.count(r)) fresh[r] = next_label++;
        }
      for (int e = 0; e < ne; ++e)
        if (crossing[e] && fresh.count(uf.find(e))) edge_arc[e] = fresh[uf.find(e)];
    }
    std::set<int> roots;
    for (auto h : mesh.voh_range(VertexHandle(v))) {
      const int e = mesh.edge_handle(h).idx();
      if (crossing[e]) roots.insert(uf.find(e));
    }
    OracleContour& c = o.contour[v];
    c.field_sum.assign(fields.size(), 0.0);
    std::set<int> vs = {v};
    for (int e = 0; e < ne; ++e)
      if (crossing[e] && roots.count(uf.find(e))) vs.insert(swept(ev[e][0]) ? ev[e][1] : ev[e][0]);
    for (auto& fi : faces) {
      int ns = 0, ce = -1;
      for (int q = 0; q < 3; ++q) ns += swept(fi.v[q]);
      if (ns != 1) continue;
      for (int q = 0; q < 3; ++q)
        if (crossing[fi.e[q]]) ce = fi.e[q];
      if (!roots.count(uf.find(ce))) continue;
      int b = -1, cc = -1;
      for (int q = 0; q < 3; ++q)
        if (!swept(fi.v[q])) (b < 0 ? b : cc) = fi.v[q];
      c.edges.insert({std::min(b, cc), std::max(b, cc)});
      const Vec3 pb = mesh.point(VertexHandle(b)), pc = mesh.point(VertexHandle(cc));
      const double len = (pb - pc).norm();
      c.perimeter += len;
      c.weighted_mid += len * (pb + pc);
      for (std::size_t k = 0; k < fields.size(); ++k) c.field_sum[k] += len * ((*fields[k])[b] + (*fields[k])[cc]);
    }
    c.vertices.assign(vs.begin(), vs.end());

    const bool regular = o.lower_comps[v] == 1 && o.upper_comps[v] == 1;
    if (regular) {
      int label = -2;
      for (int e = 0; e < ne; ++e)
        if (crossing[e] && roots.count(uf.find(e))) {
          if (label == -2) label = edge_arc[e];
          if (edge_arc[e] != label) throw std::logic_error("oracle: a curve carries two arc labels");
        }
      o.arc_label[v] = label;
      for (auto h : mesh.voh_range(VertexHandle(v))) {
        const int u = mesh.to_vertex_handle(h).idx();
        if (rank[u] > t) edge_arc[mesh.edge_handle(h).idx()] = label;
      }
      prev_critical = -1;
    } else {
      prev_critical = v;
    }
  }
  return o;
}

int euler_of_faces(const Mesh& mesh, const std::vector<int>& faces) {
  std::set<int> vs, es;
  for (int fi : faces)
    for (auto h : mesh.fh_range(FaceHandle(fi))) {
      vs.insert(mesh.to_vertex_handle(h).idx());
      es.insert(mesh.edge_handle(h).idx());
    }
  return static_cast<int>(vs.size()) - static_cast<int>(es.size()) + static_cast<int>(faces.size());
}

int surface_euler_of_faces(const Mesh& mesh, const std::vector<int>& faces) {
  std::set<int> fs(faces.begin(), faces.end()), vs, es;
  for (int fi : faces)
    for (auto h : mesh.fh_range(FaceHandle(fi))) {
      vs.insert(mesh.to_vertex_handle(h).idx());
      es.insert(mesh.edge_handle(h).idx());
    }
  // A vertex counts once per fan of the set's faces around it.
  int fans = 0;
  for (int v : vs) {
    std::vector<int> ring;  // faces around v in order, 1 if in the set
    for (auto fh : mesh.vf_range(VertexHandle(v))) ring.push_back(fs.count(fh.idx()) ? 1 : 0);
    const int d = static_cast<int>(ring.size());
    int starts = 0, in = 0;
    for (int i = 0; i < d; ++i) {
      in += ring[i];
      if (ring[i] && !ring[(i + d - 1) % d]) ++starts;
    }
    fans += (in == d) ? 1 : starts;
  }
  return fans - static_cast<int>(es.size()) + static_cast<int>(faces.size());
}

}  // namespace reeb::test
