#pragma once
// The generated mesh series of the benchmarks: `--generate KIND:N1,N2,...` writes one OFF per
// requested size (about N triangles) into a folder. Header-only, so that bench_support itself does
// not depend on reeb::shapes.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <ostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "reeb/mesh/io.h"
#include "reeb/shapes/shapes.h"

namespace reeb::bench {

/// Resolution at which `kind` has about `triangles` triangles: the count grows as resolution^2,
/// calibrated once at a small size. Cost: one generation at resolution >= 40.
inline int target_resolution(shapes::Kind kind, double triangles) {
  shapes::ShapeParams p;
  p.kind = kind;
  p.resolution = std::max(40, shapes::min_resolution(p));
  const double t0 = static_cast<double>(shapes::generate_shape(p).mesh.n_faces());
  return static_cast<int>(std::lround(p.resolution * std::sqrt(triangles / t0)));
}

/// One mesh of a generated series.
struct GeneratedMesh {
  std::string kind;  ///< shape kind name as given in the spec
  std::string path;  ///< DIR/KIND_N.off
};

/// Parses `KIND:N1,N2,...` and writes DIR/KIND_N.off for each N, generated at the resolution that
/// gives about N triangles (never below the kind's smallest resolution). With `reuse_existing`, a
/// file already there is kept. One line per generated mesh goes to `log`.
/// Throws std::invalid_argument on a malformed spec, and what the generator or writer throws.
inline std::vector<GeneratedMesh> generate_series(const std::string& spec, const std::string& dir,
                                                  bool reuse_existing, std::ostream& log) {
  const auto colon = spec.find(':');
  if (colon == std::string::npos) throw std::invalid_argument("--generate wants KIND:N1,N2,..., got '" + spec + "'");
  const std::string kind_name = spec.substr(0, colon);
  const auto kind = shapes::parse_kind(kind_name);
  std::filesystem::create_directories(dir);
  std::vector<GeneratedMesh> out;
  std::stringstream ss(spec.substr(colon + 1));
  std::string item;
  while (std::getline(ss, item, ',')) {
    const std::string path = (std::filesystem::path(dir) / (kind_name + "_" + item + ".off")).string();
    out.push_back({kind_name, path});
    if (reuse_existing && std::filesystem::exists(path)) continue;
    shapes::ShapeParams p;
    p.kind = kind;
    p.resolution = std::max(target_resolution(kind, std::stod(item)), shapes::min_resolution(p));
    const auto t0 = std::chrono::steady_clock::now();
    auto shape = shapes::generate_shape(p);
    const double gen_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    save_mesh(shape.mesh, path);
    log << "generated " << path << ": " << shape.mesh.n_faces() << " triangles (resolution " << p.resolution
        << ") in " << gen_s << " s\n";
  }
  return out;
}

}  // namespace reeb::bench
