#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>

#include "reeb/mesh/attributes.h"
#include "reeb/mesh/errors.h"
#include "reeb/mesh/io.h"
#include "reeb/segmentation/segment.h"
#include "test_support.h"

using namespace reeb;
using namespace reeb::segmentation;

namespace {

/// A sphere with `arms` Gaussian protrusions (concave necks) along fixed directions.
Mesh spiky(int levels, int arms) {
  Mesh m = test::icosphere(levels);
  const Vec3 dirs[6] = {Vec3(1, 0, 0), Vec3(-1, 0, 0), Vec3(0, 1, 0), Vec3(0, -1, 0), Vec3(0, 0, 1), Vec3(0, 0, -1)};
  for (auto v : m.vertices()) {
    Vec3 p = m.point(v).normalized();
    double r = 1;
    for (int i = 0; i < arms; ++i) r += 1.5 * std::exp(-(1 - (p | dirs[i])) / 0.03);
    m.set_point(v, p * r);
  }
  return m;
}

/// Checks the hierarchy contract: every face labelled at every level, labels
/// in range, each segment's faces edge-connected, each level refines the one
/// above (consistently with `parents`), counts increase.
void check_hierarchy(const Mesh& mesh, const SegmentationResult& r) {
  REQUIRE(!r.levels.empty());
  const int nf = static_cast<int>(mesh.n_faces());
  for (std::size_t k = 0; k < r.levels.size(); ++k) {
    const auto& L = r.levels[k];
    INFO("level " << k);
    REQUIRE(static_cast<int>(L.face_labels.size()) == nf);
    std::vector<int> size(L.segments, 0);
    for (int l : L.face_labels) {
      REQUIRE(l >= 0);
      REQUIRE(l < L.segments);
      ++size[l];
    }
    for (int s = 0; s < L.segments; ++s) CHECK(size[s] > 0);
    // Connectivity: flood each segment through edges inside it.
    std::vector<char> seen(nf, 0);
    std::vector<int> floods(L.segments, 0);
    for (int s = 0; s < nf; ++s) {
      if (seen[s]) continue;
      const int l = L.face_labels[s];
      ++floods[l];
      std::vector<int> stack{s};
      seen[s] = 1;
      while (!stack.empty()) {
        FaceHandle f(stack.back());
        stack.pop_back();
        for (auto g : mesh.ff_range(f))
          if (!seen[g.idx()] && L.face_labels[g.idx()] == l) {
            seen[g.idx()] = 1;
            stack.push_back(g.idx());
          }
      }
    }
    for (int s = 0; s < L.segments; ++s) CHECK(floods[s] == 1);
    REQUIRE(static_cast<int>(L.parents.size()) == L.segments);
    if (k == 0) {
      for (int p : L.parents) CHECK(p == -1);
      continue;
    }
    const auto& U = r.levels[k - 1];
    CHECK(L.segments > U.segments);
    for (int f = 0; f < nf; ++f) REQUIRE(L.parents[L.face_labels[f]] == U.face_labels[f]);
  }
  CHECK(r.levels.back().segments >= static_cast<int>(r.nodes.size()));
  // Node kinds follow the degrees.
  for (const auto& n : r.nodes) {
    const std::size_t d = n.neighbors.size();
    CHECK(n.kind == (d <= 1 ? NodeKind::extremity : d == 2 ? NodeKind::tubular : NodeKind::junction));
  }
}

}  // namespace

