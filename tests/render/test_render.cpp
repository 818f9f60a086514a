#include <catch2/catch.hpp>

#include <cstdio>
#include <fstream>
#include <set>
#include <string>

#include "reeb/mesh/errors.h"
#include "reeb/render/render.h"
#include "test_support.h"

using namespace reeb;
using namespace reeb::render;

namespace {

bool same(const Color& a, const Color& b) { return a == b; }

int count_pixels(const Image& img, const Color& c) {
  int n = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) n += same(img.at(x, y), c);
  return n;
}

// Colour distance (max channel difference).
int dist(const Color& a, const Color& b) {
  int d = 0;
  for (int k = 0; k < 3; ++k) d = std::max(d, std::abs(int(a[k]) - int(b[k])));
  return d;
}

}  // namespace

TEST_CASE("a sphere covers the middle of the picture and leaves the corners empty", "[render]") {
  Mesh m = test::icosphere(3, 1.0);
  RenderParams p;
  p.width = 200;
  p.height = 150;
  Image img = render::render(m, p);
  REQUIRE(img.width == 200);
  REQUIRE(img.height == 150);
  REQUIRE(img.rgb.size() == 200u * 150u * 3u);
  CHECK(!same(img.at(100, 75), p.background));
  CHECK(same(img.at(0, 0), p.background));
  CHECK(same(img.at(199, 0), p.background));
  CHECK(same(img.at(0, 149), p.background));
  CHECK(same(img.at(199, 149), p.background));
  // The disc is fitted to the height (with the margin): it touches neither the
  // left/right third nor the top/bottom margin rows.
  CHECK(same(img.at(10, 75), p.background));
  CHECK(same(img.at(100, 2), p.background));
  CHECK(!same(img.at(100, 15), p.background));
  // Lit: the upper-left (towards the light) is brighter than the lower-right.
  CHECK(img.at(80, 55)[0] > img.at(125, 100)[0]);
}

TEST_CASE("flat, perspective and inward-oriented meshes render", "[render]") {
  Mesh m = test::cube();
  RenderParams p;
  p.width = p.height = 64;
  p.smooth_shading = false;
  Image a = render::render(m, p);
  CHECK(!same(a.at(32, 32), p.background));
  p.perspective = true;
  Image b = render::render(m, p);
  CHECK(!same(b.at(32, 32), p.background));
  CHECK(same(b.at(0, 0), p.background));
  // Faces reversed: two-sided lighting gives the same picture.
  Mesh r;
  for (auto v : m.vertices()) r.add_vertex(m.point(v));
  for (auto f : m.faces()) {
    std::vector<VertexHandle> vs;
    for (auto v : m.fv_range(f)) vs.push_back(VertexHandle(v.idx()));
    r.add_face(vs[2], vs[1], vs[0]);
  }
  p.perspective = false;
  Image c = render::render(r, p);
  int differ = 0;
  for (std::size_t i = 0; i < a.rgb.size(); ++i) differ += a.rgb[i] != c.rgb[i];
  CHECK(differ == 0);
}

TEST_CASE("per-face label colours appear in the picture", "[render]") {
  // A flat grid seen from the front, left half label 0, right half label 1.
  Mesh g = test::grid(11, 11, 2.0, 2.0);
  std::vector<int> labels;
  for (auto f : g.faces()) {
    Vec3 c(0, 0, 0);
    for (auto v : g.fv_range(f)) c += g.point(v);
    labels.push_back(c[0] / 3 < 1.0 ? 0 : 1);
  }
  RenderParams p;
  p.width = p.height = 100;
  p.view = Vec3(0, 0, 1);
  p.ambient = 1.0;  // unshaded: colours appear exactly
  p.diffuse = 0.0;
  p.face_colors = colors_from_labels(labels);
  Image img = render::render(g, p);
  CHECK(same(img.at(25, 50), label_color(0)));
  CHECK(same(img.at(75, 50), label_color(1)));
  CHECK(count_pixels(img, label_color(0)) > 1500);
  CHECK(count_pixels(img, label_color(1)) > 1500);
  // Per-vertex scalar colours are interpolated: left end and right end differ.
  std::vector<double> x;
  for (auto v : g.vertices()) x.push_back(g.point(v)[0]);
  p.face_colors.clear();
  p.vertex_colors = colors_from_scalar(x);
  Image s = render::render(g, p);
  CHECK(dist(s.at(6, 50), scalar_color(0)) < 20);
  CHECK(dist(s.at(93, 50), scalar_color(1)) < 20);
}

TEST_CASE("the overlay is drawn on top of the mesh unless depth-tested", "[render]") {
  Mesh m = test::icosphere(3, 1.0);
  RenderParams p;
  p.width = p.height = 120;
  p.view = Vec3(0, 0, 1);
  const Color bone{0, 200, 0}, joint{0, 0, 255};
  p.segments.push_back({Vec3(-0.8, 0, 0), Vec3(0.8, 0, 0), bone, 4.0});
  p.points.push_back({Vec3(0, 0.5, 0), joint, 6.0});
  Image img = render::render(m, p);
  // Bone inside the sphere is visible (always on top) with a dark outline.
  CHECK(dist(img.at(40, 60), bone) < 10);
  CHECK(dist(img.at(60, 30), joint) < 10);
  int dark = 0;
  for (int y = 50; y < 60; ++y) dark += img.at(40, y)[1] < 60;
  CHECK(dark >= 1);
  // Depth-tested: the sphere hides them.
  p.overlay_depth_test = true;
  Image hidden = render::render(m, p);
  CHECK(dist(hidden.at(40, 60), bone) > 50);
  CHECK(dist(hidden.at(60, 30), joint) > 50);
}

