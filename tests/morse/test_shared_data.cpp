#include <catch2/catch.hpp>

#include <filesystem>
#include <sstream>

#include "reeb/mesh/attributes.h"
#include "reeb/mesh/cap.h"
#include "reeb/mesh/io.h"
#include "reeb/morse/morse.h"
#include "test_support.h"

using namespace reeb;
using namespace reeb::morse;
namespace fs = std::filesystem;

namespace {

std::vector<std::string> shared_meshes(const std::string& data) {
  std::vector<std::string> files;
  for (const char* dir : {"cgal", "psb/off"})
    for (const auto& e : fs::directory_iterator(data + "/" + dir))
      if (e.path().extension() == ".off") files.push_back(e.path().string());
  files.push_back(data + "/anim/horse-gallop/0001.obj");
  files.push_back(data + "/anim/cylinder-all/cylinder.obj");
  std::sort(files.begin(), files.end());
  return files;
}

}  // namespace

// Issue 4 item 4 on real meshes: after the flood, one minimum per component and
// Morse-Euler on every mesh of ../shared/data (open meshes capped first); the
// maxima of f are exactly the feature vertices.
TEST_CASE("morse function: one minimum per component and Morse-Euler on every shared mesh", "[morse][data]") {
  REEB_REQUIRE_SHARED_DATA(data);
  std::ostringstream table;
  int mismatched = 0;
  for (const auto& path : shared_meshes(data)) {
    if (!fs::exists(path)) continue;
    Mesh m = load_mesh(path);
    bool open = false;
    for (auto h : m.halfedges()) open = open || m.is_boundary(h);
    if (open) cap_boundaries(m);
    for (auto h : m.halfedges()) REQUIRE_FALSE(m.is_boundary(h));
    const int chi = static_cast<int>(m.n_vertices()) - static_cast<int>(m.n_edges()) + static_cast<int>(m.n_faces());
    const MorseResult r = compute_morse_function(m);
    INFO(path);
    CHECK(r.critical.minima == static_cast<int>(r.components.size()));
    CHECK(r.critical.minima - r.critical.saddles + r.critical.maxima == chi);
    auto feat = require(m, attr::morse_feature);
    int max_not_feature = 0, feature_not_max = 0;
    for (auto v : m.vertices()) {
      const bool is_max = r.critical.type[v.idx()] == CriticalType::maximum;
      max_not_feature += is_max && !feat[v];
      feature_not_max += !is_max && feat[v];
    }
    // Features are never adjacent, so every feature is a maximum of f and
    // nothing else is (issue 4 item 4; elk and spool failed before that rule).
    CHECK(max_not_feature == 0);
    CHECK(feature_not_max == 0);
    if (max_not_feature || feature_not_max) ++mismatched;
    table << fs::path(path).filename().string() << ": V " << m.n_vertices() << ", chi " << chi << ", features "
          << r.features.size() << ", maxima " << r.critical.maxima << ", saddles " << r.critical.saddles
          << ", maxima that are not features " << max_not_feature << ", features that are not maxima "
          << feature_not_max << "\n";
  }
  WARN(table.str() << "meshes where maxima != features: " << mismatched);
}
