#include "test_support.h"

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

Mesh tetrahedron() {
  Mesh m;
  VertexHandle v[4] = {m.add_vertex(Vec3(1, 1, 1)), m.add_vertex(Vec3(1, -1, -1)),
                       m.add_vertex(Vec3(-1, 1, -1)), m.add_vertex(Vec3(-1, -1, 1))};
  m.add_face(v[0], v[1], v[2]);
  m.add_face(v[0], v[3], v[1]);
  m.add_face(v[0], v[2], v[3]);
  m.add_face(v[1], v[3], v[2]);
  return m;
}

Mesh cube() {
  Mesh m;
  std::vector<VertexHandle> v;
  for (int i = 0; i < 8; ++i) v.push_back(m.add_vertex(Vec3(i & 1, (i >> 1) & 1, (i >> 2) & 1)));
  // Outward-oriented quads split into triangles.
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (auto& q : quads) {
    m.add_face(v[q[0]], v[q[1]], v[q[2]]);
    m.add_face(v[q[0]], v[q[2]], v[q[3]]);
  }
  return m;
}

Mesh icosphere(int levels, double radius, const Vec3& center) {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Vec3> pts = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0},
                           {0, -1, t}, {0, 1, t}, {0, -1, -t}, {0, 1, -t},
                           {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  std::vector<std::array<int, 3>> tris = {
      {0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
      {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
      {3, 8, 9},  {4, 9, 5},  {2, 4, 11},  {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  for (auto& p : pts) p.normalize();
  for (int l = 0; l < levels; ++l) {
    std::map<std::pair<int, int>, int> mid;
    auto midpoint = [&](int a, int b) {
      auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      pts.push_back((pts[a] + pts[b]).normalized());
      return mid[key] = static_cast<int>(pts.size()) - 1;
    };
    std::vector<std::array<int, 3>> next;
    next.reserve(tris.size() * 4);
    for (auto& f : tris) {
      int a = midpoint(f[0], f[1]), b = midpoint(f[1], f[2]), c = midpoint(f[2], f[0]);
      next.push_back({f[0], a, c});
      next.push_back({f[1], b, a});
      next.push_back({f[2], c, b});
      next.push_back({a, b, c});
    }
    tris.swap(next);
  }
  Mesh m;
  std::vector<VertexHandle> vh;
  for (auto& p : pts) vh.push_back(m.add_vertex(center + radius * p));
  for (auto& f : tris) m.add_face(vh[f[0]], vh[f[1]], vh[f[2]]);
  return m;
}

Mesh torus(double R, double r, int nu, int nv) {
  Mesh m;
  std::vector<VertexHandle> vh;
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      double u = 2 * M_PI * i / nu, v = 2 * M_PI * j / nv;
      vh.push_back(m.add_vertex(
          Vec3((R + r * std::cos(v)) * std::cos(u), (R + r * std::cos(v)) * std::sin(u), r * std::sin(v))));
    }
  auto id = [&](int i, int j) { return vh[((i + nu) % nu) * nv + (j + nv) % nv]; };
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      m.add_face(id(i, j), id(i + 1, j), id(i + 1, j + 1));
      m.add_face(id(i, j), id(i + 1, j + 1), id(i, j + 1));
    }
  return m;
}

Mesh grid(int nx, int ny, double w, double h) {
  Mesh m;
  std::vector<VertexHandle> vh;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) vh.push_back(m.add_vertex(Vec3(w * i / (nx - 1), h * j / (ny - 1), 0)));
  for (int j = 0; j + 1 < ny; ++j)
    for (int i = 0; i + 1 < nx; ++i) {
      auto a = vh[j * nx + i], b = vh[j * nx + i + 1], c = vh[(j + 1) * nx + i + 1], d = vh[(j + 1) * nx + i];
      m.add_face(a, b, c);
      m.add_face(a, c, d);
    }
  return m;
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
  auto slurp = [](const std::string& p) {
    std::ifstream in(p, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  };
  r.out = slurp(base + ".out");
  r.err = slurp(base + ".err");
  fs::remove(base + ".out");
  fs::remove(base + ".err");
  return r;
#else
  (void)args;
  throw std::runtime_error("run_reebtool: this build has no reebtool");
#endif
}

}  // namespace reeb::test