TEST_CASE("segment: sphere with six protrusions", "[segmentation][segment]") {
  Mesh m = spiky(3, 6);
  const auto r = segment_mesh(m);
  check_hierarchy(m, r);
  INFO("features " << r.features << ", boundaries " << r.boundaries.size() << ", nodes " << r.nodes.size());
  CHECK(r.features == 6);
  // Coarsest: the six tips lie in six different segments, none of them the core's.
  CHECK(r.levels.front().segments >= 7);
  const Vec3 dirs[6] = {Vec3(1, 0, 0), Vec3(-1, 0, 0), Vec3(0, 1, 0), Vec3(0, -1, 0), Vec3(0, 0, 1), Vec3(0, 0, -1)};
  std::set<int> tip_segments;
  for (const auto& d : dirs) {
    VertexHandle tip;
    double best = -1e9;
    for (auto v : m.vertices())
      if ((m.point(v) | d) > best) {
        best = m.point(v) | d;
        tip = v;
      }
    FaceHandle f = *m.vf_range(tip).begin();
    tip_segments.insert(r.levels.front().face_labels[f.idx()]);
    CHECK(!r.nodes[r.face_node[f.idx()]].core);
  }
  CHECK(tip_segments.size() == 6);
  REQUIRE(r.cores.size() == 1);
  CHECK(r.nodes[r.cores[0]].core);
  // Properties published.
  auto coarse = require(m, attr::segment_coarsest);
  auto finest = require(m, attr::segment_finest);
  for (auto f : m.faces()) {
    CHECK(coarse[f] == r.levels.front().face_labels[f.idx()]);
    CHECK(finest[f] == r.levels.back().face_labels[f.idx()]);
  }
  CHECK(OpenMesh::hasProperty<FaceHandle, int>(m, level_attribute_name(0).c_str()));
}

TEST_CASE("segment: boundaries are closed polygons of mesh edges", "[segmentation][segment]") {
  Mesh m = spiky(3, 3);
  const auto r = segment_mesh(m);
  REQUIRE(!r.boundaries.empty());
  for (const auto& b : r.boundaries) {
    REQUIRE(!b.edges.empty());
    std::map<int, int> degree;
    for (const auto& e : b.edges) {
      CHECK(m.find_halfedge(VertexHandle(e[0]), VertexHandle(e[1])).is_valid());
      ++degree[e[0]];
      ++degree[e[1]];
    }
    for (const auto& [v, d] : degree) CHECK(d % 2 == 0);  // closed (possibly self-touching) curves
    CHECK(b.g >= -1);
    CHECK(b.g <= 1);
  }
}

TEST_CASE("segment: a plain sphere and bad input", "[segmentation][segment]") {
  Mesh s = test::icosphere(2);
  const auto r = segment_mesh(s);
  check_hierarchy(s, r);
  Mesh open = test::grid(4, 4);
  CHECK_THROWS_AS(segment_mesh(open), InvalidInputError);
  Mesh empty;
  CHECK_THROWS_AS(segment_mesh(empty), InvalidInputError);
  SegmentParams bad;
  bad.delta = -1;
  Mesh t = test::icosphere(1);
  CHECK_THROWS_AS(segment_mesh(t, bad), InvalidInputError);
}

TEST_CASE("segment: PSB human", "[segmentation][segment][psb]") {
  REEB_REQUIRE_SHARED_DATA(data);
  Mesh m = load_mesh(data + "/psb/off/1.off");
  const auto r = segment_mesh(m);
  check_hierarchy(m, r);
  INFO("features " << r.features << " levels " << r.levels.size() << " coarsest " << r.levels.front().segments);
  CHECK(r.features >= 5);
  CHECK(r.levels.front().segments >= 5);
}

namespace {

/// spiky(3, 6) stretched by (1, 1.08, 0.95) along the axes: the arms keep their
/// places but no longer have equal lengths, so there are no exact ties in the
/// distances (on spiky()'s symmetric arms the minimum of f_I is left to rounding).
/// The stretch is mild on purpose: with the diameter between the (longest) y
/// arms, a 0.87 squash left the z arms maxima of f1 with a persistence of only
/// 0.035 D, below τ = 0.05 (rightly no features); here they have 0.059 D.
Mesh lopsided() {
  Mesh m = spiky(3, 6);
  for (auto v : m.vertices()) {
    const Vec3 p = m.point(v);
    m.set_point(v, Vec3(p[0], 1.08 * p[1], 0.95 * p[2]));
  }
  return m;
}

/// True when `a` and `b` are the same partition (a bijection between labels).
bool same_partition(const std::vector<int>& a, const std::vector<int>& b) {
  if (a.size() != b.size()) return false;
  std::map<int, int> ab, ba;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (ab.emplace(a[i], b[i]).first->second != b[i]) return false;
    if (ba.emplace(b[i], a[i]).first->second != a[i]) return false;
  }
  return true;
}

