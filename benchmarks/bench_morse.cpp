// bench_morse: per-step timings of the Morse function (features + f),
// single thread, median of repeated runs, on generated meshes of growing size
// and on any mesh files given on the command line.
//   bench_morse [--repeats N] [--dijkstra] [mesh files...]

#include <algorithm>
#include <array>
#include <ctime>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <string>
#include <vector>

#include "reeb/mesh/io.h"
#include "reeb/morse/morse.h"

using namespace reeb;

namespace {

// Icosphere with `levels` subdivisions, pushed out along `arms` directions
// (a star: one protrusion per direction).
Mesh star_sphere(int levels, int arms) {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Vec3> pts = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                           {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  std::vector<std::array<int, 3>> tris = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},  {0, 7, 10}, {0, 10, 11},
                                          {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                          {3, 9, 4},  {3, 4, 2},  {3, 2, 6},  {3, 6, 8},  {3, 8, 9},
                                          {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},  {9, 8, 1}};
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
  std::vector<Vec3> dirs;
  for (int k = 0; k < arms; ++k) {  // spiral directions
    const double z = 1 - 2 * (k + 0.5) / arms, r = std::sqrt(1 - z * z), phi = k * 2.399963;
    dirs.emplace_back(r * std::cos(phi), r * std::sin(phi), z);
  }
  Mesh m;
  std::vector<VertexHandle> vh;
  for (auto& p : pts) {
    double s = 1;
    for (auto& d : dirs) s += 1.5 * std::pow(std::max(0.0, p | d), 12);
    vh.push_back(m.add_vertex(p * s));
  }
  for (auto& f : tris) m.add_face(vh[f[0]], vh[f[1]], vh[f[2]]);
  return m;
}

Mesh torus(double R, double r, int nu, int nv) {
  Mesh m;
  std::vector<VertexHandle> vh;
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      const double u = 2 * M_PI * i / nu, v = 2 * M_PI * j / nv;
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

double cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

void run(const std::string& name, Mesh& mesh, int repeats, geodesics::Method method) {
  morse::MorseParams p;
  p.method = method;
  std::vector<std::vector<double>> t(8);
  morse::MorseResult r;
  for (int i = 0; i < repeats; ++i) {
    const double start = cpu_seconds();
    r = morse::compute_morse_function(mesh, p);
    const double total = cpu_seconds() - start;  // includes publishing the properties
    const auto& s = r.timings;
    const double steps[8] = {s.setup, s.diameter, s.extrema, s.intersection, s.initial, s.flood, s.classify, total};
    for (int k = 0; k < 8; ++k) t[k].push_back(1e3 * steps[k]);
  }
  std::printf("%-28s %9zu %9zu %4zu | %7.1f %8.1f %7.1f %7.1f %7.1f %7.1f %7.1f | %8.1f\n", name.c_str(),
              mesh.n_vertices(), mesh.n_faces(), r.features.size(), median(t[0]), median(t[1]), median(t[2]),
              median(t[3]), median(t[4]), median(t[5]), median(t[6]), median(t[7]));
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  int repeats = 5;
  bool big = true;
  geodesics::Method method = geodesics::Method::fast_marching;
  std::vector<std::string> files;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--repeats") && i + 1 < argc)
      repeats = std::max(1, std::atoi(argv[++i]));
    else if (!std::strcmp(argv[i], "--dijkstra"))
      method = geodesics::Method::dijkstra;
    else if (!std::strcmp(argv[i], "--small"))
      big = false;
    else
      files.push_back(argv[i]);
  }
  std::printf("method %s, median of %d runs, CPU milliseconds of the thread, single thread\n",
              method == geodesics::Method::dijkstra ? "dijkstra" : "fast marching", repeats);
  std::printf("%-28s %9s %9s %4s | %7s %8s %7s %7s %7s %7s %7s | %8s\n", "mesh", "vertices", "faces", "feat",
              "setup", "diameter", "extrema", "inters", "f_I", "flood", "classif", "total");
  try {
    if (files.empty()) {
      Mesh a = torus(3.0, 1.0, 250, 100);
      run("torus 250x100", a, repeats, method);
      Mesh b = star_sphere(6, 6);
      run("star6 icosphere(6)", b, repeats, method);
      if (big) {
        Mesh c = star_sphere(8, 6);
        run("star6 icosphere(8)", c, std::max(1, repeats / 2), method);
        Mesh d = torus(3.0, 1.0, 1000, 500);
        run("torus 1000x500", d, std::max(1, repeats / 2), method);
      }
    }
    for (const auto& f : files) {
      Mesh m = load_mesh(f);
      run(f.substr(f.find_last_of('/') + 1), m, repeats, method);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_morse: %s\n", e.what());
    return 1;
  }
  return 0;
}
