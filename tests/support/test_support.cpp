#include "test_support.h"

#include "reeb/shapes/primitives.h"

#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdlib>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

namespace fs = std::filesystem;

namespace reeb::test {

std::optional<std::string> shared_data() {
  fs::path p(REEB_SHARED_DATA);
  if (fs::is_directory(p)) return fs::canonical(p).string();
  return std::nullopt;
}

std::string scratch_dir(const std::string& name) {
  fs::path p = fs::path(REEB_TEST_TMP) / name;
  fs::remove_all(p);
  fs::create_directories(p);
  return p.string();
}

void write_text(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The fixtures are the shapes module's primitives (shared with the benchmarks).
Mesh tetrahedron() { return shapes::tetrahedron(); }

Mesh cube() { return shapes::cube(); }

Mesh icosphere(int levels, double radius, const Vec3& center) { return shapes::icosphere(levels, radius, center); }

Mesh torus(double R, double r, int nu, int nv) { return shapes::uv_torus(R, r, nu, nv); }

Mesh grid(int nx, int ny, double w, double h) { return shapes::grid(nx, ny, w, h); }

void append(Mesh& into, const Mesh& from, const Vec3& shift) {
  std::vector<VertexHandle> map;
  map.reserve(from.n_vertices());
  for (auto v : from.vertices()) map.push_back(into.add_vertex(from.point(v) + shift));
  for (auto f : from.faces()) {
    std::vector<VertexHandle> fv;
    for (auto v : from.fv_range(f)) fv.push_back(map[v.idx()]);
    into.add_face(fv);
  }
}

RunResult run_reebtool(const std::string& args) {
#ifdef REEBTOOL_PATH
  static int counter = 0;
  std::string dir = std::string(REEB_TEST_TMP) + "/run";
  fs::create_directories(dir);
  std::string base = dir + "/" + std::to_string(::getpid()) + "_" + std::to_string(counter++);
  std::string cmd = std::string("'") + REEBTOOL_PATH + "' " + args + " >'" + base + ".out' 2>'" + base + ".err' </dev/null";
  int status = std::system(cmd.c_str());
  RunResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.out = read_text(base + ".out");
  r.err = read_text(base + ".err");
  fs::remove(base + ".out");
  fs::remove(base + ".err");
  return r;
#else
  (void)args;
  throw std::runtime_error("run_reebtool: this build has no reebtool");
#endif
}

}  // namespace reeb::test
