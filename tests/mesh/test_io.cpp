// Loader and writer: the bad-file corpus, repairs, formats and round trips.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "bad_corpus.h"
#include "reeb/mesh/attributes.h"
#include "reeb/mesh/errors.h"
#include "reeb/mesh/io.h"
#include "reeb/mesh/validate.h"
#include "test_support.h"

using namespace reeb;
using namespace reeb::test;

namespace {

std::string load_error(const std::string& path, const LoadParams& params = {}) {
  try {
    LoadReport r;
    load_mesh(path, &r, params);
  } catch (const InvalidInputError& e) {
    return e.what();
  }
  return "";
}

bool contains_line(const std::vector<std::string>& lines, const std::string& needle) {
  for (auto& l : lines)
    if (l.find(needle) != std::string::npos) return true;
  return false;
}

}  // namespace

TEST_CASE("bad-file corpus through the library", "[mesh][io]") {
  const std::string dir = scratch_dir("io_corpus");
  for (const auto& c : bad_corpus()) {
    const std::string path = dir + "/" + c.name;
    write_text(path, c.contents);
    INFO(c.name);
    if (c.rejected) {
      const std::string msg = load_error(path);
      REQUIRE_FALSE(msg.empty());
      CHECK(msg.rfind(path + ": ", 0) == 0);  // "PATH: problem"
      CHECK(msg.find(c.message) != std::string::npos);
      CHECK(msg.find('\n') == std::string::npos);
    } else {
      LoadReport r;
      Mesh m = load_mesh(path, &r);
      CHECK(r.dropped_faces == 0);
      if (!c.message.empty()) CHECK(contains_line(r.repairs, c.message));
    }
  }
}

