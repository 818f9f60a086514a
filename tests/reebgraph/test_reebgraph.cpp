#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>

#include "reeb/mesh/attributes.h"
#include "reeb/mesh/errors.h"
#include "reeb/mesh/io.h"
#include "reeb/morse/morse.h"
#include "reeb/reebgraph/reeb_graph.h"
#include "reeb_test_util.h"
#include "test_support.h"

using namespace reeb;
using namespace reeb::reebgraph;

namespace {

int genus_of(const Mesh& m) {
  // closed, connected: chi = V - E + F = 2 - 2g
  const int chi = int(m.n_vertices()) - int(m.n_edges()) + int(m.n_faces());
  return (2 - chi) / 2;
}

bool close_rel(double a, double b, double tol = 1e-9) {
  return std::abs(a - b) <= tol * std::max({1.0, std::abs(a), std::abs(b)});
}

// Item 1: structure of the graph.
void check_structure(const Mesh& mesh, const std::vector<double>& f, const ReebGraph& g) {
  const int nv = int(mesh.n_vertices());
  REQUIRE(int(g.vertex_arc.size()) == nv);
  std::vector<int> seen(nv, 0);
  for (auto& a : g.arcs) {
    REQUIRE(a.from >= 0);
    REQUIRE(a.to >= 0);
    const auto rank = test::sweep_rank(f);
    int prev = g.nodes[a.from].vertex;
    for (int v : a.vertices) {
      CHECK(rank[v] > rank[prev]);
      CHECK(g.vertex_arc[v] == a.id);
      ++seen[v];
      prev = v;
    }
    CHECK(rank[g.nodes[a.to].vertex] >= rank[prev]);
  }
  for (auto& n : g.nodes) {
    ++seen[n.vertex];
    const bool ext = n.type == NodeType::minimum || n.type == NodeType::maximum;
    CHECK(int(n.arcs.size()) == (ext ? 1 : 3));
    int below = 0;
    for (int a : n.arcs) below += g.arcs[a].to == n.id;
    if (n.type == NodeType::minimum) CHECK(below == 0);
    if (n.type == NodeType::maximum) CHECK(below == 1);
    if (n.type == NodeType::merge_saddle) CHECK(below == 2);
    if (n.type == NodeType::split_saddle) CHECK(below == 1);
  }
  // Every vertex in exactly one arc or node (unfolded saddles: several nodes at one vertex).
  for (int v = 0; v < nv; ++v) {
    const bool regular = g.vertex_arc[v] >= 0;
    CHECK(regular != (g.vertex_node[v] >= 0));
    if (regular) CHECK(seen[v] == 1);
  }
}

// Item 2: everything against the brute-force oracle.
void check_oracle(const Mesh& mesh, const std::vector<double>& f, const ReebGraph& g,
                  const std::vector<const std::vector<double>*>& fields) {
  const auto o = test::run_oracle(mesh, f, fields);
  const int nv = int(mesh.n_vertices());
  std::map<int, int> o2s, s2o;
  int bad_size = 0, bad_sum = 0, bad_arc = 0, bad_extract = 0;
  for (int v = 0; v < nv; ++v) {
    const auto& c = o.contour[v];
    if (g.contour_size[v] != int(c.vertices.size())) ++bad_size;
    const Vec3 bary = c.perimeter > 0 ? c.weighted_mid / (2 * c.perimeter) : mesh.point(VertexHandle(v));
    bool ok = close_rel(g.contour_perimeter[v], c.perimeter);
    for (int q = 0; q < 3; ++q) ok = ok && close_rel(g.contour_barycenter[v][q], bary[q]);
    for (std::size_t k = 0; k < fields.size(); ++k) ok = ok && close_rel(g.contour_field_sum[k][v], c.field_sum[k]);
    if (!ok) ++bad_sum;
    // Arc partition up to renaming.
    const bool o_regular = o.arc_label[v] >= 0;
    if (o_regular != (g.vertex_arc[v] >= 0)) {
      ++bad_arc;
    } else if (o_regular) {
      const int a = o.arc_label[v], b = g.vertex_arc[v];
      if ((o2s.count(a) && o2s[a] != b) || (s2o.count(b) && s2o[b] != a)) ++bad_arc;
      o2s[a] = b;
      s2o[b] = a;
    }
    // extract_contour gives the same vertices and polygon edges.
    const auto e = extract_contour(mesh, f, VertexHandle(v));
    std::multiset<std::pair<int, int>> edges;
    for (auto& ed : e.edges) edges.insert({std::min(ed[0], ed[1]), std::max(ed[0], ed[1])});
    if (e.vertices != c.vertices || edges != c.edges) ++bad_extract;
  }
  CHECK(bad_size == 0);
  CHECK(bad_sum == 0);
  CHECK(bad_arc == 0);
  CHECK(bad_extract == 0);
}

// Item 3: contour polygons are closed, through v; figure eight at simple saddles.
void check_polygons(const Mesh& mesh, const std::vector<double>& f, const ReebGraph& g) {
  int bad = 0, eights = 0;
  for (auto vh : mesh.vertices()) {
    const int v = vh.idx();
    const auto c = extract_contour(mesh, f, vh);
    std::map<int, int> degree;
    for (auto& e : c.edges) {
      ++degree[e[0]];
      ++degree[e[1]];
    }
    for (auto& p : degree)
      if (p.second % 2) ++bad;
    if (!std::binary_search(c.vertices.begin(), c.vertices.end(), v)) ++bad;
    if (!c.edges.empty() && degree[v] < 2) ++bad;
    if (g.vertex_node[v] >= 0) {
      const auto& n = g.nodes[g.vertex_node[v]];
      // A simple saddle (one node at v): v has degree 4 in its contour.
      int nodes_here = 0;
      for (auto& m : g.nodes) nodes_here += m.vertex == v;
      if ((n.type == NodeType::split_saddle || n.type == NodeType::merge_saddle) && nodes_here == 1) {
        if (degree[v] != 4) ++bad;
        ++eights;
      }
    }
    // Connected: every polygon edge reachable from v.
    if (!c.edges.empty()) {
      std::map<int, std::vector<int>> adj;
      for (auto& e : c.edges) {
        adj[e[0]].push_back(e[1]);
        adj[e[1]].push_back(e[0]);
      }
      std::set<int> reach = {v};
      std::vector<int> st = {v};
      while (!st.empty()) {
        int x = st.back();
        st.pop_back();
        for (int y : adj[x])
          if (reach.insert(y).second) st.push_back(y);
      }
      if (reach.size() != adj.size()) ++bad;
    }
  }
  CHECK(bad == 0);
  (void)eights;
}

// Item 4: chart Euler characteristics (faces as a surface: a pinch vertex
// counts once per fan). Returns the number of charts whose Euler
// characteristic differs from 1 (disk) / 0 (annulus) / 2 (a whole sphere).
std::pair<int, int> chart_failures(const Mesh& mesh, const ReebGraph& g) {
  std::vector<std::vector<int>> faces(g.arcs.size());
  for (std::size_t fi = 0; fi < g.face_chart.size(); ++fi) {
    REQUIRE(g.face_chart[fi] >= 0);
    faces[g.face_chart[fi]].push_back(int(fi));
  }
  int bad = 0;
  for (auto& a : g.arcs) {
    const bool from_min = g.nodes[a.from].type == NodeType::minimum;
    const bool to_max = g.nodes[a.to].type == NodeType::maximum;
    CHECK((a.chart == ChartType::disk) == (from_min || to_max));
    const int chi = test::surface_euler_of_faces(mesh, faces[a.id]);
    int expected = a.chart == ChartType::disk ? 1 : 0;
    if (from_min && to_max) expected = 2;  // the whole sphere
    if (chi != expected) {
      ++bad;
      UNSCOPED_INFO("arc " << a.id << " " << to_string(g.nodes[a.from].type) << "->" << to_string(g.nodes[a.to].type) << " faces " << faces[a.id].size() << " chi " << chi);
    }
  }
  return {bad, int(g.arcs.size())};
}

// Charts are only exact when every arc's band is thicker than the triangles
// crossing it (see docs/reebgraph.md); strict on clean inputs, counted elsewhere.
int g_chart_bad = 0, g_chart_total = 0;
void check_charts(const Mesh& mesh, const ReebGraph& g, bool strict) {
  auto [bad, total] = chart_failures(mesh, g);
  if (strict) CHECK(bad == 0);
  else if (bad) WARN("charts: " << bad << " of " << total << " arcs with a band thinner than a triangle (wrong Euler characteristic)");
  g_chart_bad += bad;
  g_chart_total += total;
}

void check_all(Mesh& mesh, const std::vector<double>& f, bool oracle, int genus, bool strict_charts = false) {
  std::vector<double> x(mesh.n_vertices());
  for (auto v : mesh.vertices()) x[v.idx()] = std::sin(3 * mesh.point(v)[0]) + mesh.point(v)[1];
  ReebParams params;
  params.fields = {&x};
  const auto g = compute_reeb_graph(mesh, f, params);
  CHECK(g.loops() == genus);
  check_structure(mesh, f, g);
  check_charts(mesh, g, strict_charts);
  if (oracle) {
    check_oracle(mesh, f, g, params.fields);
    check_polygons(mesh, f, g);
  }
}

}  // namespace

