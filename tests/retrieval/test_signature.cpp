// Reeb patterns and structural signatures, stretching signatures (eq. 7.1),
// blob serialisation, and the partial similarity of §7.4 on hand-made dual graphs.
#include <catch2/catch.hpp>

#include <algorithm>

#include <cmath>

#include "reeb/mesh/attributes.h"
#include "reeb/mesh/errors.h"
#include "reeb/retrieval/index.h"
#include "reeb/retrieval/signature.h"
#include "reeb/retrieval/similarity.h"
#include "test_support.h"

using namespace reeb;
using namespace reeb::retrieval;
using reebgraph::ChartType;

namespace {

// A dual graph from (from, to, type) triples; node f = node index / 100.
ShapeSignature make_graph(int nodes, const std::vector<std::array<int, 3>>& arcs, int samples = 4) {
  ShapeSignature s;
  s.samples = samples;
  for (int i = 0; i < nodes; ++i) s.node_f.push_back(i / 100.0);
  std::vector<int> degree(static_cast<std::size_t>(nodes), 0);
  for (auto& a : arcs) {
    ++degree[static_cast<std::size_t>(a[0])];
    ++degree[static_cast<std::size_t>(a[1])];
  }
  for (std::size_t i = 0; i < arcs.size(); ++i) {
    ChartSignature c;
    c.from = arcs[i][0];
    c.to = arcs[i][1];
    c.type = arcs[i][2] ? ChartType::disk : ChartType::annulus;
    c.from_extremum = degree[static_cast<std::size_t>(c.from)] == 1;
    c.to_extremum = degree[static_cast<std::size_t>(c.to)] == 1;
    for (int k = 0; k < samples; ++k) c.stretch.push_back(static_cast<float>(1.0 + 0.1 * static_cast<double>(i) + 0.05 * k));
    s.charts.push_back(c);
  }
  s.adjacency.assign(arcs.size(), {});
  for (std::size_t i = 0; i < arcs.size(); ++i)
    for (std::size_t j = 0; j < arcs.size(); ++j)
      if (i != j && (arcs[i][0] == arcs[j][0] || arcs[i][0] == arcs[j][1] || arcs[i][1] == arcs[j][0] ||
                     arcs[i][1] == arcs[j][1]))
        s.adjacency[i].push_back(static_cast<int>(j));
  s.patterns = find_patterns(s.charts, s.node_f);
  return s;
}

constexpr int D = 1, A = 0;

}  // namespace

TEST_CASE("Reeb patterns and structural signatures on hand-made graphs (eq. 7.3)", "[retrieval][signature]") {
  // min 0 -> split 1; 1 -> max 3 (disk); 1 -> split 2 (annulus); 2 -> max 4, 5 (disks).
  auto s = make_graph(6, {{0, 1, D}, {1, 2, A}, {1, 3, D}, {2, 4, D}, {2, 5, D}});
  REQUIRE(s.patterns.size() == 1);
  CHECK(s.patterns[0].root == 1);
  CHECK(s.patterns[0].charts == std::vector<int>{1, 3, 4});
  CHECK(s.patterns[0].n_disk == 2);
  CHECK(s.patterns[0].n_annulus == 1);
  CHECK(s.patterns[0].graph_genus == 0);

  // A handle: the two annuli leaving split 1 and joining at merge 2 are no patterns;
  // the annulus above the merge is one.
  s = make_graph(6, {{0, 1, D}, {1, 2, A}, {1, 2, A}, {2, 3, A}, {3, 4, D}, {3, 5, D}});
  REQUIRE(s.patterns.size() == 1);
  CHECK(s.patterns[0].root == 3);
  CHECK(s.patterns[0].n_disk == 2);

  // A genus-1 pattern: annulus 1 -> 2 below a handle 2 => 3 and a tip 3 -> 4.
  s = make_graph(6, {{0, 1, D}, {1, 5, D}, {1, 2, A}, {2, 3, A}, {2, 3, A}, {3, 4, D}});
  // The node order must follow f: put the side tip (5) above everything, fine for a split at 1.
  std::vector<ReebPattern> genus1;
  for (auto& p : s.patterns)
    if (p.graph_genus == 1) genus1.push_back(p);
  REQUIRE(genus1.size() == 1);
  CHECK(genus1[0].root == 2);
  CHECK(genus1[0].n_disk == 1);
  CHECK(genus1[0].n_annulus == 3);
  for (auto& p : s.patterns) CHECK(p.n_disk == p.n_annulus + 1 - 3 * p.graph_genus);
}