TEST_CASE("repairs keep the shape and are reported", "[mesh][io]") {
  const std::string dir = scratch_dir("io_repairs");
  for (const auto& c : bad_corpus()) write_text(dir + "/" + c.name, c.contents);

  SECTION("one flipped face in a closed mesh") {
    LoadReport r;
    Mesh m = load_mesh(dir + "/one_flipped_face.off", &r);
    CHECK(r.flipped_faces == 1);
    const ValidationReport v = validate_mesh(m);
    CHECK(v.closed);
    CHECK(v.genus == 0);
    CHECK(v.faces == 4);
    // The kept orientation is the majority one: outward, like the other 3 faces.
    double volume = 0;
    for (auto f : m.faces()) {
      std::vector<Vec3> p;
      for (auto vh : m.fv_range(f)) p.push_back(m.point(vh));
      volume += dot(p[0], cross(p[1], p[2])) / 6.0;
    }
    CHECK(volume > 0);
    // Without repair the file is rejected.
    LoadParams strict;
    strict.repair = false;
    CHECK(load_error(dir + "/one_flipped_face.off", strict).find("inconsistent face orientation") != std::string::npos);
  }
  SECTION("isolated vertices are removed and reported") {
    LoadReport r;
    Mesh m = load_mesh(dir + "/isolated_vertices.off", &r);
    CHECK(r.removed_vertices == 2);
    CHECK(r.declared_vertices == 6);
    CHECK(m.n_vertices() == 4);
    LoadParams keep;
    keep.repair = false;
    Mesh k = load_mesh(dir + "/isolated_vertices.off", nullptr, keep);
    CHECK(k.n_vertices() == 6);
    CHECK(validate_mesh(k).isolated_vertices == 2);
  }
  SECTION("zero-area faces are kept and counted by the validation") {
    LoadReport r;
    Mesh m = load_mesh(dir + "/zero_area_faces.off", &r);
    CHECK(m.n_faces() == 3);
    const ValidationReport v = validate_mesh(m);
    CHECK(v.degenerate_faces == 1);
    CHECK(v.boundary_loops == 1);
    CHECK(v.genus == 0);
  }
  SECTION("bow-tie vertices can be split on request") {
    LoadParams split;
    split.split_nonmanifold_vertices = true;
    LoadReport r;
    Mesh m = load_mesh(dir + "/bowtie.off", &r, split);
    CHECK(r.split_vertices == 1);
    CHECK(m.n_vertices() == 6);
    const ValidationReport v = validate_mesh(m);
    CHECK(v.components == 2);
    CHECK(v.manifold);
  }
  SECTION("two closed tetrahedra touching at one vertex are a bow-tie") {
    auto pts = tetra_points();
    std::vector<std::array<double, 3>> v = pts;
    for (int i = 1; i < 4; ++i) v.push_back({-pts[i][0] + 2, -pts[i][1] + 2, -pts[i][2] + 2});
    auto f = tetra_faces();
    // Second tetrahedron: vertex 0 shared, 1 2 3 -> 4 5 6 (mirrored, so reversed).
    for (auto face : tetra_faces()) {
      for (int& i : face)
        if (i > 0) i += 3;
      std::swap(face[1], face[2]);
      f.push_back(face);
    }
    write_text(dir + "/two_tetra_vertex.off", off_text(v, f));
    CHECK(load_error(dir + "/two_tetra_vertex.off").find("non-manifold vertex 0") != std::string::npos);
  }
  SECTION("duplicate faces are dropped and counted") {
    auto f = tetra_faces();
    f.push_back({2, 0, 1});
    write_text(dir + "/dup.off", off_text(tetra_points(), f));
    LoadReport r;
    Mesh m = load_mesh(dir + "/dup.off", &r);
    CHECK(r.declared_faces == 5);
    CHECK(r.dropped_faces == 1);
    CHECK(contains_line(r.drop_reasons, "duplicating an earlier face"));
    CHECK(m.n_faces() == 4);
  }
  SECTION("faces with repeated vertices are dropped, never silently") {
    auto f = tetra_faces();
    f.push_back({0, 0, 1});
    f.push_back({1, 2});
    write_text(dir + "/degenerate_index.off", off_text(tetra_points(), f));
    LoadReport r;
    Mesh m = load_mesh(dir + "/degenerate_index.off", &r);
    CHECK(r.declared_faces == 6);
    CHECK(r.dropped_faces == 2);
    CHECK(r.drop_reasons.size() == 2);
    CHECK(m.n_faces() == 4);
  }
  SECTION("a Klein bottle is non-orientable") {
    // n x n grid on the square with (x, 0) ~ (x, 1) and (0, y) ~ (1, 1 - y).
    const int n = 6;
    std::vector<std::array<double, 3>> v;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) v.push_back({double(i), double(j), double((i * 7 + j * 3) % 5)});
    auto id = [&](int i, int j) {
      if (i == n) {
        i = 0;
        j = (n - j) % n;
      }
      return i * n + (j % n);
    };
    std::vector<std::vector<int>> f;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        f.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
        f.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
      }
    write_text(dir + "/klein.off", off_text(v, f));
    CHECK(load_error(dir + "/klein.off").find("non-orientable") != std::string::npos);
  }
  SECTION("missing file and directory") {
    CHECK(load_error(dir + "/does_not_exist.off").find("cannot open") != std::string::npos);
    CHECK(load_error(dir).find("unknown mesh format") != std::string::npos);
    std::filesystem::create_directories(dir + "/folder.off");
    CHECK(load_error(dir + "/folder.off").find("is a directory") != std::string::npos);
  }
}

TEST_CASE("polygons are triangulated and reported", "[mesh][io]") {
  const std::string dir = scratch_dir("io_quads");
  // Unit cube as 6 outward quads.
  std::vector<std::array<double, 3>> v;
  for (int i = 0; i < 8; ++i) v.push_back({double(i & 1), double((i >> 1) & 1), double((i >> 2) & 1)});
  std::vector<std::vector<int>> q = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  write_text(dir + "/cube_quads.off", off_text(v, q));
  LoadReport r;
  Mesh m = load_mesh(dir + "/cube_quads.off", &r);
  CHECK(r.declared_faces == 6);
  CHECK(r.triangulated_polygons == 6);
  CHECK(r.dropped_faces == 0);
  CHECK(m.n_faces() == 12);
  const ValidationReport val = validate_mesh(m);
  CHECK(val.closed);
  CHECK(val.euler == 2);
  CHECK(val.degenerate_faces == 0);
  // Same cube in OBJ with negative (relative) indices and texture/normal slots.
  std::ostringstream obj;
  for (auto& p : v) obj << "v " << p[0] << ' ' << p[1] << ' ' << p[2] << "\n";
  obj << "vt 0 0\nvn 0 0 1\n";
  for (auto& face : q) {
    obj << "f";
    for (int i : face) obj << ' ' << (i - 8) << "/1/1";
    obj << "\n";
  }
  write_text(dir + "/cube_quads.obj", obj.str());
  Mesh mo = load_mesh(dir + "/cube_quads.obj", &r);
  CHECK(r.declared_faces == 6);
  CHECK(mo.n_faces() == 12);
  CHECK(validate_mesh(mo).closed);
}

