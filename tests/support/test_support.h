#pragma once
// Shared test helpers: where the shared data lives, small synthetic meshes
// with known answers, running reebtool.

#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "reeb/mesh/mesh.h"

namespace reeb::test {

/// ../shared/data as an absolute path, or nullopt when the folder is absent.
std::optional<std::string> shared_data();

/// A fresh scratch folder for one test (under the build tree), created empty.
std::string scratch_dir(const std::string& name);

/// Writes `text` to `path` (creating or truncating).
void write_text(const std::string& path, const std::string& text);
/// The whole content of `path` (empty when it cannot be read).
std::string read_text(const std::string& path);

/// Regular tetrahedron, closed, genus 0.
Mesh tetrahedron();
/// Axis-aligned unit cube [0,1]^3 with 12 triangles.
Mesh cube();
/// Icosahedron subdivided `levels` times and projected on a sphere of `radius`
/// (10 * 4^levels + 2 vertices).
Mesh icosphere(int levels, double radius = 1.0, const Vec3& center = Vec3(0, 0, 0));
/// Torus around the z axis with radii R > r, nu x nv vertices (closed, genus 1).
Mesh torus(double R, double r, int nu, int nv);
/// Flat grid in z = 0 over [0,w]x[0,h], nx x ny vertices, open (one boundary loop).
Mesh grid(int nx, int ny, double w = 1.0, double h = 1.0);
/// Closed surface of revolution over s in [0, 1] with radius radius(s): `rings`
/// rings of `around` vertices between two poles, outward oriented for the
/// identity placement. place(x, y, s) maps each point of the straight surface
/// about the z axis (x, y, z = s) into space, e.g. to bend it.
template <class Radius, class Place>
Mesh revolution_surface(Radius radius, int around, int rings, Place place) {
  Mesh m;
  std::vector<VertexHandle> v;
  auto bottom = m.add_vertex(place(0.0, 0.0, 0.0));
  for (int i = 1; i < rings; ++i) {
    double s = static_cast<double>(i) / rings, r = radius(s);
    for (int j = 0; j < around; ++j) {
      double a = 2 * M_PI * j / around;
      v.push_back(m.add_vertex(place(r * std::cos(a), r * std::sin(a), s)));
    }
  }
  auto top = m.add_vertex(place(0.0, 0.0, 1.0));
  auto at = [&](int ring, int j) { return v[(ring - 1) * around + j % around]; };
  for (int j = 0; j < around; ++j) m.add_face(bottom, at(1, j + 1), at(1, j));
  for (int i = 1; i + 1 < rings; ++i)
    for (int j = 0; j < around; ++j) {
      m.add_face(at(i, j), at(i, j + 1), at(i + 1, j + 1));
      m.add_face(at(i, j), at(i + 1, j + 1), at(i + 1, j));
    }
  for (int j = 0; j < around; ++j) m.add_face(top, at(rings - 1, j), at(rings - 1, j + 1));
  return m;
}
template <class Radius>
Mesh revolution_surface(Radius radius, int around, int rings) {
  return revolution_surface(radius, around, rings, [](double x, double y, double s) { return Vec3(x, y, s); });
}
/// Appends a copy of `from`, translated by `shift`, to `into` as a further
/// component (same face orientation).
void append(Mesh& into, const Mesh& from, const Vec3& shift = Vec3(0, 0, 0));

/// Result of running reebtool.
struct RunResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};
/// Runs the reebtool binary of this build with `args` (a shell-quoted string),
/// capturing stdout and stderr. Requires REEBTOOL_PATH.
RunResult run_reebtool(const std::string& args);

}  // namespace reeb::test

/// Skips the current test with a notice when ../shared/data is absent.
#define REEB_REQUIRE_SHARED_DATA(var)                                           \
  auto var##_opt = ::reeb::test::shared_data();                                 \
  if (!var##_opt) {                                                             \
    WARN("skipped: ../shared/data is absent");                                  \
    return;                                                                     \
  }                                                                             \
  const std::string var = *var##_opt