TEST_CASE("stretching signature of a sphere matches eq. 7.1 analytically", "[retrieval][signature]") {
  // One disk chart from the south to the north pole, f_I = geodesic distance / pi.
  Mesh m = test::icosphere(4);
  Vec3 axis = Vec3(0, 1, (1 + std::sqrt(5.0)) / 2).normalized();  // an icosahedron vertex
  auto fI = publish(m, attr::morse_f_initial);
  int south = -1, north = -1;
  for (auto v : m.vertices()) {
    double c = std::clamp(m.point(v) | axis, -1.0, 1.0);
    fI[v] = std::acos(-c) / M_PI;
    if (c < -0.999999) south = v.idx();
    if (c > 0.999999) north = v.idx();
  }
  REQUIRE(south >= 0);
  REQUIRE(north >= 0);
  // The Reeb graph of f_I (ties broken by a generic linear term): one chart from pole to pole.
  std::vector<double> fvals(m.n_vertices());
  const Vec3 generic = Vec3(0.31, 0.52, 0.79).normalized();
  for (auto v : m.vertices()) fvals[static_cast<std::size_t>(v.idx())] = fI[v] + 1e-9 * (m.point(v) | generic);
  auto g = reebgraph::compute_reeb_graph(m, fvals);
  REQUIRE(g.arcs.size() == 1);
  REQUIRE(g.nodes[static_cast<std::size_t>(g.arcs[0].from)].vertex == south);
  REQUIRE(g.nodes[static_cast<std::size_t>(g.arcs[0].to)].vertex == north);
  auto mf = publish(m, attr::morse_f);
  for (auto v : m.vertices()) mf[v] = fvals[static_cast<std::size_t>(v.idx())];
  SignatureParams params;
  params.samples = 16;
  params.d2 = false;
  auto sig = signature_from_graph(m, g, params);
  REQUIRE(sig.charts.size() == 1);
  CHECK(sig.patterns.empty());
  const auto& st = sig.charts[0].stretch;
  REQUIRE(st.size() == 16);
  for (int k = 3; k < 16; ++k) {
    double rho = (k + 1) / 16.0;
    double expected = 2 * (1 - std::cos(M_PI * rho)) / (M_PI * M_PI * rho * rho);
    CHECK(st[static_cast<std::size_t>(k)] == Approx(expected).epsilon(0.03));
  }
  CHECK(sig.charts[0].area == Approx(4 * M_PI).epsilon(0.01));
  // The same through explicitly computed exact charts.
  const auto charts = reebgraph::compute_reeb_charts(m, fvals, g);
  auto sig2 = signature_from_graph(m, g, charts, params);
  for (int k = 0; k < 16; ++k) CHECK(sig2.charts[0].stretch[static_cast<std::size_t>(k)] == st[static_cast<std::size_t>(k)]);
  // The binned measures of A(ρ) (pieces / whole faces counted in the bin of
  // their mean ρ) approach the same curve; they differ from the exact one by
  // the area of the faces a level crosses, so they are not identical to it.
  for (ChartArea mode : {ChartArea::piece_bins, ChartArea::face_bins}) {
    SignatureParams bp = params;
    bp.area = mode;
    auto sb = signature_from_graph(m, g, charts, bp);
    REQUIRE(sb.charts.size() == 1);
    CHECK(sb.charts[0].area == Approx(sig.charts[0].area).epsilon(1e-9));
    double diff = 0;
    for (int k = 3; k < 16; ++k) {
      double rho = (k + 1) / 16.0;
      double expected = 2 * (1 - std::cos(M_PI * rho)) / (M_PI * M_PI * rho * rho);
      CHECK(sb.charts[0].stretch[static_cast<std::size_t>(k)] == Approx(expected).epsilon(0.05));
      diff += std::abs(sb.charts[0].stretch[static_cast<std::size_t>(k)] - st[static_cast<std::size_t>(k)]);
    }
    CHECK(diff > 0);
  }
  {  // whole faces need the Reeb graph's face labels
    reebgraph::ReebParams rp;
    rp.charts = false;
    auto bare_graph = reebgraph::compute_reeb_graph(m, fvals, rp);
    SignatureParams bp = params;
    bp.area = ChartArea::face_bins;
    CHECK_THROWS_AS(signature_from_graph(m, bare_graph, charts, bp), InvalidInputError);
  }

  // Scale invariance: the same sphere scaled by 3 has the same signature.
  for (auto v : m.vertices()) m.point(v) *= 3.0;
  auto big = signature_from_graph(m, g, params);
  for (int k = 0; k < 16; ++k)
    CHECK(big.charts[0].stretch[static_cast<std::size_t>(k)] == Approx(st[static_cast<std::size_t>(k)]).epsilon(1e-4));

  // Missing f_I is an error.
  Mesh bare = test::icosphere(1);
  CHECK_THROWS_AS(signature_from_graph(bare, g, params), MissingAttributeError);
}

