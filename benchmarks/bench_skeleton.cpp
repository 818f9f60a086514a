// bench_skeleton: end-to-end control skeleton (load included) per stage, on a
// ~50k-triangle and a >= 1M-triangle mesh (issue 6, item 6).
//
//   bench_skeleton [MESH ...]
// Without arguments: the PSB ant psb/off/81.off (12.7k triangles) and the
// horse (16.8k), refined by midpoint subdivision (each level x4 triangles) to
// 51k and 1.08M triangles, written to a temporary OFF file, then timed from the
// load on. Prints one line per mesh and stage; peak RSS at the end.
#include <sys/resource.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "reeb/mesh/io.h"
#include "reeb/skeleton/skeleton.h"

#include "bench_support.h"

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

/// 1-to-4 midpoint subdivision (flat: the shape is unchanged, only sampling).
reeb::Mesh subdivide(const reeb::Mesh& m) {
  reeb::Mesh out;
  for (auto v : m.vertices()) out.add_vertex(m.point(v));
  std::vector<int> mid(m.n_edges(), -1);
  for (auto e : m.edges()) {
    auto h = m.halfedge_handle(e, 0);
    mid[e.idx()] = out.add_vertex(0.5 * (m.point(m.from_vertex_handle(h)) + m.point(m.to_vertex_handle(h)))).idx();
  }
  for (auto f : m.faces()) {
    int c[3], e[3], k = 0;
    for (auto h : m.fh_range(f)) {
      c[k] = m.from_vertex_handle(h).idx();
      e[k] = mid[m.edge_handle(h).idx()];
      ++k;
    }
    auto V = [&](int i) { return out.vertex_handle(i); };
    out.add_face(V(c[0]), V(e[0]), V(e[2]));
    out.add_face(V(c[1]), V(e[1]), V(e[0]));
    out.add_face(V(c[2]), V(e[2]), V(e[1]));
    out.add_face(V(e[0]), V(e[1]), V(e[2]));
  }
  return out;
}

void run(const std::string& path, const std::string& label) {
  auto t0 = Clock::now();
  reeb::Mesh mesh = reeb::load_mesh(path);
  double load = std::chrono::duration<double>(Clock::now() - t0).count();
  reeb::skeleton::StageTimes t;
  auto t1 = Clock::now();
  reeb::skeleton::PipelineParams pp;
  auto sk = reeb::skeleton::extract_skeleton(mesh, pp, &t);
  double total = std::chrono::duration<double>(Clock::now() - t1).count() + load;
  std::printf("| %s | %zu | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f | %zu | %d |\n", label.c_str(),
              mesh.n_faces(), load, t.cap, t.curvature, t.morse, t.reeb, t.skeleton, total, sk.joints.size(),
              sk.count(reeb::skeleton::JointType::constriction));
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  std::printf("| mesh | triangles | load s | cap s | curvature s | morse s | reeb graph s | skeleton s | total s | joints | constrictions |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|\n");
  if (argc > 1) {
    for (int i = 1; i < argc; ++i) run(argv[i], fs::path(argv[i]).filename().string());
  } else {
    // ../shared/data relative to the project root (this file is in benchmarks/).
    const fs::path data = fs::path(__FILE__).parent_path().parent_path().parent_path() / "shared" / "data";
    if (!fs::is_directory(data)) {
      std::printf("skipped: %s is absent\n", data.c_str());
      return 0;
    }
    const fs::path tmp = fs::temp_directory_path() / ("bench_skeleton_" + std::to_string(::getpid()));
    fs::create_directories(tmp);
    struct Case {
      std::string source;
      int levels;
      std::string label;
    };
    const std::vector<Case> cases = {
        {"psb/off/81.off", 1, "PSB ant 81, 1 subdivision"},
        {"anim/horse-gallop/0001.obj", 0, "horse"},
        {"anim/horse-gallop/0001.obj", 3, "horse, 3 subdivisions"},
    };
    for (const auto& c : cases) {
      fs::path src = data / c.source;
      if (!fs::exists(src)) {
        std::printf("| %s | missing %s |\n", c.label.c_str(), src.c_str());
        continue;
      }
      reeb::Mesh m = reeb::load_mesh(src.string());
      for (int l = 0; l < c.levels; ++l) m = subdivide(m);
      fs::path file = tmp / (std::to_string(&c - cases.data()) + ".off");
      reeb::save_mesh(m, file.string());
      run(file.string(), c.label);
      fs::remove(file);
    }
    fs::remove_all(tmp);
  }
  std::printf("peak RSS: %.0f MB\n", reeb::bench::peak_rss_mb());
  return 0;
}