TEST_CASE("reebgraph: tiny meshes", "[reebgraph]") {
  {
    Mesh m = test::tetrahedron();
    check_all(m, test::random_height(m, 1), true, 0, true);
  }
  {
    Mesh m = test::cube();
    for (unsigned s = 0; s < 10; ++s) check_all(m, test::random_permutation(m, s), true, 0, true);
  }
  {
    Mesh m = test::icosphere(2);
    auto f = test::random_height(m, 3);
    const auto g = compute_reeb_graph(m, f);
    CHECK(g.nodes.size() == 2);
    CHECK(g.arcs.size() == 1);
    CHECK(g.components == 1);
    check_all(m, f, true, 0, true);
  }
}

TEST_CASE("reebgraph: charts on smooth surfaces are disks and annuli", "[reebgraph]") {
  Mesh s = test::icosphere(3);
  for (unsigned k = 0; k < 5; ++k) check_all(s, test::random_height(s, k), false, 0, true);
  // Not strict: near a saddle the band of an arc can be thinner than one
  // triangle (docs/reebgraph.md); the count is reported as a warning.
  Mesh t = test::torus(2.0, 0.7, 64, 24);
  for (unsigned k = 0; k < 5; ++k) check_all(t, test::random_height(t, k), false, 1, false);
}