TEST_CASE("signatures serialise to a versioned blob", "[retrieval][signature]") {
  auto s = make_graph(6, {{0, 1, D}, {1, 2, A}, {1, 3, D}, {2, 4, D}, {2, 5, D}});
  s.d2 = {0.25, 0.75};
  s.vertices = 10;
  s.loops = 0;
  auto blob = serialize(s);
  auto r = deserialize(blob);
  CHECK(r.samples == s.samples);
  CHECK(r.vertices == 10);
  CHECK(r.node_f == s.node_f);
  REQUIRE(r.charts.size() == s.charts.size());
  for (std::size_t i = 0; i < s.charts.size(); ++i) {
    CHECK(r.charts[i].stretch == s.charts[i].stretch);
    CHECK(r.charts[i].type == s.charts[i].type);
    CHECK(r.charts[i].from == s.charts[i].from);
    CHECK(r.charts[i].to_extremum == s.charts[i].to_extremum);
  }
  CHECK(r.adjacency == s.adjacency);
  REQUIRE(r.patterns.size() == 1);
  CHECK(r.patterns[0].charts == s.patterns[0].charts);
  CHECK(r.d2 == s.d2);
  CHECK(serialize(r) == blob);

  auto truncated = blob;
  truncated.resize(blob.size() / 2);
  CHECK_THROWS_AS(deserialize(truncated), InvalidInputError);
  auto bad = blob;
  bad[0] = 'X';
  CHECK_THROWS_WITH(deserialize(bad), Catch::Contains("bad magic"));
  auto newer = blob;
  newer[4] = 99;
  CHECK_THROWS_WITH(deserialize(newer), Catch::Contains("format 99"));
}

TEST_CASE("stretch distance is a normalised L1 in [0, 1]", "[retrieval][signature]") {
  CHECK(stretch_distance({1, 1}, {1, 1}) == 0);
  CHECK(stretch_distance({1, 0}, {0, 1}) == Approx(1));
  CHECK(stretch_distance({2, 2}, {1, 1}) == Approx(1.0 / 3));
  CHECK(stretch_distance({0, 0}, {0, 0}) == 0);
  CHECK_THROWS_AS(stretch_distance({1}, {1, 2}), InvalidInputError);
}

