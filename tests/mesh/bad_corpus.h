#pragma once
// The corpus of bad and repairable files of issue 2 item 3, generated into a
// scratch folder by the tests (never shipped).

#include <array>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "test_support.h"

namespace reeb::test {

struct CorpusCase {
  std::string name;        // file name inside the scratch folder
  std::string contents;
  bool rejected;           // true: InvalidInputError / exit 1
  std::string message;     // substring of the error message (rejected) or of a repair / drop line
};

inline std::string off_text(const std::vector<std::array<double, 3>>& v, const std::vector<std::vector<int>>& f) {
  std::ostringstream o;
  o << "OFF\n" << v.size() << ' ' << f.size() << " 0\n";
  for (auto& p : v) o << p[0] << ' ' << p[1] << ' ' << p[2] << '\n';
  for (auto& face : f) {
    o << face.size();
    for (int i : face) o << ' ' << i;
    o << '\n';
  }
  return o.str();
}

inline std::vector<std::array<double, 3>> tetra_points() { return {{{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}}}; }
inline std::vector<std::vector<int>> tetra_faces() { return {{0, 1, 2}, {0, 3, 1}, {0, 2, 3}, {1, 3, 2}}; }

/// Möbius strip: a band of n quads (as triangles) closed with a half twist.
inline std::string moebius_off(int n) {
  std::vector<std::array<double, 3>> v;
  for (int i = 0; i < n; ++i) {
    const double u = 2 * M_PI * i / n;
    for (int s = -1; s <= 1; s += 2) {
      const double w = 0.3 * s;
      v.push_back({(1 + w * std::cos(u / 2)) * std::cos(u), (1 + w * std::cos(u / 2)) * std::sin(u), w * std::sin(u / 2)});
    }
  }
  std::vector<std::vector<int>> f;
  for (int i = 0; i < n; ++i) {
    const int t = 2 * i, b = 2 * i + 1;
    int nt = 2 * (i + 1), nb = 2 * (i + 1) + 1;
    if (i == n - 1) {  // the half twist: top meets bottom
      nt = 1;
      nb = 0;
    }
    f.push_back({t, b, nb});
    f.push_back({t, nb, nt});
  }
  return off_text(v, f);
}

inline std::vector<CorpusCase> bad_corpus() {
  std::vector<CorpusCase> c;
  c.push_back({"empty.off", "", true, "empty file"});
  {
    std::mt19937 rng(12345);
    std::string bytes(4096, '\0');
    for (auto& ch : bytes) ch = static_cast<char>(rng() & 0xff);
    c.push_back({"random.off", bytes, true, "not an OFF file"});
    c.push_back({"random.ply", bytes, true, "not a PLY file"});
    c.push_back({"random.stl", bytes, true, "not an STL file"});
  }
  {
    std::string full = off_text(tetra_points(), tetra_faces());
    c.push_back({"truncated.off", full.substr(0, full.size() - 14), true, "truncated OFF"});
  }
  c.push_back({"index_out_of_range.off", off_text(tetra_points(), {{0, 1, 2}, {0, 3, 1}, {0, 2, 3}, {1, 3, 7}}), true,
               "references vertex 7, out of range"});
  {
    std::string t = off_text(tetra_points(), tetra_faces());
    t.replace(t.find("-1 1 -1"), 7, "-1 nan -1");
    c.push_back({"nan_coordinate.off", t, true, "non-finite coordinate"});
  }
  c.push_back({"edge_three_faces.off",
               off_text({{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}}}, {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}}),
               true, "non-manifold edge"});
  c.push_back({"bowtie.off",
               off_text({{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {-1, 0, 0}, {-1, -1, 0}}}, {{0, 1, 2}, {0, 3, 4}}), true,
               "non-manifold vertex 0"});
  c.push_back({"moebius.off", moebius_off(12), true, "non-orientable"});
  {
    auto f = tetra_faces();
    std::swap(f[2][1], f[2][2]);
    c.push_back({"one_flipped_face.off", off_text(tetra_points(), f), false, "flipped 1 face"});
  }
  {
    auto v = tetra_points();
    v.push_back({5, 5, 5});
    v.push_back({6, 6, 6});
    c.push_back({"isolated_vertices.off", off_text(v, tetra_faces()), false, "removed 2 unreferenced vertices"});
  }
  c.push_back({"zero_area_faces.off",
               off_text({{{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {1, 1, 0}}}, {{0, 1, 3}, {1, 2, 3}, {0, 2, 1}}), false, ""});
  c.push_back({"no_faces.off", "OFF\n3 0 0\n0 0 0\n1 0 0\n0 1 0\n", true, "no faces"});
  c.push_back({"unknown_format.xyz", "1 2 3\n", true, "unknown mesh format"});
  c.push_back({"only_degenerate.off", "OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n2 0 1\n3 0 0 1\n", true, "no usable faces"});
  return c;
}

}  // namespace reeb::test
