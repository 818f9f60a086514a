#include <chrono>
#include <exception>
#include <memory>
#include <thread>

#include "reeb/mesh/attributes.h"
#if __has_include("reeb/mesh/cap.h")
#include "reeb/mesh/cap.h"
#define REEB_SKELETON_HAS_CAP 1
#endif
#include "reeb/mesh/curvature.h"
#include "reeb/mesh/errors.h"
#include "reeb/mesh/threads.h"
#include "reeb/morse/morse.h"
#include "reeb/reebgraph/reeb_graph.h"
#include "reeb/skeleton/denoise.h"
#include "reeb/skeleton/inside.h"
#include "reeb/skeleton/skeleton.h"

namespace reeb::skeleton {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// Below this many vertices the curvature is computed before the Morse stage
// instead of beside it (a thread start costs ~50 us, the curvature of 2000
// vertices about as much).
constexpr std::size_t kOverlapMinVertices = 2000;

bool has_boundary(const Mesh& mesh) {
  for (auto h : mesh.halfedges())
    if (mesh.is_boundary(h)) return true;
  return false;
}

}  // namespace

ControlSkeleton extract_skeleton(Mesh& mesh, const PipelineParams& params, StageTimes* times) {
  if (mesh.n_faces() == 0) throw InvalidInputError("extract_skeleton: the mesh has no faces");
  StageTimes t;
  auto t0 = Clock::now();
  const bool open = has_boundary(mesh);
  std::unique_ptr<Mesh> capped;
  if (open) {
#ifdef REEB_SKELETON_HAS_CAP
    capped = std::make_unique<Mesh>(mesh);
    cap_boundaries(*capped);
#else
    throw InvalidInputError("extract_skeleton: the mesh has boundaries and this build cannot cap them");
#endif
  }
  Mesh& work = capped ? *capped : mesh;
  t.cap = seconds_since(t0);

  // The curvature and the Morse function only read positions and connectivity,
  // so on meshes of some size the curvature runs on a second thread beside the
  // Morse stage (whose sequential steps leave a core idle); it is published
  // after both have finished. Same results as one after the other. The same
  // thread then builds keep_inside's index: its faces are gathered here, before
  // the thread starts, so that the thread reads only the point array while the
  // Morse stage publishes its attributes.
  t0 = Clock::now();
  CurvatureJob curv(work);
  std::vector<double> ci_denoised;  // the contour field when params.curvature_denoise > 0
  if (params.curvature_denoise > 0) ci_denoised = denoised_curvature_index(work, params.curvature_denoise);
  const bool overlap = work.n_vertices() >= kOverlapMinVertices && std::thread::hardware_concurrency() != 1;
  std::thread curv_thread;
  std::exception_ptr curv_error;
  double curv_wall = 0;
  std::unique_ptr<SurfaceIndex> index;
  SurfaceIndex::Faces index_faces;
  if (overlap) {
    if (params.keep_inside) index_faces = SurfaceIndex::gather(work);
    curv_thread = std::thread([&] {
      const auto c0 = Clock::now();
      try {
        curv.run();
        curv_wall = seconds_since(c0);  // StageTimes::curvature: the curvature only
        if (params.keep_inside) index = std::make_unique<SurfaceIndex>(std::move(index_faces));
      } catch (...) {
        curv_error = std::current_exception();
      }
    });
    detail::place_beside(curv_thread);
  } else {
    curv.run();
  }
  t.curvature = seconds_since(t0);

  t0 = Clock::now();
  morse::MorseParams mp;
  mp.epsilon = params.epsilon;
  mp.progress = params.progress;
  mp.classify = false;  // the Reeb graph's sweep finds the critical points itself
  try {
    morse::compute_morse_function(work, mp);
  } catch (...) {
    if (overlap) curv_thread.join();
    throw;
  }
  t.morse = seconds_since(t0);
  t0 = Clock::now();
  if (overlap) {
    curv_thread.join();
    if (curv_error) std::rethrow_exception(curv_error);
  }
  curv.publish(work);
  t.curvature += curv_wall + seconds_since(t0);

  t0 = Clock::now();
  auto ci_prop = require(work, attr::curvature_index);
  std::vector<double> ci(work.n_vertices());
  if (!ci_denoised.empty()) ci.swap(ci_denoised);
  else
    for (auto v : work.vertices()) ci[v.idx()] = ci_prop[v];
  reebgraph::ReebParams rp;
  rp.fields = {&ci};
  rp.progress = params.progress;
  rp.charts = false;  // the skeleton reads arcs, nodes and contour summaries, never the charts
  reebgraph::ReebGraph graph = reebgraph::compute_reeb_graph(work, rp);
  t.reeb = seconds_since(t0);

  t0 = Clock::now();
  SkeletonParams sp = params.skeleton;
  if (!sp.progress) sp.progress = params.progress;
  ControlSkeleton sk = compute_skeleton(work, graph, sp);
  if (params.keep_inside) {
    if (index) keep_inside(*index, sk);
    else keep_inside(work, sk);
  }
  if (open) {
    // Report on the original vertices only (cap vertices are dropped).
    auto orig = require(work, attr::original_vertex);
    std::vector<int> bone(mesh.n_vertices(), -1);
    std::vector<Vec3> point(mesh.n_vertices(), Vec3(0, 0, 0));
    for (auto v : work.vertices()) {
      int o = orig[v];
      if (o < 0 || o >= static_cast<int>(mesh.n_vertices())) continue;
      bone[o] = sk.vertex_bone[v.idx()];
      point[o] = sk.vertex_point[v.idx()];
    }
    sk.vertex_bone = std::move(bone);
    sk.vertex_point = std::move(point);
    auto bone_prop = publish(mesh, attr::skeleton_bone);
    for (auto v : mesh.vertices()) bone_prop[v] = sk.vertex_bone[v.idx()];
  }
  t.skeleton = seconds_since(t0);
  if (times) *times = t;
  return sk;
}

}  // namespace reeb::skeleton
