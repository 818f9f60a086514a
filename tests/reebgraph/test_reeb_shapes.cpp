// Item 1 on the generated shapes of reeb::shapes: loops = genus for genus 0..10
// and for the characters in random poses, with a flood-perturbed height and
// with the morse module's Morse function.
#include <catch2/catch.hpp>

#include "reeb/morse/morse.h"
#include "reeb/reebgraph/reeb_graph.h"
#include "reeb/shapes/shapes.h"
#include "reeb_test_util.h"

using namespace reeb;

namespace {
void check_loops(Mesh& m, int genus) {
  auto f = test::flood(m, test::random_height(m, 3));
  auto g = reebgraph::compute_reeb_graph(m, f);
  CHECK(g.components == 1);
  CHECK(g.loops() == genus);
  for (auto& n : g.nodes) {
    const bool ext = n.type == reebgraph::NodeType::minimum || n.type == reebgraph::NodeType::maximum;
    CHECK(int(n.arcs.size()) == (ext ? 1 : 3));
  }
  const auto morse = morse::compute_morse_function(m);
  auto gm = reebgraph::compute_reeb_graph(m, morse.f);
  CHECK(gm.loops() == genus);
}
}  // namespace

TEST_CASE("reebgraph: loops = genus on generated genus 0..10 surfaces", "[reebgraph][shapes]") {
  for (int genus = 0; genus <= 10; ++genus) {
    shapes::ShapeParams p;
    p.kind = shapes::Kind::genus;
    p.genus = genus;
    p.resolution = 0;  // default resolution of the kind
    auto s = shapes::generate_shape(p);
    INFO("genus " << genus << ", " << s.mesh.n_vertices() << " vertices");
    REQUIRE(s.truth.genus == genus);
    check_loops(s.mesh, genus);
  }
}

TEST_CASE("reebgraph: loops = genus on characters in random poses", "[reebgraph][shapes]") {
  for (auto kind : {shapes::Kind::hand, shapes::Kind::humanoid, shapes::Kind::quadruped, shapes::Kind::star,
                    shapes::Kind::torus}) {
    for (std::uint64_t seed = 1; seed <= 2; ++seed) {
      shapes::ShapeParams p;
      p.kind = kind;
      p.resolution = 0;  // default resolution of the kind
      p.random_pose = seed;
      auto s = shapes::generate_shape(p);
      INFO(shapes::kind_name(kind) << " pose " << seed << ", " << s.mesh.n_vertices() << " vertices");
      check_loops(s.mesh, s.truth.genus);
    }
  }
}
