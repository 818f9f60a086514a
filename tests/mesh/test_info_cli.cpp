// reebtool info: the bad-file corpus through the CLI, and --json counts on
// every mesh of ../shared/data checked against independent counts computed
// here (a separate tiny parser + union-find), issue 2 items 2, 3 and 5.
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <numeric>
#include <sstream>
#include <unordered_map>

#include "bad_corpus.h"
#include "reeb/mesh/cap.h"
#include "reeb/mesh/io.h"
#include "reeb/mesh/validate.h"
#include "test_support.h"

using namespace reeb;
using namespace reeb::test;
namespace fs = std::filesystem;

namespace {

struct UnionFind {
  std::vector<int> parent;
  explicit UnionFind(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  int find(int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  }
  void unite(int a, int b) { parent[find(a)] = find(b); }
};

/// Counts from the file itself, sharing no code with the library.
struct Independent {
  long vertices = 0;      // referenced vertices
  long triangles = 0;     // sum over polygons of (n - 2)
  long components = 0;
  long boundary_loops = 0;
  long boundary_edges = 0;
  long euler = 0;
  long genus = 0;
  std::vector<long> loop_lengths;  // sorted
};

std::vector<std::vector<long>> read_polygons(const std::string& path, long& nverts) {
  std::ifstream in(path);
  std::vector<std::vector<long>> polys;
  const bool obj = path.size() > 4 && path.substr(path.size() - 4) == ".obj";
  std::string line;
  nverts = 0;
  if (obj) {
    while (std::getline(in, line)) {
      std::istringstream ls(line);
      std::string key;
      ls >> key;
      if (key == "v") ++nverts;
      if (key == "f") {
        std::vector<long> p;
        std::string tok;
        while (ls >> tok) p.push_back(std::stol(tok.substr(0, tok.find('/'))) - 1);
        polys.push_back(p);
      }
    }
  } else {
    std::vector<std::string> toks;
    while (std::getline(in, line)) {
      line = line.substr(0, line.find('#'));
      std::istringstream ls(line);
      std::string t;
      std::vector<std::string> row;
      while (ls >> t) row.push_back(t);
      if (!row.empty()) toks.insert(toks.end(), row.begin(), row.end()), toks.push_back("\n");
    }
    std::size_t k = 0;
    auto next_line = [&] {
      std::vector<std::string> row;
      while (k < toks.size() && toks[k] != "\n") row.push_back(toks[k++]);
      ++k;
      return row;
    };
    auto head = next_line();
    std::vector<std::string> counts(head.begin() + 1, head.end());
    if (counts.empty()) counts = next_line();
    nverts = std::stol(counts[0]);
    const long nf = std::stol(counts[1]);
    for (long i = 0; i < nverts; ++i) next_line();
    for (long i = 0; i < nf; ++i) {
      auto row = next_line();
      const long n = std::stol(row[0]);
      std::vector<long> p;
      for (long j = 1; j <= n; ++j) p.push_back(std::stol(row[j]));
      polys.push_back(p);
    }
  }
  return polys;
}

Independent count(const std::string& path) {
  long nv = 0;
  const auto polys = read_polygons(path, nv);
  Independent r;
  std::vector<char> used(nv, 0);
  UnionFind uf(nv);
  std::map<std::pair<long, long>, int> edges;
  for (const auto& p : polys) {
    r.triangles += static_cast<long>(p.size()) - 2;
    for (std::size_t i = 0; i < p.size(); ++i) {
      const long a = p[i], b = p[(i + 1) % p.size()];
      used[a] = 1;
      uf.unite(static_cast<int>(a), static_cast<int>(b));
      ++edges[{std::min(a, b), std::max(a, b)}];
    }
  }
  // Per component: V, E, F (polygons: triangulating changes E and F alike), boundary.
  std::map<int, long> cv, ce, cf, cb;
  for (long v = 0; v < nv; ++v)
    if (used[v]) {
      ++r.vertices;
      ++cv[uf.find(static_cast<int>(v))];
    }
  for (const auto& p : polys) ++cf[uf.find(static_cast<int>(p[0]))];
  UnionFind loops(nv);
  std::map<long, int> bdeg;
  for (const auto& [e, k] : edges) {
    ++ce[uf.find(static_cast<int>(e.first))];
    if (k == 1) {
      ++r.boundary_edges;
      loops.unite(static_cast<int>(e.first), static_cast<int>(e.second));
      ++bdeg[e.first];
      ++bdeg[e.second];
    }
  }
  std::map<int, long> loop_len;
  for (const auto& [e, k] : edges)
    if (k == 1) ++loop_len[loops.find(static_cast<int>(e.first))];
  for (const auto& [v, d] : bdeg) REQUIRE(d == 2);  // simple loops only, so loops = boundary components
  for (const auto& [root, len] : loop_len) {
    ++cb[uf.find(root)];
    r.loop_lengths.push_back(len);
  }
  std::sort(r.loop_lengths.begin(), r.loop_lengths.end());
  r.components = static_cast<long>(cv.size());
  for (const auto& [c, v] : cv) {
    const long chi = v - ce[c] + cf[c];
    const long b = cb.count(c) ? cb[c] : 0;
    REQUIRE((2 - chi - b) % 2 == 0);
    r.euler += chi;
    r.genus += (2 - chi - b) / 2;
    r.boundary_loops += b;
  }
  return r;
}

std::vector<std::string> shared_meshes(const std::string& data) {
  std::vector<std::string> files;
  auto add_dir = [&](const fs::path& dir, const std::string& ext, bool recursive) {
    if (!fs::is_directory(dir)) return;
    if (recursive) {
      for (auto& e : fs::recursive_directory_iterator(dir))
        if (e.is_regular_file() && e.path().extension() == ext) files.push_back(e.path().string());
    } else {
      for (auto& e : fs::directory_iterator(dir))
        if (e.is_regular_file() && e.path().extension() == ext) files.push_back(e.path().string());
    }
  };
  add_dir(fs::path(data) / "cgal", ".off", false);
  add_dir(fs::path(data) / "psb" / "off", ".off", false);
  add_dir(fs::path(data) / "anim" / "horse-gallop", ".obj", false);
  add_dir(fs::path(data) / "anim" / "cylinder-all", ".obj", true);
  std::sort(files.begin(), files.end());
  return files;
}

}  // namespace

TEST_CASE("reebtool info on the bad-file corpus", "[mesh][cli]") {
  const std::string dir = scratch_dir("cli_corpus");
  for (const auto& c : bad_corpus()) {
    const std::string path = dir + "/" + c.name;
    write_text(path, c.contents);
    INFO(c.name);
    const RunResult r = run_reebtool("info --json '" + path + "'");
    if (c.rejected) {
      CHECK(r.exit_code == 1);
      CHECK(r.out.empty());
      // Exactly one line on stderr naming the file and the problem.
      CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
      CHECK(r.err.find(path) != std::string::npos);
      CHECK(r.err.find(c.message) != std::string::npos);
    } else {
      REQUIRE(r.exit_code == 0);
      const auto j = nlohmann::json::parse(r.out);
      CHECK(j["dropped_faces"] == 0);
      if (!c.message.empty()) {
        bool found = false;
        for (const auto& line : j["repairs"]) found = found || line.get<std::string>().find(c.message) != std::string::npos;
        CHECK(found);
      }
      if (c.name == "zero_area_faces.off") CHECK(j["degenerate_faces"] == 1);
      if (c.name == "isolated_vertices.off") CHECK(j["vertices"] == 4);
      if (c.name == "one_flipped_face.off") CHECK(j["closed"] == true);
    }
  }
  // The human-readable summary and a usage error.
  const RunResult plain = run_reebtool("info '" + dir + "/one_flipped_face.off'");
  CHECK(plain.exit_code == 0);
  CHECK(plain.out.find("genus 0") != std::string::npos);
  CHECK(plain.out.find("flipped 1 face") != std::string::npos);
  CHECK(run_reebtool("info").exit_code == 2);
}

TEST_CASE("reebtool: a non-finite number for any option is a usage error naming the option", "[mesh][cli]") {
  // CLI11's range checks let NaN through; main() rejects every non-finite option value before a command runs.
  const std::string mesh = "'" + scratch_dir("nan_option") + "/none.off'";  // never read
  for (const std::string& args : {"skeleton " + mesh + " --root-merge nan", "skeleton " + mesh + " --delta inf",
                                  "skeleton " + mesh + " --section-bend -nan", "features " + mesh + " --epsilon nan", "skeleton " + mesh + " --cutoff 1e999"}) {
    INFO(args);
    const RunResult r = run_reebtool(args);
    CHECK(r.exit_code == 2);
    CHECK(r.err.find("not a finite number") != std::string::npos);
    CHECK(r.err.find("--") != std::string::npos);
  }
  // A finite value still reaches the command (which then fails on the missing file, exit 1).
  CHECK(run_reebtool("skeleton " + mesh + " --root-merge 1").exit_code == 1);
}

TEST_CASE("reebtool info --json counts on every shared mesh match independent counts", "[mesh][cli][data]") {
  REEB_REQUIRE_SHARED_DATA(data);
  const auto files = shared_meshes(data);
  CHECK(files.size() >= 9 + 38 + 12);
  for (const auto& path : files) {
    INFO(path);
    const Independent ind = count(path);
    const RunResult r = run_reebtool("info --json '" + path + "'");
    REQUIRE(r.exit_code == 0);
    const auto j = nlohmann::json::parse(r.out);
    CHECK(j["vertices"].get<long>() == ind.vertices);
    CHECK(j["faces"].get<long>() == ind.triangles);
    CHECK(j["components"].get<long>() == ind.components);
    CHECK(j["boundary_loops"].get<long>() == ind.boundary_loops);
    CHECK(j["euler"].get<long>() == ind.euler);
    CHECK(j["genus"].get<long>() == ind.genus);
    CHECK(j["dropped_faces"].get<long>() == 0);
    CHECK(j["closed"].get<bool>() == (ind.boundary_loops == 0));
    std::vector<long> loops = j["boundary_loop_edges"].get<std::vector<long>>();
    std::sort(loops.begin(), loops.end());
    CHECK(loops == ind.loop_lengths);
    long sum_genus = 0;
    for (const auto& c : j["component_details"]) sum_genus += c["genus"].get<long>();
    CHECK(sum_genus == ind.genus);
    for (const char* key : {"vertices", "faces", "edges", "components", "boundary_loops", "euler", "genus", "closed",
                            "manifold", "orientable", "degenerate_faces", "dropped_faces", "repairs",
                            "component_details"})
      CHECK(j.contains(key));
  }
}

TEST_CASE("the horse frames load, report their hole and cap to a closed genus-0 mesh", "[mesh][cap][data]") {
  REEB_REQUIRE_SHARED_DATA(data);
  const fs::path dir = fs::path(data) / "anim" / "horse-gallop";
  std::vector<std::string> frames;
  for (auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".obj") frames.push_back(e.path().string());
  std::sort(frames.begin(), frames.end());
  REQUIRE(frames.size() == 12);
  for (const auto& f : frames) {
    INFO(f);
    LoadReport lr;
    Mesh m = load_mesh(f, &lr);
    CHECK(lr.dropped_faces == 0);
    CHECK(lr.repairs.empty());
    ValidationReport v = validate_mesh(m);
    CHECK(v.vertices == 8431);
    CHECK(v.faces == 16843);
    CHECK(v.components == 1);
    // The hole is 19 boundary edges (MANIFEST.md); they form two loops, of 16
    // and 3 edges (the independent count above agrees), so chi = 0 and genus 0.
    std::vector<int> loops = v.component_details.at(0).boundary_loop_edges;
    std::sort(loops.begin(), loops.end());
    CHECK(std::accumulate(loops.begin(), loops.end(), 0) == 19);
    CHECK(loops == std::vector<int>{3, 16});
    CHECK(v.genus == 0);
    const CapResult c = cap_boundaries(m);
    CHECK(c.faces_added == 19);
    const ValidationReport capped = validate_mesh(m);
    CHECK(capped.closed);
    CHECK(capped.manifold);
    CHECK(capped.genus == 0);
    CHECK(capped.euler == 2);
    CHECK(capped.components == 1);
    CHECK(capped_index_of_original_vertices(m).size() == 8431);
    CHECK(capped_index_of_original_faces(m).size() == 16843);
  }
}