TEST_CASE("several components and an open mesh", "[mesh][io]") {
  const std::string dir = scratch_dir("io_components");
  Mesh two = tetrahedron();
  append(two, icosphere(1, 1.0, Vec3(5, 0, 0)));
  save_mesh(two, dir + "/two.off");
  Mesh m = load_mesh(dir + "/two.off");
  ValidationReport v = validate_mesh(m);
  CHECK(v.components == 2);
  CHECK(v.genus == 0);
  CHECK(v.euler == 4);
  CHECK(v.closed);

  save_mesh(grid(5, 4), dir + "/grid.obj");
  Mesh g = load_mesh(dir + "/grid.obj");
  v = validate_mesh(g);
  CHECK(v.boundary_loops == 1);
  REQUIRE(v.component_details.size() == 1);
  CHECK(v.component_details[0].boundary_loop_edges == std::vector<int>{2 * (4 + 3)});
  CHECK_FALSE(v.closed);
  CHECK(v.genus == 0);
}

TEST_CASE("every format round-trips", "[mesh][io]") {
  const std::string dir = scratch_dir("io_roundtrip");
  Mesh t = torus(2.0, 0.5, 24, 12);
  for (const char* ext : {"off", "obj", "ply", "stl", "om"})
    for (bool binary : {true, false}) {
      const std::string path = dir + "/torus_" + (binary ? "b." : "t.") + ext;
      INFO(path);
      save_mesh(t, path, SaveParams{binary});
      LoadReport r;
      Mesh m = load_mesh(path, &r);
      CHECK(m.n_vertices() == t.n_vertices());
      CHECK(m.n_faces() == t.n_faces());
      CHECK(r.declared_faces == t.n_faces());
      CHECK(r.dropped_faces == 0);
      const ValidationReport v = validate_mesh(m);
      CHECK(v.genus == 1);
      CHECK(v.closed);
      CHECK(r.flipped_faces == 0);
      if (std::string(ext) == "stl") {
        CHECK(r.merged_vertices == 3 * t.n_faces() - t.n_vertices());
        CHECK(r.format == (binary ? "stl-binary" : "stl-ascii"));
      } else {
        // Exact coordinates (shortest round-trip text or binary doubles).
        double err = 0;
        for (auto vh : t.vertices()) err = std::max(err, (t.point(vh) - m.point(VertexHandle(vh.idx()))).norm());
        CHECK(err == 0.0);
      }
      if (std::string(ext) == "ply") CHECK(r.format == (binary ? "ply-binary" : "ply-ascii"));
    }
}

TEST_CASE("big-endian binary PLY with extra properties and elements", "[mesh][io]") {
  const std::string dir = scratch_dir("io_ply");
  std::string h =
      "ply\nformat binary_big_endian 1.0\ncomment test\nelement vertex 4\nproperty float x\nproperty float y\n"
      "property float z\nproperty uchar red\nelement face 4\nproperty uchar flags\nproperty list uchar uint "
      "vertex_indices\nelement extra 2\nproperty list uchar short junk\nend_header\n";
  auto be = [](auto x) {
    unsigned char b[sizeof x];
    std::memcpy(b, &x, sizeof x);
    std::reverse(b, b + sizeof x);
    return std::string(reinterpret_cast<char*>(b), sizeof x);
  };
  std::string body;
  for (auto& p : tetra_points()) {
    for (double c : p) body += be(static_cast<float>(c));
    body += '\x07';
  }
  for (auto& f : tetra_faces()) {
    body += '\x01';
    body += '\x03';
    for (int i : f) body += be(static_cast<std::uint32_t>(i));
  }
  body += '\x01' + be(std::int16_t(5));
  body += '\x00';
  write_text(dir + "/tetra_be.ply", h + body);
  LoadReport r;
  Mesh m = load_mesh(dir + "/tetra_be.ply", &r);
  CHECK(m.n_vertices() == 4);
  CHECK(m.n_faces() == 4);
  CHECK(m.point(VertexHandle(1))[1] == -1.0);
  CHECK(validate_mesh(m).closed);
  // Truncated: drop the last bytes of the face data.
  write_text(dir + "/tetra_trunc.ply", h + body.substr(0, body.size() - 12));
  CHECK(load_error(dir + "/tetra_trunc.ply").find("truncated PLY") != std::string::npos);
}