TEST_CASE("reebgraph: torus height function", "[reebgraph]") {
  Mesh m = test::torus(2.0, 0.7, 24, 12);
  // Standing torus: height along x gives min, 2 saddles, max.
  std::vector<double> f(m.n_vertices());
  for (auto v : m.vertices()) f[v.idx()] = m.point(v)[0] + 1e-3 * m.point(v)[2] + 1e-6 * m.point(v)[1];
  const auto g = compute_reeb_graph(m, f);
  CHECK(g.loops() == 1);
  int mins = 0, maxs = 0, splits = 0, merges = 0;
  for (auto& n : g.nodes) {
    mins += n.type == NodeType::minimum;
    maxs += n.type == NodeType::maximum;
    splits += n.type == NodeType::split_saddle;
    merges += n.type == NodeType::merge_saddle;
  }
  CHECK(mins == 1);
  CHECK(maxs == 1);
  CHECK(splits == 1);
  CHECK(merges == 1);
  check_all(m, f, true, 1, true);
}

TEST_CASE("reebgraph: oracle on random permutations (degenerate saddles)", "[reebgraph]") {
  for (int genus = 0; genus <= 2; ++genus) {
    Mesh m = test::genus_plate(genus, 1, 0.1, 7);
    REQUIRE(genus_of(m) == genus);
    for (unsigned s = 0; s < 4; ++s) check_all(m, test::random_permutation(m, 100 + s), true, genus);
  }
  Mesh t = test::torus(2.0, 0.7, 10, 6);
  for (unsigned s = 0; s < 6; ++s) check_all(t, test::random_permutation(t, s), true, 1);
}

TEST_CASE("reebgraph: oracle on generated surfaces of genus 0..4, height functions", "[reebgraph]") {
  for (int genus = 0; genus <= 4; ++genus) {
    Mesh m = test::genus_plate(genus, 2, 0.15, 11 + genus);
    REQUIRE(genus_of(m) == genus);
    for (unsigned s = 0; s < 2; ++s) check_all(m, test::random_height(m, 50 + s), true, genus);
  }
}

TEST_CASE("reebgraph: loops = genus 0..10 (generated)", "[reebgraph]") {
  for (int genus = 0; genus <= 10; ++genus) {
    Mesh m = test::genus_plate(genus, 3, 0.2, 3 + genus);
    REQUIRE(genus_of(m) == genus);
    check_all(m, test::random_height(m, genus), false, genus);
    check_all(m, test::random_permutation(m, genus), false, genus);
  }
}

TEST_CASE("reebgraph: several components", "[reebgraph]") {
  Mesh m = test::sphere_and_torus();
  auto f = test::random_height(m, 5);
  const auto g = compute_reeb_graph(m, f);
  CHECK(g.components == 2);
  CHECK(g.loops() == 1);
  check_all(m, f, true, 1, true);
}