/// Faces of `a` whose label differs from the label of b most of their a-segment maps to.
int mismatched_faces(const std::vector<int>& a, const std::vector<int>& b) {
  std::map<std::pair<int, int>, int> n;
  for (std::size_t i = 0; i < a.size() && i < b.size(); ++i) ++n[{a[i], b[i]}];
  std::map<int, std::pair<int, int>> best;  // a label -> (count, b label)
  for (const auto& [ab, k] : n)
    if (k > best[ab.first].first) best[ab.first] = {k, ab.second};
  int bad = 0;
  for (std::size_t i = 0; i < a.size() && i < b.size(); ++i) bad += b[i] != best[a[i]].second;
  return bad;
}

}  // namespace

/// Segments lopsided() and a copy rotated by `degrees` about (1,2,3) and scaled
/// by `scale`, and checks that every level is the same partition of the faces.
void check_similarity(double degrees, double scale) {
  Mesh a = lopsided();
  Mesh b = lopsided();
  const Vec3 axis = Vec3(1, 2, 3).normalized();
  const double ang = degrees * M_PI / 180.0, c = std::cos(ang), s = std::sin(ang);
  for (auto v : b.vertices()) {
    const Vec3 p = b.point(v);
    b.set_point(v, (p * c + (axis % p) * s + axis * ((axis | p) * (1 - c))) * scale);
  }
  const auto ra = segment_mesh(a);
  const auto rb = segment_mesh(b);
  CHECK(ra.features == 6);
  CHECK(ra.levels.front().segments >= 7);  // the core and one segment per protrusion
  INFO("features " << ra.features << " / " << rb.features << ", constrictions " << ra.constrictions << " / "
                   << rb.constrictions << ", pieces " << ra.fine_nodes << " / " << rb.fine_nodes << ", nodes "
                   << ra.nodes.size() << " / " << rb.nodes.size());
  REQUIRE(ra.levels.size() == rb.levels.size());
  for (std::size_t k = 0; k < ra.levels.size(); ++k) {
    INFO("level " << k << ": " << mismatched_faces(ra.levels[k].face_labels, rb.levels[k].face_labels) << " of "
                    << a.n_faces() << " faces differ");
    CHECK(ra.levels[k].segments == rb.levels[k].segments);
    CHECK(same_partition(ra.levels[k].face_labels, rb.levels[k].face_labels));
  }
}

TEST_CASE("segment: invariant under scaling", "[segmentation][segment][robustness]") {
  // Thesis §8.2.4 / Fig. 8.8: the decomposition inherits the affine invariance of the Reeb graph.
  check_similarity(0, 2.5);
  check_similarity(0, 0.3);
}

// A rotation changes the rounding of f_δκ, hence the sweep rank of vertices
// whose f values (nearly) tie. Faces crossed by a boundary are assigned by the
// area of their pieces on each side of it (exact charts), not by rank, so the
// partition must not change. (It did while faces were assigned by rank: 35 vs
// 38 pieces, coarsest 7 vs 11 segments.)
TEST_CASE("segment: invariant under a rotation", "[segmentation][segment][robustness]") {
  check_similarity(40, 1);
  check_similarity(-115, 1);
}

TEST_CASE("segment: one piece per boundary-delimited class, default level is the finest",
          "[segmentation][segment]") {
  // Genus 0: the Reeb graph is a tree with 2S + 2 nodes (S saddles, S + 2
  // extrema), hence 2S + 1 arcs; C constrictions cut their arcs once more, so
  // the boundaries delimit at most 2S + 1 + C classes (fewer when arcs between
  // saddles of equal f have no area). A piece count above that means a sliver
  // of faces split off along a boundary. Every extremity arc, the minimum's arc
  // and each constriction's upper side have area: at least F + 1 + C pieces.
  for (double deg : {0.0, 40.0}) {
    Mesh m = lopsided();
    const Vec3 axis = Vec3(1, 2, 3).normalized();
    const double a = deg * M_PI / 180.0;
    for (auto v : m.vertices()) {
      const Vec3 p = m.point(v);
      m.set_point(v, p * std::cos(a) + (axis % p) * std::sin(a) + axis * ((axis | p) * (1 - std::cos(a))));
    }
    const auto r = segment_mesh(m);
    int saddles = 0;
    for (const auto& b : r.boundaries) saddles += b.topological ? 1 : 0;
    INFO("rotation " << deg << ": saddles " << saddles << ", constrictions " << r.constrictions);
    CHECK(saddles >= 5);
    CHECK(r.fine_nodes <= 2 * saddles + 1 + r.constrictions);
    CHECK(r.fine_nodes >= r.features + 1 + r.constrictions);
    CHECK(default_level(r) == static_cast<int>(r.levels.size()) - 1);
  }
}