TEST_CASE("colour maps and the label palette", "[render]") {
  std::set<Color> distinct;
  for (int i = 0; i < 20; ++i) distinct.insert(label_color(i));
  CHECK(distinct.size() == 20);
  for (int i = 0; i < 20; ++i)
    for (int j = i + 1; j < 20; ++j) CHECK(dist(label_color(i), label_color(j)) > 40);
  CHECK(label_color(-1) == label_color(-7));
  CHECK(label_color(25) != label_color(26));
  CHECK(scalar_color(-3) == scalar_color(0));
  CHECK(scalar_color(7) == scalar_color(1));
  CHECK(scalar_color(0) != scalar_color(1));
  CHECK(scalar_color(std::nan("")) == Color{128, 128, 128});
  CHECK(diverging_color(0)[2] > diverging_color(0)[0]);  // blue end
  CHECK(diverging_color(1)[0] > diverging_color(1)[2]);  // red end
  auto c = colors_from_scalar({1, 2, 3});
  CHECK(c[0] == scalar_color(0));
  CHECK(c[2] == scalar_color(1));
  auto k = colors_from_scalar({5, 5});  // constant: no division by zero
  CHECK(k[0] == scalar_color(0.5));
}

TEST_CASE("write_png writes a PNG that libpng reads back", "[render]") {
  Mesh m = test::icosphere(2, 1.0);
  RenderParams p;
  p.width = 73;
  p.height = 41;
  Image img = render::render(m, p);
  const std::string dir = test::scratch_dir("render_png");
  const std::string path = dir + "/sphere.png";
  write_png(img, path);
  std::ifstream in(path, std::ios::binary);
  unsigned char sig[8] = {};
  in.read(reinterpret_cast<char*>(sig), 8);
  const unsigned char expected[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  CHECK(std::equal(sig, sig + 8, expected));
  Image back = read_png(path);
  CHECK(back.width == 73);
  CHECK(back.height == 41);
  CHECK(back.rgb == img.rgb);
}

TEST_CASE("bad paths and bad parameters throw", "[render]") {
  Mesh m = test::tetrahedron();
  RenderParams p;
  p.width = p.height = 16;
  Image img = render::render(m, p);
  CHECK_THROWS_AS(write_png(img, "/nonexistent-dir/x/y.png"), InvalidInputError);
  CHECK_THROWS_WITH(write_png(img, "/nonexistent-dir/x/y.png"), Catch::Contains("/nonexistent-dir/x/y.png"));
  const std::string dir = test::scratch_dir("render_bad");
  CHECK_THROWS_AS(write_png(img, dir), InvalidInputError);  // a directory
  Image broken = img;
  broken.rgb.pop_back();
  CHECK_THROWS_AS(write_png(broken, dir + "/b.png"), InvalidInputError);
  test::write_text(dir + "/not.png", "hello");
  CHECK_THROWS_AS(read_png(dir + "/not.png"), InvalidInputError);
  CHECK_THROWS_AS(read_png(dir + "/missing.png"), InvalidInputError);

  RenderParams q = p;
  q.width = 0;
  CHECK_THROWS_AS(render::render(m, q), InvalidInputError);
  q = p;
  q.supersample = 9;
  CHECK_THROWS_AS(render::render(m, q), InvalidInputError);
  q = p;
  q.face_colors.resize(3);
  CHECK_THROWS_AS(render::render(m, q), InvalidInputError);
  q = p;
  q.view = Vec3(0, 0, 0);
  CHECK_THROWS_AS(render::render(m, q), InvalidInputError);
  Mesh nan = test::tetrahedron();
  nan.set_point(VertexHandle(0), Vec3(std::nan(""), 0, 0));
  CHECK_THROWS_AS(render::render(nan, p), InvalidInputError);
}

TEST_CASE("degenerate scenes render without crashing", "[render]") {
  RenderParams p;
  p.width = p.height = 32;
  Mesh empty;
  Image a = render::render(empty, p);
  CHECK(count_pixels(a, p.background) == 32 * 32);
  // All points coincide; view along the up vector.
  Mesh m = test::tetrahedron();
  for (auto v : m.vertices()) m.set_point(v, Vec3(1, 1, 1));
  p.view = Vec3(0, 1, 0);
  Image b = render::render(m, p);
  CHECK(b.width == 32);
  // Overlay only, far outside the mesh.
  p.points.push_back({Vec3(100, 0, 0), Color{255, 0, 0}, 3});
  Image c = render::render(empty, p);
  CHECK(count_pixels(c, p.background) < 32 * 32);
}