TEST_CASE(".om keeps published properties", "[mesh][io]") {
  const std::string dir = scratch_dir("io_om");
  Mesh m = icosphere(1);
  {
    auto h = publish(m, attr::mean_curvature);
    for (auto v : m.vertices()) h[v] = 0.25 * v.idx();
    auto c = publish(m, attr::face_component);
    for (auto f : m.faces()) c[f] = f.idx() % 3;
  }
  save_mesh(m, dir + "/sphere.om");
  LoadReport r;
  Mesh n = load_mesh(dir + "/sphere.om", &r);
  CHECK(r.format == "om");
  CHECK(r.declared_faces == m.n_faces());
  REQUIRE(has(n, attr::mean_curvature));
  REQUIRE(has(n, attr::face_component));
  auto h = require(n, attr::mean_curvature);
  auto c = require(n, attr::face_component);
  bool same = true;
  for (auto v : n.vertices()) same = same && h[v] == 0.25 * v.idx();
  for (auto f : n.faces()) same = same && c[f] == f.idx() % 3;
  CHECK(same);
  // A corrupted .om is rejected, not crashed on.
  std::ifstream in(dir + "/sphere.om", std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  write_text(dir + "/cut.om", bytes.substr(0, bytes.size() / 3));
  CHECK(load_error(dir + "/cut.om").find("truncated or corrupt .om") != std::string::npos);
}

TEST_CASE("save rejects unknown extensions and unwritable paths", "[mesh][io]") {
  Mesh t = tetrahedron();
  CHECK_THROWS_AS(save_mesh(t, scratch_dir("io_save") + "/x.xyz"), InvalidInputError);
  CHECK_THROWS_AS(save_mesh(t, "/nonexistent_dir_reeb/x.off"), InvalidInputError);
}

TEST_CASE("hostile headers are rejected cleanly", "[mesh][io]") {
  const std::string dir = scratch_dir("io_hostile");
  const std::vector<std::pair<std::string, std::string>> files = {
      {"huge_counts.off", "OFF\n9223372036854775807 9223372036854775807 0\n0 0 0\n"},
      {"negative_count.off", "OFF\n-3 1 0\n"},
      {"huge_face.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n1000000000 0 1 2\n"},
      {"two_coords.off", "OFF\n3 1 0\n0 0\n1 0 0\n0 1 0\n3 0 1 2\n"},
      {"huge_coordinate.off", "OFF\n3 1 0\n1e300 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"},
      {"overflow_coordinate.off", "OFF\n3 1 0\n1e999 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"},
      {"huge_element.ply",
       "ply\nformat binary_little_endian 1.0\nelement vertex 4611686018427387904\nproperty double x\n"
       "property double y\nproperty double z\nend_header\n"},
      {"no_end_header.ply", "ply\nformat ascii 1.0\nelement vertex 3\n"},
      {"ascii_list_too_long.ply",
       "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
       "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n200 0 1 2\n"},
      {"faces_only.obj", "f 1 2 3\n"},
      {"index_zero.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n"},
      {"text.stl", "solid x\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n"},
      {"garbage.stl", "solid x\nhello world\n"},
      {"short.om", "OM"},
  };
  for (const auto& [name, text] : files) {
    INFO(name);
    const std::string path = dir + "/" + name;
    write_text(path, text);
    CHECK_THROWS_AS(load_mesh(path), InvalidInputError);
  }
  CHECK(load_error(dir + "/huge_coordinate.off").find("beyond 1e150") != std::string::npos);
  CHECK(load_error(dir + "/overflow_coordinate.off").find("non-finite") != std::string::npos);
}
