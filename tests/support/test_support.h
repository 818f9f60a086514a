#pragma once
// Shared test helpers: where the shared data lives, small synthetic meshes
// with known answers, running reebtool.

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