TEST_CASE("reebgraph: properties and bad input", "[reebgraph]") {
  Mesh m = test::icosphere(1);
  auto f = test::random_height(m, 2);
  compute_reeb_graph(m, f);
  CHECK(has(m, attr::reeb_arc));
  CHECK(has(m, attr::reeb_node));
  CHECK(has(m, attr::reeb_chart));
  CHECK_THROWS_AS(compute_reeb_graph(m), MissingAttributeError);
  auto mf = publish(m, attr::morse_f);
  for (auto v : m.vertices()) mf[v] = f[v.idx()];
  CHECK(compute_reeb_graph(m).nodes.size() == 2);

  std::vector<double> shorter(f.begin(), f.end() - 1);
  CHECK_THROWS_AS(compute_reeb_graph(m, shorter), InvalidInputError);
  auto nan = f;
  nan[3] = std::nan("");
  CHECK_THROWS_AS(compute_reeb_graph(m, nan), InvalidInputError);
  Mesh grid = test::grid(4, 4);
  CHECK_THROWS_AS(compute_reeb_graph(grid, test::random_height(grid, 1)), InvalidInputError);
  std::vector<double> bad_field(3, 0.0);
  ReebParams p;
  p.fields = {&bad_field};
  CHECK_THROWS_AS(compute_reeb_graph(m, f, p), InvalidInputError);
  CHECK_THROWS_AS(extract_contour(m, shorter, VertexHandle(0)), InvalidInputError);
}

TEST_CASE("reebgraph: real meshes, loops = genus, oracle on the CGAL hand", "[reebgraph]") {
  REEB_REQUIRE_SHARED_DATA(data);
  const std::map<std::string, int> genus = {{"hand", 0}, {"eight", 2}, {"elk", 1}, {"knot1", 1},
                                            {"double-torus-example", 2}, {"dino", 0}, {"cactus", 0},
                                            {"homer", 0}, {"spool", -1}};
  for (auto& [name, gexp] : genus) {
    Mesh m = load_mesh(data + "/cgal/" + name + ".off");
    auto f = test::flood(m, test::random_height(m, 9));
    const int gg = genus_of(m);
    if (gexp >= 0) CHECK(gg == gexp);
    INFO(name);
    check_all(m, f, name == "hand", gg);
  }
}

TEST_CASE("reebgraph: every closed mesh of ../shared/data (psb)", "[reebgraph][slow]") {
  REEB_REQUIRE_SHARED_DATA(data);
  for (auto& entry : std::filesystem::directory_iterator(data + "/psb/off")) {
    Mesh m = load_mesh(entry.path().string());
    INFO(entry.path().string());
    auto f = test::random_height(m, 4);
    const auto g = compute_reeb_graph(m, f);
    // components may be > 1: loops = sum of genera = (2 c - chi) / 2
    const int chi = int(m.n_vertices()) - int(m.n_edges()) + int(m.n_faces());
    CHECK(g.loops() == (2 * g.components - chi) / 2);
    check_structure(m, f, g);
    check_charts(m, g, false);
  }
}

TEST_CASE("reebgraph: oracle on ~5k vertices", "[reebgraph][slow]") {
  Mesh m = test::genus_plate(3, 8, 0.2, 5);
  INFO(m.n_vertices());
  check_all(m, test::random_height(m, 77), true, 3);
  check_all(m, test::random_permutation(m, 77), true, 3);
}

TEST_CASE("reebgraph: Morse function of the morse module on the CGAL meshes", "[reebgraph][slow]") {
  REEB_REQUIRE_SHARED_DATA(data);
  int bad = 0, total = 0;
  for (const char* name : {"hand", "eight", "elk", "knot1", "double-torus-example", "dino", "cactus", "homer", "spool"}) {
    Mesh m = load_mesh(data + "/cgal/" + name + ".off");
    INFO(name);
    const auto morse = reeb::morse::compute_morse_function(m);
    const auto g = compute_reeb_graph(m, morse.f);
    const int chi = int(m.n_vertices()) - int(m.n_edges()) + int(m.n_faces());
    CHECK(g.loops() == (2 * g.components - chi) / 2);
    check_structure(m, morse.f, g);
    auto [b, t] = chart_failures(m, g);
    bad += b;
    total += t;
    WARN(name << ": " << g.nodes.size() << " nodes, " << g.arcs.size() << " arcs, loops " << g.loops()
              << ", charts with the wrong Euler characteristic: " << b << " of " << t);
  }
  WARN("CGAL meshes, morse f: charts with the wrong Euler characteristic: " << bad << " of " << total);
}