TEST_CASE("partial similarity of hand-made dual graphs", "[retrieval][similarity]") {
  // A "hand": wrist annulus with three fingers under a palm split.
  auto hand = make_graph(8, {{0, 1, D}, {1, 2, A}, {1, 7, D}, {2, 3, A}, {2, 4, D}, {3, 5, D}, {3, 6, D}});
  SECTION("a shape is fully similar to itself") {
    auto s = partial_similarity(hand, hand);
    CHECK(s.score == Approx(1.0));
    CHECK(s.matches.size() == hand.charts.size());
    for (auto& m : s.matches) CHECK(m.query == m.target);
  }
  SECTION("changing the geometry of one chart lowers the score") {
    auto bent = hand;
    for (auto& x : bent.charts[4].stretch) x *= 3;
    auto s = partial_similarity(hand, bent);
    CHECK(s.score < 1.0);
    CHECK(s.score > 0.7);
    auto worse = bent;
    for (auto& x : worse.charts[5].stretch) x *= 3;
    CHECK(partial_similarity(hand, worse).score < s.score);
  }
  SECTION("a part is found inside a larger shape") {
    // Body: the hand pattern (charts with the same stretch) hangs on a bigger tree.
    auto body = make_graph(12, {{0, 1, D}, {1, 8, A}, {8, 9, D}, {8, 10, D}, {1, 2, A}, {2, 3, A}, {2, 4, D},
                                {3, 5, D}, {3, 6, D}, {1, 11, D}});
    // Copy the hand's pattern geometry onto the body's pattern rooted at the 1 -> 2 annulus.
    const int hand_root = 3, body_root = 5;  // chart ids of the annulus 2 -> 3 in each
    REQUIRE(hand.charts[hand_root].from == 2);
    REQUIRE(body.charts[body_root].from == 2);
    const int hmap[] = {3, 4, 5, 6}, bmap[] = {5, 6, 7, 8};  // 2->3, 2->4, 3->5, 3->6
    for (int i = 0; i < 4; ++i) body.charts[static_cast<std::size_t>(bmap[i])].stretch = hand.charts[static_cast<std::size_t>(hmap[i])].stretch;
    auto unrelated = make_graph(4, {{0, 1, D}, {1, 2, D}, {1, 3, D}});
    for (auto& c : unrelated.charts)
      for (auto& x : c.stretch) x = 10;
    auto in_body = partial_similarity(hand, body);
    auto in_unrelated = partial_similarity(hand, unrelated);
    CHECK(in_body.score > in_unrelated.score);
    // The four pattern charts are matched to their copies.
    int exact = 0;
    for (auto& m : in_body.matches)
      for (int i = 0; i < 4; ++i)
        if (m.query == hmap[i] && m.target == bmap[i]) ++exact;
    CHECK(exact == 4);
    CHECK(in_body.score >= 4.0 / hand.charts.size() - 1e-9);
    auto ranked = rank_targets(hand, {unrelated, body, hand});
    REQUIRE(ranked.size() == 3);
    CHECK(ranked[0].index == 2);
    CHECK(ranked[1].index == 1);
    CHECK(ranked[2].index == 0);
  }
  SECTION("the expansion restarts from the next unvisited homologous pattern pair") {
    // Two (2,1) patterns under node 1 in both; the query has one more disk at node 1, so the
    // charts around node 1 differ in dual degree and no expansion crosses from one pattern to
    // the other: only a restart (thesis 7.4.2 step 1) matches the second pattern pair.
    auto q = make_graph(9, {{0, 1, D}, {1, 2, A}, {1, 5, A}, {1, 8, D}, {2, 3, D}, {2, 4, D}, {5, 6, D}, {5, 7, D}});
    auto t = make_graph(8, {{0, 1, D}, {1, 2, A}, {1, 5, A}, {2, 3, D}, {2, 4, D}, {5, 6, D}, {5, 7, D}});
    for (auto* g : {&q, &t})
      for (auto& c : g->charts) std::fill(c.stretch.begin(), c.stretch.end(), 1.0f);
    REQUIRE(q.patterns.size() == 2);
    REQUIRE(t.patterns.size() == 2);
    SimilarityParams once;
    once.restart = false;
    auto without = partial_similarity(q, t, once);
    auto with = partial_similarity(q, t);
    CHECK(without.patterns.size() == 1);
    CHECK(without.score == Approx(3.0 / 8));
    CHECK(with.patterns.size() == 2);
    // best mapping: the minima pair (its seed) and both pattern pairs by restarts: 7 of 8 charts
    CHECK(with.score == Approx(7.0 / 8));
  }
  SECTION("bad parameters") {
    SimilarityParams p;
    p.alpha = 0;
    CHECK_THROWS_AS(partial_similarity(hand, hand, p), InvalidInputError);
    auto other = make_graph(2, {{0, 1, D}}, 8);
    CHECK_THROWS_AS(partial_similarity(hand, other), InvalidInputError);
    CHECK(partial_similarity(hand, ShapeSignature()).score == 0);
  }
}