TEST_CASE("segment: dropping constrictions that are not concave across (ours)", "[segmentation][segment]") {
  Mesh m = lopsided();
  SegmentParams thesis;
  thesis.max_boundary_g = thesis.max_boundary_cross = std::numeric_limits<double>::infinity();
  const auto rt = segment_mesh(m, thesis);
  for (const auto& b : rt.boundaries) CHECK(b.kept);
  REQUIRE(rt.constrictions > 0);
  // Every constriction dropped: the same partition as without constrictions.
  SegmentParams none = thesis;
  none.max_boundary_cross = -std::numeric_limits<double>::infinity();
  Mesh m2 = lopsided();
  const auto rn = segment_mesh(m2, none);
  check_hierarchy(m2, rn);
  for (const auto& b : rn.boundaries) CHECK(b.kept == b.topological);
  CHECK(rn.fine_nodes == rt.fine_nodes);  // counted before dropping
  SegmentParams topo = thesis;
  topo.constrictions = false;
  Mesh m3 = lopsided();
  const auto ro = segment_mesh(m3, topo);
  INFO(mismatched_faces(rn.levels.back().face_labels, ro.levels.back().face_labels) << " of " << m.n_faces()
                                                                                    << " faces differ");
  CHECK(rn.levels.back().segments == ro.levels.back().segments);
  CHECK(mismatched_faces(rn.levels.back().face_labels, ro.levels.back().face_labels) <= static_cast<int>(m.n_faces()) / 100);
  // The default threshold drops exactly the constrictions above it.
  Mesh m4 = lopsided();
  const SegmentParams def;
  const auto rd = segment_mesh(m4, def);
  check_hierarchy(m4, rd);
  for (const auto& b : rd.boundaries) {
    CHECK(std::isfinite(b.cross));
    CHECK(b.kept == (b.topological || b.cross <= def.max_boundary_cross));
  }
}

TEST_CASE("segment: concavity across the necks is negative, for either orientation", "[segmentation][segment]") {
  // The six necks of spiky() bend inwards along the arm: the constrictions found there are concave.
  Mesh m = lopsided();
  SegmentParams thesis;
  thesis.max_boundary_cross = std::numeric_limits<double>::infinity();
  // Counts the constrictions of a result and how many of them are concave across.
  auto count_concave = [](const SegmentationResult& res, int& concave, int& constrictions) {
    concave = constrictions = 0;
    for (const auto& b : res.boundaries)
      if (!b.topological) {
        ++constrictions;
        concave += b.cross < 0;
      }
  };
  const auto r = segment_mesh(m, thesis);
  int concave = 0, constrictions = 0;
  count_concave(r, concave, constrictions);
  INFO(concave << " of " << constrictions << " constrictions concave");
  CHECK(2 * concave > constrictions);
  // The same surface with every face reversed (inward normals): the same signs.
  Mesh flipped;
  for (auto v : m.vertices()) flipped.add_vertex(m.point(v));
  for (auto f : m.faces()) {
    std::vector<VertexHandle> vs;
    for (auto v : m.fv_range(f)) vs.push_back(v);
    std::reverse(vs.begin(), vs.end());
    flipped.add_face(vs);
  }
  // (The edge-index tie breaking of eq. 8.1 differs with the new edge order, so the
  // boundaries are not the same vertices: compare the signs. With the sign of the
  // orientation ignored, every neck would come out convex here.)
  const auto rf = segment_mesh(flipped, thesis);
  int concave_flipped = 0, constrictions_flipped = 0;
  count_concave(rf, concave_flipped, constrictions_flipped);
  INFO(concave_flipped << " of " << constrictions_flipped << " constrictions concave on the flipped mesh");
  CHECK(constrictions_flipped > 0);
  CHECK(2 * concave_flipped > constrictions_flipped);
}