#include "reeb/mesh/cap.h"
#include "reeb/mesh/io.h"
#include "reeb/morse/morse.h"
#include "reeb_available.h"

namespace {
// eq. 7.3 on every pattern, with the genus of the pattern's sub-graph; and the
// genus of the pattern's faces (V - E + F, boundary loops) where those faces
// form a surface with a single boundary. Returns (patterns, single-boundary face sets).
std::pair<int, int> check_eq73_on(const std::string& path) {
  INFO(path);
  Mesh mesh = load_mesh(path);
  cap_boundaries(mesh);
  morse::compute_morse_function(mesh);
  auto graph = reebgraph::compute_reeb_graph(mesh);
  SignatureParams sp;
  sp.d2 = false;
  auto sig = signature_from_graph(mesh, graph, sp);
  REQUIRE(sig.charts.size() == graph.arcs.size());
  for (auto& c : sig.charts)
    for (float x : c.stretch) CHECK(std::isfinite(x));
  auto checks = check_structural_signatures(mesh, graph, sig);
  REQUIRE(checks.size() == sig.patterns.size());
  int single = 0;
  for (std::size_t i = 0; i < checks.size(); ++i) {
    const auto& p = sig.patterns[i];
    INFO("pattern rooted at chart " << checks[i].root << ": n_D " << checks[i].n_disk << ", n_A "
                                    << checks[i].n_annulus << ", graph genus " << p.graph_genus << ", surface genus "
                                    << checks[i].surface_genus << ", boundary loops " << checks[i].boundary_loops);
    CHECK(p.graph_genus >= 0);
    CHECK(p.n_disk == p.n_annulus + 1 - 3 * p.graph_genus);
    // On the exact charts every pattern is a surface with one boundary loop.
    CHECK(checks[i].boundary_loops == 1);
    if (checks[i].boundary_loops == 1) ++single;
    CHECK(checks[i].holds);
    CHECK(checks[i].surface_genus == p.graph_genus);
  }
  return {static_cast<int>(checks.size()), single};
}
}  // namespace

TEST_CASE("eq. 7.3 holds on every Reeb pattern of the small CGAL meshes", "[retrieval][signature][data]") {
  REEB_REQUIRE_SHARED_DATA(data);
  REEB_REQUIRE_REEBGRAPH();
  int patterns = 0, single = 0;
  for (const char* name : {"hand.off", "eight.off", "cactus.off", "elk.off", "double-torus-example.off"}) {
    auto [p, s] = check_eq73_on(data + "/cgal/" + name);
    patterns += p;
    single += s;
  }
  CHECK(patterns > 0);
  CHECK(single == patterns);
}

TEST_CASE("eq. 7.3 holds on every Reeb pattern of every mesh in ../shared/data", "[retrieval][signature][data][slow]") {
  REEB_REQUIRE_SHARED_DATA(data);
  REEB_REQUIRE_REEBGRAPH();
  auto files = retrieval::collect_mesh_files({data + "/cgal", data + "/psb/off"});
  int patterns = 0, single = 0;
  for (auto& f : files) {
    auto [p, s] = check_eq73_on(f);
    patterns += p;
    single += s;
  }
  WARN(single << " of " << patterns << " patterns (exact charts) have a single boundary loop");
  CHECK(single == patterns);
}
