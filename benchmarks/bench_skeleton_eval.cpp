// bench_skeleton_eval: the control skeleton against the ground truth of the
// generated characters (issue 6, items 1-3).
//
//   bench_skeleton_eval [--poses N] [--first SEED] [--noise X] [--resolution R] [--json out.json]
//                       [--diagnose] [--junction X] [--perimeter X] [--arcs KIND] [--minima KIND] [--rules KIND|all]
//                       [--denoise N] [--curv-smooth N] [--curv-weight W] [--cutoff F] [--delta D]
//                       [--min-depth X] [--profile KIND:TIP] [--branches KIND] [--limb-base X] [--limb-min X]
//                       [--limb-merge R] [--merge-radius R] [--base-merge-radius R] [--root-merge R] [--try NAME:key=value,...]...
//                       [--try-kinds KIND|all] [--quick] [--section X] [--sections KIND] [--section-prominence P]
//                       [--taper T] [--taper-window W] [--real MESH|gen:KIND:SEED]
//
// --branches KIND prints where each saddle's candidate joint positions lie against the true joints (sixth session);
// --limb-base / --limb-min / --limb-merge set SkeletonParams::limb_base_offset / _min_length / _merge; --quick prints
// only the main table (no f_tau / Delta / min_depth sweeps: their table cells are then 0).
// The sweeps vary one parameter of the evaluated setting (the defaults, or what the options set).
//
// --denoise N is PipelineParams::curvature_denoise (curvature index of a Taubin-smoothed copy); --curv-smooth
// smooths H and K instead (CurvatureParams::smoothing_passes); --profile prints g_hat along the arc that ends at
// that tip in every pose, its minima and where the limb's true joints project (the fifth session's study).
// --section X evaluates SkeletonParams::section_prominence = X (perpendicular cross-sections, seventh session);
// --sections KIND compares them with the f_I contours per true joint and arc (see study_sections);
// --taper T / --taper-window W set SkeletonParams::section_taper / _window (ninth session); --real MESH dumps the
// section girth per arc of a real mesh (or of a generated pose, gen:hand:3) against the thesis measure;
// --perimeter X evaluates SkeletonParams::perimeter_prominence = X; --arcs dumps, per pose and arc, every
// local minimum of g_hat near the threshold (value, depth, detector, kept or not, nearest true joint);
// --rules re-applies constriction selection rules to the kept signals and prints recall, precision and
// the pose invariance of the constriction count for each (the fourth session's stability study).
//
// For each kind (hand, humanoid, quadruped) and N random poses (seeds 1..N)
// with +-X (fraction of the bbox diagonal) vertex noise: recall (a true joint
// is found when a skeleton joint lies within 5 % of the bbox diagonal) and
// precision (a skeleton joint is correct within 5 % of a true joint or of a
// protrusion tip), which true joints are found as constrictions, the effect of
// f_tau and Delta on the number of constrictions (thesis Tables 6.1-6.2),
// the winding-number inside test, and pose invariance of the joint counts.
#if __has_include("reeb/shapes/shapes.h")
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include <ctime>

#include <nlohmann/json.hpp>

#include "reeb/mesh/attributes.h"
#include "reeb/mesh/curvature.h"
#include "reeb/mesh/cap.h"
#include "reeb/mesh/io.h"
#include "reeb/morse/morse.h"
#include "reeb/reebgraph/reeb_graph.h"
#include "reeb/shapes/shapes.h"
#include "reeb/skeleton/cross_section.h"
#include "reeb/skeleton/denoise.h"
#include "reeb/skeleton/evaluate.h"
#include "reeb/skeleton/filter.h"
#include "reeb/skeleton/inside.h"
#include "reeb/skeleton/skeleton.h"

using namespace reeb;
using namespace reeb::skeleton;
using json = nlohmann::json;

namespace {

struct Analysed {
  shapes::Shape shape;
  reebgraph::ReebGraph graph;
  double diag = 0;
};

// Bend of true joint j in degrees (the angle between its parent bone and its one child bone, 0 = straight), or -1 when
// the joint has no parent or not exactly one child.
double joint_bend(const shapes::GroundTruth& truth, std::size_t j) {
  int parent = -1, child = -1, children = 0;
  for (const auto& b : truth.bones) {
    if (b[1] == static_cast<int>(j)) parent = b[0];
    if (b[0] == static_cast<int>(j)) child = b[1], ++children;
  }
  if (parent < 0 || children != 1) return -1;
  const auto& tj = truth.joints;
  const Vec3 u = (tj[j].position - tj[parent].position).normalized(), w = (tj[child].position - tj[j].position).normalized();
  return std::acos(std::clamp(double(OpenMesh::dot(u, w)), -1.0, 1.0)) * 180 / 3.14159265358979323846;
}

int g_position_passes = 0;     // --denoise N: PipelineParams::curvature_denoise (Taubin passes before the curvature index)
CurvatureParams g_curvature;  // --curv-smooth / --curv-weight: the curvature estimator's scale (as PipelineParams::curvature)

Analysed analyse(shapes::Kind kind, std::uint64_t pose, double noise, int resolution) {
  shapes::ShapeParams p;
  p.kind = kind;
  p.random_pose = pose;
  p.noise = noise;
  p.seed = pose;
  if (resolution > 0) p.resolution = resolution;
  Analysed a{shapes::generate_shape(p), {}, 0};
  Mesh& m = a.shape.mesh;
  compute_curvature(m, g_curvature);
  morse::compute_morse_function(m);
  auto ci_prop = require(m, attr::curvature_index);
  static std::vector<double> ci;
  ci.assign(m.n_vertices(), 0);
  for (auto v : m.vertices()) ci[v.idx()] = ci_prop[v];
  if (g_position_passes > 0) ci = denoised_curvature_index(m, g_position_passes);  // as PipelineParams::curvature_denoise
  reebgraph::ReebParams rp;
  rp.fields = {&ci};
  rp.charts = false;
  a.graph = reebgraph::compute_reeb_graph(m, rp);
  a.diag = bbox_diagonal(m);
  return a;
}

std::vector<Vec3> joint_positions(const shapes::GroundTruth& t) {
  std::vector<Vec3> out;
  for (const auto& j : t.joints) out.push_back(j.position);
  return out;
}

std::string counts_key(const ControlSkeleton& s) {
  return std::to_string(s.count(JointType::root)) + "/" + std::to_string(s.count(JointType::branch)) + "/" +
         std::to_string(s.count(JointType::extremity)) + "/" + std::to_string(s.count(JointType::constriction));
}


// --arcs: per arc of every pose, every strict local minimum of g_hat (and of the Gaussian g) with its value,
// depth, detector and fate, named by the nearest true joint (the constriction stability study, item 3).
void dump_arcs(shapes::Kind kind, int first, int poses, double noise, int resolution, const SkeletonParams& sp) {
  for (int s = first; s < first + poses; ++s) {
    Analysed a = analyse(kind, static_cast<std::uint64_t>(s), noise, resolution);
    ControlSkeleton sk = compute_skeleton(a.shape.mesh, a.graph, sp);
    const auto& tj = a.shape.truth.joints;
    auto nearest = [&](const Vec3& p, bool tips) {
      double bd = 1e300;
      std::string bn = "-";
      for (const auto& t : tj)
        if ((p - t.position).norm() < bd) bd = (p - t.position).norm(), bn = t.name;
      if (tips)
        for (std::size_t t = 0; t < a.shape.truth.tips.size(); ++t)
          if ((p - a.shape.truth.tips[t]).norm() < bd) bd = (p - a.shape.truth.tips[t]).norm(), bn = a.shape.truth.tip_names[t];
      return std::make_pair(bn, bd / a.diag);
    };
    auto fprop = require(a.shape.mesh, attr::morse_f_initial);
    std::printf("== seed %d counts %s\n", s, counts_key(sk).c_str());
    for (const auto& arc : a.graph.arcs) {
      const auto& sig = sk.signals[arc.id];
      if (arc.vertices.size() < 8 || sig.g_hat.values.size() < 3) continue;
      auto lo = nearest(a.graph.contour_barycenter[a.graph.nodes[arc.from].vertex], true);
      auto hi = nearest(a.graph.contour_barycenter[a.graph.nodes[arc.to].vertex], true);
      std::vector<double> mono(arc.vertices.size());
      double run = -1e300;
      for (std::size_t i = 0; i < arc.vertices.size(); ++i) mono[i] = run = std::max(run, double(fprop[VertexHandle(arc.vertices[i])]));
      std::printf("arc %-14s -> %-14s fI %.3f..%.3f n %zu h %.5f |", lo.first.c_str(), hi.first.c_str(), sig.g_hat.start,
                  sig.g_hat.start + sig.g_hat.length(), sig.g_hat.values.size(), sig.g_hat.step);
      const auto& g = sig.g_hat.values;
      const auto& gs = sig.g_smooth.values;
      for (std::size_t i = 1; i + 1 < g.size(); ++i) {
        bool neg = g[i] < g[i - 1] && g[i] <= g[i + 1] && g[i] < 0;
        bool dip = !gs.empty() && gs[i] < gs[i - 1] && gs[i] <= gs[i + 1] && dip_depth(sig.g_smooth, i, sp.depth_window) >= sp.min_depth;
        bool anymin = g[i] < g[i - 1] && g[i] <= g[i + 1];
        if (!anymin && !dip) continue;
        if (!neg && !dip && g[i] > 0.05) continue;  // positive minima far from the threshold
        bool kept = std::find(sig.minima.begin(), sig.minima.end(), i) != sig.minima.end();
        double x = sig.g_hat.position(i);
        auto idx = std::min<std::size_t>(std::lower_bound(mono.begin(), mono.end(), x) - mono.begin(), mono.size() - 1);
        auto nj = nearest(a.graph.contour_barycenter[arc.vertices[idx]], false);
        std::printf(" [%.3f %s g%+.3f d%.3f %s%s %s %.3f]", x - sig.g_hat.start, neg ? "NEG" : dip ? "DIP" : "pos", g[i],
                    dip_depth(sig.g_hat, i, sp.depth_window), kept ? "K" : "-", dip && neg ? "+dip" : "", nj.first.c_str(), nj.second);
      }
      std::printf("\n");
    }
  }
}


// --minima KIND: per pose and arc, every strict local minimum of the Gaussian-filtered g (the signal of the
// min_depth rule) with its distance to the arc's upper end, its dip depth (depth_window), its prominence, its
// prominence relative to the arc's own range of g_smooth, whether it was kept, and the nearest true joint
// (the sixth session's pose-invariance study); `A seed joint bend X` lines give each true joint's bend in degrees.
void dump_minima(shapes::Kind kind, int first, int poses, double noise, int resolution, const SkeletonParams& sp) {
  for (int s = first; s < first + poses; ++s) {
    Analysed a = analyse(kind, static_cast<std::uint64_t>(s), noise, resolution);
    ControlSkeleton sk = compute_skeleton(a.shape.mesh, a.graph, sp);
    const auto& tj = a.shape.truth.joints;
    auto nearest = [&](const Vec3& p, bool tips) {
      double bd = 1e300;
      std::string bn = "-";
      for (const auto& t : tj)
        if ((p - t.position).norm() < bd) bd = (p - t.position).norm(), bn = t.name;
      if (tips)
        for (std::size_t t = 0; t < a.shape.truth.tips.size(); ++t)
          if ((p - a.shape.truth.tips[t]).norm() < bd) bd = (p - a.shape.truth.tips[t]).norm(), bn = a.shape.truth.tip_names[t];
      return std::make_pair(bn, bd / a.diag);
    };
    auto fprop = require(a.shape.mesh, attr::morse_f_initial);
    std::printf("== seed %d counts %s\n", s, counts_key(sk).c_str());
    // Bend of every true joint with one parent and one child: the angle between its two bones (0 = straight).
    for (std::size_t j = 0; j < tj.size(); ++j) {
      const double bend = joint_bend(a.shape.truth, j);
      if (bend >= 0) std::printf("A %d %s bend %.1f\n", s, tj[j].name.c_str(), bend);
    }
    for (const auto& arc : a.graph.arcs) {
      const auto& sig = sk.signals[arc.id];
      if (arc.vertices.size() < 8 || sig.g_smooth.values.size() < 3) continue;
      auto hi = nearest(a.graph.contour_barycenter[a.graph.nodes[arc.to].vertex], true);
      auto lo = nearest(a.graph.contour_barycenter[a.graph.nodes[arc.from].vertex], true);
      std::vector<double> mono(arc.vertices.size());
      double run = -1e300;
      for (std::size_t i = 0; i < arc.vertices.size(); ++i) mono[i] = run = std::max(run, double(fprop[VertexHandle(arc.vertices[i])]));
      // With --perimeter: the minima of the filtered perimeter instead (prominence relative to the perimeter).
      // With --section: the minima of the filtered perpendicular section girth (same columns as --perimeter).
      const bool per = !sig.perimeter.values.empty() || !sig.section.values.empty();
      const UniformSignal& psig = sig.section.values.empty() ? sig.perimeter : sig.section;
      const auto& gs = per ? psig.values : sig.g_smooth.values;
      const double range = *std::max_element(gs.begin(), gs.end()) - *std::min_element(gs.begin(), gs.end());
      const double end = sig.g_smooth.start + sig.g_smooth.length();
      for (std::size_t i = 1; i + 1 < gs.size(); ++i) {
        if (!(gs[i] < gs[i - 1] && gs[i] <= gs[i + 1])) continue;
        bool kept = std::find(sig.minima.begin(), sig.minima.end(), i) != sig.minima.end();
        double x = sig.g_smooth.position(i);
        auto idx = std::min<std::size_t>(std::lower_bound(mono.begin(), mono.end(), x) - mono.begin(), mono.size() - 1);
        auto nj = nearest(a.graph.contour_barycenter[arc.vertices[idx]], false);
        double pr = prominence(gs, i);
        std::printf("M %d %s>%s len %.3f fromtop %.3f g %+.3f dip %.3f prom %.3f rel %.3f range %.3f %s %s %.3f\n", s,
                    lo.first.c_str(), hi.first.c_str(), end - sig.g_smooth.start, end - x, gs[i],
                    dip_depth(per ? psig : sig.g_smooth, i, sp.depth_window), pr,
                    pr / std::max(per ? gs[i] : range, 1e-12), range, kept ? "K" : "-", nj.first.c_str(), nj.second);
      }
    }
  }
}

// --profile KIND:TIP: g and g_hat along the arc that ends at the tip TIP (e.g. humanoid:hand_l_tip) in every pose,
// on a common grid of distance from the tip in f_I, with the negative minima and where the true joints of that
// limb project (the pose-dependence study of the signal, fifth session).
void profile_arc(shapes::Kind kind, const std::string& tip, int first, int poses, double noise, int resolution,
                 const SkeletonParams& sp) {
  for (int s = first; s < first + poses; ++s) {
    Analysed a = analyse(kind, static_cast<std::uint64_t>(s), noise, resolution);
    ControlSkeleton sk = compute_skeleton(a.shape.mesh, a.graph, sp);
    const auto& tr = a.shape.truth;
    int ti = -1;
    for (std::size_t t = 0; t < tr.tip_names.size(); ++t)
      if (tr.tip_names[t] == tip) ti = static_cast<int>(t);
    if (ti < 0) {
      std::printf("no tip %s\n", tip.c_str());
      return;
    }
    auto fprop = require(a.shape.mesh, attr::morse_f_initial);
    int best = -1;
    double bd = 1e300;
    for (const auto& arc : a.graph.arcs) {
      double d = (a.graph.contour_barycenter[a.graph.nodes[arc.to].vertex] - tr.tips[ti]).norm();
      if (d < bd && arc.vertices.size() >= 8) bd = d, best = arc.id;
    }
    if (best < 0) continue;
    const auto& arc = a.graph.arcs[best];
    const auto& sig = sk.signals[best];
    const double top = sig.g_hat.start + sig.g_hat.length();
    // Edge length vs noise: the curvature estimator's scale.
    double el = 0;
    std::size_t ne = 0;
    for (auto e : a.shape.mesh.edges()) el += a.shape.mesh.calc_edge_length(e), ++ne;
    el /= std::max<std::size_t>(ne, 1);
    std::printf("seed %d arc %d fI %.3f..%.3f n %zu edge %.4f diag noise %.4f diag | ghat(tip - x), x = 0, 0.02, ..:", s, best,
                sig.g_hat.start, top, sig.g_hat.values.size(), el / a.diag, noise);
    for (double x = 0; x <= sig.g_hat.length() + 1e-9 && x <= 0.6; x += 0.02) {
      auto i = static_cast<std::size_t>(std::lround((top - x - sig.g_hat.start) / sig.g_hat.step));
      i = std::min(i, sig.g_hat.values.size() - 1);
      std::printf(" %+.2f", sig.g_hat.values[i]);
    }
    std::printf("\n   minima (tip - x, g_hat, kept):");
    const auto& g = sig.g_hat.values;
    for (std::size_t i = 1; i + 1 < g.size(); ++i)
      if (g[i] < g[i - 1] && g[i] <= g[i + 1])
        std::printf(" [%.3f %+.3f %s]", top - sig.g_hat.position(i), g[i],
                    std::find(sig.minima.begin(), sig.minima.end(), i) != sig.minima.end() ? "K" : g[i] < 0 ? "n" : "-");
    // Raw g: spread of the contour mean curvature index around its smoothed value (the noise left in g).
    double rs = 0;
    for (std::size_t i = 0; i < g.size(); ++i) rs += (sig.g.values[i] - g[i]) * (sig.g.values[i] - g[i]);
    std::printf("\n   rms(g - g_hat) %.3f; true joints (tip - x):", std::sqrt(rs / std::max<std::size_t>(g.size(), 1)));
    for (const auto& j : tr.joints) {
      int pv = -1;
      double pd = 1e300;
      for (int v : arc.vertices)
        if ((a.graph.contour_barycenter[v] - j.position).norm() < pd) pd = (a.graph.contour_barycenter[v] - j.position).norm(), pv = v;
      if (pv < 0 || pd > 0.05 * a.diag) continue;
      std::printf(" %s %.3f", j.name.c_str(), top - fprop[VertexHandle(pv)]);
    }
    std::printf("\n");
  }
}

// --rules: constriction selection rules re-applied to the kept arc signals (no library change needed to compare
// them): recall / precision of the whole skeleton and pose invariance of the constriction count and of all counts.
struct Rule {
  double neg = 0;         // g_hat must be below -neg
  double prominence = 0;  // topological prominence of the g_hat minimum (to the lower of its two bounding maxima)
  bool dip = true;        // also the min_depth detector on the Gaussian signal
  double delta = 0.1;
  double end_margin = 0;  // f_I from either arc end
  bool gauss = false;     // detect the negative minima on the Gaussian-filtered g (no ringing) instead of g_hat
  double perimeter = 0;   // > 0: instead of g, minima of the Gaussian-filtered contour perimeter whose prominence is at
                          // least this fraction of the perimeter (Hetroy's constriction: a locally shortest contour)
};

void compare_rules(shapes::Kind kind, int first, int poses, double noise, int resolution, const SkeletonParams& sp,
                   const std::vector<Rule>& rules) {
  std::vector<std::array<double, 4>> acc(rules.size(), {0, 0, 0, 0});
  std::vector<std::map<int, int>> ccount(rules.size());
  std::vector<std::map<std::string, int>> keys(rules.size());
  for (int s = first; s < first + poses; ++s) {
    Analysed a = analyse(kind, static_cast<std::uint64_t>(s), noise, resolution);
    ControlSkeleton sk = compute_skeleton(a.shape.mesh, a.graph, sp);
    auto fprop = require(a.shape.mesh, attr::morse_f_initial);
    for (std::size_t r = 0; r < rules.size(); ++r) {
      const Rule& R = rules[r];
      ControlSkeleton k;
      for (const auto& j : sk.joints)
        if (j.type != JointType::constriction) k.joints.push_back(j);
      for (const auto& arc : a.graph.arcs) {
        const auto& sig = sk.signals[arc.id];
        if (static_cast<int>(arc.vertices.size()) < sp.min_arc_vertices || sig.g_hat.values.size() < 3) continue;
        const auto& g = R.gauss ? sig.g_smooth.values : sig.g_hat.values;
        const auto& gs = sig.g_smooth.values;
        std::vector<std::size_t> cand;
        if (R.perimeter > 0) {
          std::vector<double> pos, per;
          for (int v : arc.vertices) pos.push_back(fprop[VertexHandle(v)]), per.push_back(a.graph.contour_perimeter[v]);
          UniformSignal ps = resample_arc(pos, per, sp.samples_per_unit);
          LowPassFilter lp;
          ps = lp.apply_gaussian(ps, sp.cutoff);
          const auto& q = ps.values;
          for (std::size_t i = 1; i + 1 < q.size(); ++i) {
            double x = ps.position(i);
            if (x - ps.start < R.end_margin || ps.start + ps.length() - x < R.end_margin) continue;
            if (q[i] < q[i - 1] && q[i] <= q[i + 1] && prominence(q, i) >= R.perimeter * q[i]) cand.push_back(i);
          }
          std::stable_sort(cand.begin(), cand.end(), [&](std::size_t x, std::size_t y) { return q[x] < q[y]; });
          std::vector<std::size_t> kept;
          for (std::size_t c : cand) {
            bool ok = true;
            for (std::size_t o : kept) ok = ok && std::abs(ps.position(c) - ps.position(o)) >= R.delta;
            if (ok) kept.push_back(c);
          }
          std::vector<double> mono(arc.vertices.size());
          double run = -1e300;
          for (std::size_t i = 0; i < arc.vertices.size(); ++i) mono[i] = run = std::max(run, pos[i]);
          for (std::size_t o : kept) {
            auto idx = std::min<std::size_t>(std::lower_bound(mono.begin(), mono.end(), ps.position(o)) - mono.begin(),
                                             mono.size() - 1);
            if (idx == 0) continue;
            Joint j;
            j.type = JointType::constriction;
            j.position = a.graph.contour_barycenter[arc.vertices[idx]];
            k.joints.push_back(j);
          }
          continue;
        }
        for (std::size_t i = 1; i + 1 < g.size(); ++i) {
          bool neg = g[i] < g[i - 1] && g[i] <= g[i + 1] && g[i] < -R.neg && prominence(g, i) >= R.prominence;
          bool dip = R.dip && !gs.empty() && gs[i] < gs[i - 1] && gs[i] <= gs[i + 1] &&
                     dip_depth(sig.g_smooth, i, sp.depth_window) >= sp.min_depth;
          double x = sig.g_hat.position(i);
          if (x - sig.g_hat.start < R.end_margin || sig.g_hat.start + sig.g_hat.length() - x < R.end_margin) continue;
          if (neg || dip) cand.push_back(i);
        }
        std::stable_sort(cand.begin(), cand.end(), [&](std::size_t x, std::size_t y) { return g[x] < g[y]; });
        std::vector<std::size_t> kept;
        for (std::size_t c : cand) {
          bool ok = true;
          for (std::size_t q : kept) ok = ok && std::abs(sig.g_hat.position(c) - sig.g_hat.position(q)) >= R.delta;
          if (ok) kept.push_back(c);
        }
        std::vector<double> mono(arc.vertices.size());
        double run = -1e300;
        for (std::size_t i = 0; i < arc.vertices.size(); ++i)
          mono[i] = run = std::max(run, double(fprop[VertexHandle(arc.vertices[i])]));
        for (std::size_t q : kept) {
          auto idx = std::min<std::size_t>(std::lower_bound(mono.begin(), mono.end(), sig.g_hat.position(q)) - mono.begin(),
                                           mono.size() - 1);
          if (idx == 0) continue;
          Joint j;
          j.id = static_cast<int>(k.joints.size());
          j.type = JointType::constriction;
          j.position = a.graph.contour_barycenter[arc.vertices[idx]];
          k.joints.push_back(j);
        }
      }
      for (std::size_t i = 0; i < k.joints.size(); ++i) k.joints[i].id = static_cast<int>(i);
      JointMatch m = match_joints(k, joint_positions(a.shape.truth), 0.05 * a.diag, a.shape.truth.tips);
      acc[r][0] += m.found, acc[r][1] += m.truth, acc[r][2] += m.correct, acc[r][3] += m.joints;
      ++ccount[r][k.count(JointType::constriction)];
      ++keys[r][counts_key(k)];
    }
  }
  for (std::size_t r = 0; r < rules.size(); ++r) {
    int cm = 0, km = 0, cmode = 0;
    for (auto& [c, n] : ccount[r])
      if (n > cm) cm = n, cmode = c;
    for (auto& [c, n] : keys[r]) km = std::max(km, n);
    std::string hist;
    for (auto& [c, n] : ccount[r]) hist += std::to_string(c) + "x" + std::to_string(n) + " ";
    std::printf("perimeter %.3f %s neg %.3f prom %.3f dip %d delta %.2f end %.3f: R %.1f %% P %.1f %% constrictions same %d/%d (mode %d; %s) all counts %d/%d\n",
                rules[r].perimeter, rules[r].gauss ? "gauss" : "ideal", rules[r].neg, rules[r].prominence, rules[r].dip ? 1 : 0, rules[r].delta, rules[r].end_margin,
                100 * acc[r][0] / std::max(1.0, acc[r][1]), 100 * acc[r][2] / std::max(1.0, acc[r][3]), cm, poses, cmode,
                hist.c_str(), km, poses);
  }
}


// --sections KIND: the seventh session's check of the oblique-contour hypothesis (item 3). Per pose, every arc is cut
// by planes perpendicular to its smoothed axis (arc_sections); per true joint with one parent and one child: its bend,
// the f_I contour perimeter and the perpendicular section girth at the axis sample nearest to it and their ratio, and
// how many minima each signal (Gaussian-filtered at the cut-off) has within 0.05 diagonals of the joint with
// prominence >= 1 % and 3 % of their value; per arc, the count of such minima (>= P, --section-prominence, default
// 0.02) Delta apart on each signal.
void study_sections(shapes::Kind kind, int first, int poses, double noise, int resolution, const SkeletonParams& sp,
                    double prom) {
  for (int s = first; s < first + poses; ++s) {
    Analysed a = analyse(kind, static_cast<std::uint64_t>(s), noise, resolution);
    Mesh& m = a.shape.mesh;
    auto fprop = require(m, attr::morse_f_initial);
    std::vector<double> fi(m.n_vertices());
    for (auto v : m.vertices()) fi[v.idx()] = fprop[v];
    LowPassFilter filter;
    SectionScratch scratch;
    SectionParams spar;
    spar.samples_per_unit = sp.samples_per_unit;
    spar.axis_cutoff = sp.cutoff;
    const auto& tj = a.shape.truth.joints;
    struct Arc {
      int id;
      std::string name;
      UniformSignal per, girth;
      std::vector<Vec3> axis;
    };
    std::vector<Arc> arcs;
    int cut = 0, closed = 0;
    long tested = 0;
    const std::clock_t c0 = std::clock();  // CPU time: the machine is shared
    for (const auto& arc : a.graph.arcs) {
      if (arc.vertices.size() < static_cast<std::size_t>(sp.min_arc_vertices)) continue;
      SectionSignal sig = arc_sections(m, a.graph, arc.id, fi, spar, filter, scratch);
      if (sig.girth.values.size() < 3) continue;
      cut += sig.sections, closed += sig.closed, tested += sig.faces_tested;
      double bd = 1e300;
      std::string bn = "-";
      const Vec3 top = a.graph.contour_barycenter[a.graph.nodes[arc.to].vertex];
      for (const auto& t : tj)
        if ((top - t.position).norm() < bd) bd = (top - t.position).norm(), bn = t.name;
      for (std::size_t t = 0; t < a.shape.truth.tips.size(); ++t)
        if ((top - a.shape.truth.tips[t]).norm() < bd) bd = (top - a.shape.truth.tips[t]).norm(), bn = a.shape.truth.tip_names[t];
      arcs.push_back({arc.id, bn, filter.apply_gaussian(sig.contour, sp.cutoff), filter.apply_gaussian(sig.girth, sp.cutoff),
                      sig.axis});
    }
    const double secs = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
    // compute_skeleton's CPU time with the thesis' g and with the section girth (section_prominence = prom).
    const std::clock_t c1 = std::clock();
    compute_skeleton(m, a.graph, sp);
    const std::clock_t c2 = std::clock();
    SkeletonParams with = sp;
    with.section_prominence = prom;
    compute_skeleton(m, a.graph, with);
    const std::clock_t c3 = std::clock();
    std::printf("== seed %d: %d triangles, %d planes, %d closed, %ld faces tested, %.3f s CPU; compute_skeleton %.3f s, "
                "with section_prominence %.3f s CPU\n",
                s, int(m.n_faces()), cut, closed, tested, secs, double(c2 - c1) / CLOCKS_PER_SEC,
                double(c3 - c2) / CLOCKS_PER_SEC);
    auto near_minima = [&](const UniformSignal& u, const std::vector<Vec3>& axis, const Vec3& p, double rel) {
      int c = 0;
      for (std::size_t i = 1; i + 1 < u.values.size(); ++i)
        if (u.values[i] < u.values[i - 1] && u.values[i] <= u.values[i + 1] && (axis[i] - p).norm() <= 0.05 * a.diag &&
            prominence(u.values, i) >= rel * u.values[i])
          ++c;
      return c;
    };
    for (std::size_t j = 0; j < tj.size(); ++j) {
      const double bend = joint_bend(a.shape.truth, j);
      if (bend < 0) continue;
      const Arc* best = nullptr;
      std::size_t bi = 0;
      double bd = 1e300;
      for (const auto& ar : arcs)
        for (std::size_t i = 0; i < ar.axis.size(); ++i)
          if ((ar.axis[i] - tj[j].position).norm() < bd) bd = (ar.axis[i] - tj[j].position).norm(), best = &ar, bi = i;
      if (!best) continue;
      std::printf("J %d %-10s bend %5.1f arc %-14s axis %.3f diag  contour %.4f section %.4f ratio %.3f  minima<=0.05 "
                  "contour %d/%d section %d/%d\n",
                  s, tj[j].name.c_str(), bend, best->name.c_str(), bd / a.diag, best->per.values[bi], best->girth.values[bi],
                  best->per.values[bi] / best->girth.values[bi], near_minima(best->per, best->axis, tj[j].position, 0.01),
                  near_minima(best->per, best->axis, tj[j].position, 0.03),
                  near_minima(best->girth, best->axis, tj[j].position, 0.01),
                  near_minima(best->girth, best->axis, tj[j].position, 0.03));
    }
    for (const auto& ar : arcs)
      std::printf("C %d %-16s contour %zu section %zu\n", s, ar.name.c_str(),
                  shortest_contour_minima(ar.per, sp.delta, prom).size(),
                  shortest_contour_minima(ar.girth, sp.delta, prom).size());
  }
}

// --branches KIND: where each saddle's branch joint lies against the true joint it should represent (the sixth
// session's study of branch placement). Per saddle vertex, candidate positions that follow from the shape and the
// graph: the joint as placed (after keep_inside), the saddle vertex, the saddle contour's barycenter, the contour
// barycenter S f_I into each child arc (the thin and the wide child by median perimeter over their first 0.1 of f_I)
// and S back into the parent arc. The target is the true joint nearest to any candidate (an oracle, for the study
// only); per target, the mean distance of each candidate (diagonals) and how often it lies within 0.05.
void study_branches(shapes::Kind kind, int first, int poses, double noise, int resolution, const SkeletonParams& sp) {
  const std::vector<double> steps = {0.0, 0.01, 0.02, 0.03, 0.05, 0.08};
  std::vector<std::string> cand_names = {"joint", "saddle vertex", "saddle contour"};
  for (const char* side : {"thin child", "wide child", "parent"})
    for (double st : steps) cand_names.push_back(std::string(side) + " " + std::to_string(st).substr(0, 4));
  for (double st : steps) cand_names.push_back("mid children " + std::to_string(st).substr(0, 4));
  std::map<std::string, std::vector<std::array<double, 3>>> per_target;  // name -> candidate -> {sum d, hits, n}
  for (int s = first; s < first + poses; ++s) {
    Analysed a = analyse(kind, static_cast<std::uint64_t>(s), noise, resolution);
    ControlSkeleton sk = compute_skeleton(a.shape.mesh, a.graph, sp);
    keep_inside(a.shape.mesh, sk);
    Mesh& m = a.shape.mesh;
    auto fprop = require(m, attr::morse_f_initial);
    const auto& g = a.graph;
    std::map<int, std::vector<int>> up, down;  // saddle vertex -> child / parent arcs (non-empty)
    std::vector<int> saddle_vertices;
    for (const auto& n : g.nodes)
      if (n.type == reebgraph::NodeType::split_saddle || n.type == reebgraph::NodeType::merge_saddle)
        if (std::find(saddle_vertices.begin(), saddle_vertices.end(), n.vertex) == saddle_vertices.end())
          saddle_vertices.push_back(n.vertex);
    for (const auto& arc : g.arcs) {
      if (arc.vertices.empty()) continue;
      up[g.nodes[arc.from].vertex].push_back(arc.id);
      down[g.nodes[arc.to].vertex].push_back(arc.id);
    }
    auto at_step = [&](int arc, double f0, double st, bool upward) {
      const auto& vs = g.arcs[arc].vertices;
      if (upward) {
        for (int v : vs)
          if (fprop[VertexHandle(v)] - f0 >= st) return g.contour_barycenter[v];
        return g.contour_barycenter[vs.back()];
      }
      for (auto it = vs.rbegin(); it != vs.rend(); ++it)
        if (f0 - fprop[VertexHandle(*it)] >= st) return g.contour_barycenter[*it];
      return g.contour_barycenter[vs.front()];
    };
    auto girth = [&](int arc, double f0) {
      std::vector<double> per;
      for (int v : g.arcs[arc].vertices)
        if (fprop[VertexHandle(v)] - f0 <= 0.1) per.push_back(g.contour_perimeter[v]);
      if (per.empty()) return 0.0;
      std::nth_element(per.begin(), per.begin() + per.size() / 2, per.end());
      return per[per.size() / 2];
    };
    for (int sv : saddle_vertices) {
      const double f0 = fprop[VertexHandle(sv)];
      std::vector<Vec3> cand;
      Vec3 jp = g.contour_barycenter[sv];
      for (const auto& j : sk.joints)
        if (j.vertex == sv && j.type != JointType::constriction) jp = j.position;
      cand.push_back(jp);
      cand.push_back(m.point(VertexHandle(sv)));
      cand.push_back(g.contour_barycenter[sv]);
      std::vector<int> kids = up[sv];
      std::sort(kids.begin(), kids.end(), [&](int x, int y) { return girth(x, f0) < girth(y, f0); });
      int thin = kids.empty() ? -1 : kids.front(), wide = kids.empty() ? -1 : kids.back();
      int par = down[sv].empty() ? -1 : down[sv].front();
      for (int arc : {thin, wide, par})
        for (double st : steps)
          cand.push_back(arc < 0 ? g.contour_barycenter[sv] : at_step(arc, f0, st, arc != par));
      for (double st : steps)
        cand.push_back(thin < 0 ? g.contour_barycenter[sv] : 0.5 * (at_step(thin, f0, st, true) + at_step(wide, f0, st, true)));
      if (std::getenv("BRANCH_VERBOSE")) {
        auto near = [&](const Vec3& p) {
          std::string bn;
          double bd = 1e300;
          for (const auto& t : a.shape.truth.joints)
            if ((p - t.position).norm() < bd) bd = (p - t.position).norm(), bn = t.name;
          return bn + " " + std::to_string(bd / a.diag).substr(0, 5);
        };
        std::printf("seed %d saddle v%d fI %.3f kids %zu:", s, sv, f0, kids.size());
        for (int k : kids)
          std::printf(" [arc %d n %zu girth %.4f len %.3f start %s | 0.03 %s]", k, g.arcs[k].vertices.size(), girth(k, f0) / a.diag,
                      fprop[VertexHandle(g.arcs[k].vertices.back())] - f0, near(at_step(k, f0, 0, true)).c_str(),
                      near(at_step(k, f0, 0.03, true)).c_str());
        std::printf(" joint %s contour %s vertex %s\n", near(jp).c_str(), near(g.contour_barycenter[sv]).c_str(),
                    near(m.point(VertexHandle(sv))).c_str());
      }
      std::string target;
      double td = 1e300;
      for (const auto& p : cand)
        for (const auto& t : a.shape.truth.joints)
          if ((p - t.position).norm() < td) td = (p - t.position).norm(), target = t.name;
      Vec3 tp(0, 0, 0);
      for (const auto& t : a.shape.truth.joints)
        if (t.name == target) tp = t.position;
      auto& acc = per_target[target];
      acc.resize(cand.size(), {0, 0, 0});
      for (std::size_t c = 0; c < cand.size(); ++c) {
        double d = (cand[c] - tp).norm() / a.diag;
        acc[c][0] += d, acc[c][1] += d <= 0.05, acc[c][2] += 1;
      }
    }
  }
  std::printf("target (saddles)");
  for (const auto& [name, acc] : per_target) std::printf(" | %s (%d)", name.c_str(), int(acc[0][2]));
  std::printf("\n");
  for (std::size_t c = 0; c < cand_names.size(); ++c) {
    std::printf("%-18s", cand_names[c].c_str());
    for (const auto& [name, acc] : per_target) std::printf(" | %.3f %d", acc[c][0] / acc[c][2], int(acc[c][1]));
    std::printf("\n");
  }
}

// --real MESH (or --real gen:KIND:SEED): per Reeb arc of that mesh, the section girth's raw closed sections, the
// strict minima of its Gaussian-filtered version with their prominence and fate, next to the thesis measure's
// constrictions on the same arc (the ninth session's study of why the girth loses the real meshes' joints).
void dump_real(const std::string& what, const SkeletonParams& sp) {
  Mesh m;
  reebgraph::ReebGraph graph;
  if (what.rfind("gen:", 0) == 0) {
    const auto c = what.find(':', 4);
    const std::string k = what.substr(4, c - 4);
    const auto seed = static_cast<std::uint64_t>(std::stoul(what.substr(c + 1)));
    Analysed a = analyse(k == "hand" ? shapes::Kind::hand : k == "humanoid" ? shapes::Kind::humanoid : shapes::Kind::quadruped,
                         seed, 0.005, 0);
    m = a.shape.mesh;
    graph = std::move(a.graph);
  } else {
    m = load_mesh(what);
    cap_boundaries(m);  // as extract_skeleton does for meshes with holes (the horse)
    compute_curvature(m, g_curvature);
    morse::compute_morse_function(m);
    auto ci_prop = require(m, attr::curvature_index);
    static std::vector<double> ci;
    ci.assign(m.n_vertices(), 0);
    for (auto v : m.vertices()) ci[v.idx()] = ci_prop[v];
    reebgraph::ReebParams rp;
    rp.fields = {&ci};
    graph = reebgraph::compute_reeb_graph(m, rp);
  }
  auto fprop = require(m, attr::morse_f_initial);
  std::vector<double> fi(m.n_vertices());
  for (auto v : m.vertices()) fi[v.idx()] = fprop[v];
  SkeletonParams thesis = sp;
  thesis.section_prominence = 0;
  thesis.perimeter_prominence = 0;
  SkeletonParams with = sp;
  if (!(with.section_prominence > 0)) with.section_prominence = 0.02;
  ControlSkeleton st = compute_skeleton(m, graph, thesis), ss = compute_skeleton(m, graph, with);
  std::printf("== %s: %d vertices, %d faces, %zu arcs; constrictions thesis %d, section %g: %d\n", what.c_str(),
              int(m.n_vertices()), int(m.n_faces()), graph.arcs.size(), st.count(JointType::constriction),
              with.section_prominence, ss.count(JointType::constriction));
  LowPassFilter filter;
  SectionScratch scratch;
  SectionParams spar;
  spar.samples_per_unit = sp.samples_per_unit;
  spar.axis_cutoff = sp.cutoff;
  for (const auto& arc : graph.arcs) {
    if (arc.vertices.size() < static_cast<std::size_t>(sp.min_arc_vertices)) continue;
    const auto& sig = ss.signals[arc.id];
    SectionSignal sec = arc_sections(m, graph, arc.id, fi, spar, filter, scratch);
    if (sec.girth.values.size() < 3) continue;
    const UniformSignal girth = filter.apply_gaussian(sec.girth, sp.cutoff);
    const UniformSignal per = filter.apply_gaussian(sec.contour, sp.cutoff);
    std::printf("arc %d %s(%d)->%s(%d): %zu vertices, fI %.3f..%.3f, grid %zu step %.5f, planes %d closed %d cap-dropped %d\n",
                arc.id, reebgraph::to_string(graph.nodes[arc.from].type), arc.from, reebgraph::to_string(graph.nodes[arc.to].type),
                arc.to, arc.vertices.size(), girth.start, girth.start + girth.length(), girth.values.size(), girth.step,
                sec.sections, sec.closed, sec.cap_dropped);
    std::printf("  raw sections (fI-start: girth):");
    for (std::size_t k = 0; k < sec.kept_at.size(); ++k)
      std::printf(" %.3f:%.4f", girth.position(sec.kept_at[k]) - girth.start, sec.kept_girth[k]);
    std::printf("\n  contour perimeter every 8th sample:");
    for (std::size_t i = 0; i < per.values.size(); i += 8) std::printf(" %.3f:%.4f", per.position(i) - per.start, per.values[i]);
    std::printf("\n");
    const auto kept = girth_minima(girth, sp.delta, with.section_prominence, with.section_taper, with.section_taper_window,
                                   sec.kept_at.empty() ? 1 : sec.kept_at.front(), sec.kept_at.empty() ? 0 : sec.kept_at.back());
    const auto& q = girth.values;
    for (std::size_t i = 1; i + 1 < q.size(); ++i) {
      if (!(q[i] < q[i - 1] && q[i] <= q[i + 1])) continue;
      const double pr = prominence(q, i);
      const bool by_prom = pr >= with.section_prominence * q[i];
      const bool by_delta = std::find(kept.begin(), kept.end(), i) != kept.end();
      const bool final_kept = std::find(sig.minima.begin(), sig.minima.end(), i) != sig.minima.end();
      std::printf("  girth min at %.3f: %.4f prom %.4f rel %.4f %s\n", girth.position(i) - girth.start, q[i], pr, pr / q[i],
                  final_kept ? "KEPT" : !by_prom ? "dropped: prominence" : !by_delta ? "dropped: delta" : "dropped: merge/cut");
    }
    std::printf("  section constrictions at:");
    for (std::size_t k : sig.minima)
      std::printf(" %.3f (chord depth %.4f)", girth.position(k) - girth.start, chord_depth(girth, k, with.section_taper_window) / q[k]);
    const auto& tsig = st.signals[arc.id];
    std::printf("\n  thesis constrictions at:");
    for (std::size_t k : tsig.minima) std::printf(" %.3f (g_hat %+.3f)", tsig.g_hat.position(k) - tsig.g_hat.start, tsig.g_hat.values[k]);
    std::printf("\n");
  }
}


// --try SPEC (repeatable): SPEC is "name:key=value,key=value" over the evaluated setting (keys as the options
// without "--": limb-base, limb-merge, limb-min, min-depth, delta, cutoff, perimeter, section, junction, merge-radius,
// merge-distance, base-merge-radius, root-merge, bend). Every pose is analysed once and every setting scored on it (seventh session's rule study).
SkeletonParams apply_try(SkeletonParams p, const std::string& spec) {
  std::size_t colon = spec.find(':');
  std::string rest = colon == std::string::npos ? spec : spec.substr(colon + 1);
  std::size_t at = 0;
  while (at < rest.size()) {
    std::size_t comma = rest.find(',', at);
    std::string kv = rest.substr(at, comma == std::string::npos ? std::string::npos : comma - at);
    at = comma == std::string::npos ? rest.size() : comma + 1;
    if (kv.empty()) continue;
    std::size_t eq = kv.find('=');
    if (eq == std::string::npos) throw std::runtime_error("--try: '" + kv + "' is not key=value");
    std::string k = kv.substr(0, eq);
    double v = std::stod(kv.substr(eq + 1));
    if (k == "limb-base") p.limb_base_offset = v;
    else if (k == "limb-merge") p.limb_base_merge = v;
    else if (k == "limb-min") p.limb_base_min_length = v;
    else if (k == "min-depth") p.min_depth = v;
    else if (k == "delta") p.delta = v;
    else if (k == "cutoff") p.cutoff = v;
    else if (k == "perimeter") p.perimeter_prominence = v;
    else if (k == "section") p.section_prominence = v;
    else if (k == "taper") p.section_taper = v;
    else if (k == "taper-window") p.section_taper_window = v;
    else if (k == "junction") p.junction_offset = v;
    else if (k == "merge-radius") p.joint_merge_radius = v;
    else if (k == "base-merge-radius") p.base_merge_radius = v;
    else if (k == "merge-distance") p.joint_merge_distance = v;
    else if (k == "root-merge") p.root_merge_radius = v;
    else if (k == "bend") p.section_bend = v;
    else if (k == "bend-reach") p.section_bend_reach = v;
    else if (k == "open-end") p.section_open_end = v;
    else if (k == "end-margin") p.end_margin = v;
    else throw std::runtime_error("--try: unknown key '" + k + "'");
  }
  return p;
}

void compare_tries(shapes::Kind kind, const char* kname, int first, int poses, double noise, int resolution,
                   const SkeletonParams& base, const std::vector<std::string>& tries) {
  struct Acc {
    int truth = 0, found = 0, joints = 0, correct = 0, constr = 0, c_found = 0, elbows = 0, elbows_c = 0, j_in = 0, j_all = 0;
    std::map<std::string, int> keys, false_by_type;
  };
  std::vector<Acc> acc(tries.size());
  std::vector<SkeletonParams> ps;
  for (const auto& t : tries) ps.push_back(apply_try(base, t));
  for (int s = first; s < first + poses; ++s) {
    Analysed a = analyse(kind, static_cast<std::uint64_t>(s), noise, resolution);
    const double radius = 0.05 * a.diag;
    const auto& tj = a.shape.truth.joints;
    for (std::size_t ti = 0; ti < tries.size(); ++ti) {
      ControlSkeleton sk = compute_skeleton(a.shape.mesh, a.graph, ps[ti]);
      keep_inside(a.shape.mesh, sk);
      JointMatch jm = match_joints(sk, joint_positions(a.shape.truth), radius, a.shape.truth.tips);
      Acc& c = acc[ti];
      c.truth += jm.truth, c.found += jm.found, c.joints += jm.joints, c.correct += jm.correct;
      c.constr += sk.count(JointType::constriction);
      for (std::size_t t = 0; t < tj.size(); ++t) {
        const std::string& n = tj[t].name;
        // The articulations item 1 wants found as constrictions: elbows, knees, finger joints.
        const bool mid = n.find("elbow") != std::string::npos || n.find("knee") != std::string::npos ||
                         n.find("pip") != std::string::npos || n.find("dip") != std::string::npos ||
                         n.find("_ip") != std::string::npos || n == "thumb_mcp";
        if (!mid) continue;
        ++c.elbows;
        if (jm.nearest[t] >= 0 && sk.joints[jm.nearest[t]].type == JointType::constriction) ++c.elbows_c;
      }
      for (const auto& j : sk.joints) {
        bool ok = false;
        for (const auto& t : tj) ok = ok || (j.position - t.position).norm() <= radius;
        for (const auto& p : a.shape.truth.tips) ok = ok || (j.position - p).norm() <= radius;
        if (!ok) ++c.false_by_type[j.type == JointType::branch && j.arc >= 0 ? "base" : joint_type_name(j.type)];
      }
      InsideCheck ic = inside_check(a.shape.mesh, sk);
      c.j_in += ic.joints_inside, c.j_all += ic.joints;
      ++c.keys[counts_key(sk)];
    }
  }
  std::printf("\n## %s, seeds %d-%d, noise %.3f\n\n", kname, first, first + poses - 1, noise);
  std::printf("| setting | recall | precision | joints | constrictions | elbows/knees/finger joints as constrictions | false (root/branch/base/extremity/constriction) | joints inside | invariant |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|\n");
  for (std::size_t ti = 0; ti < tries.size(); ++ti) {
    const Acc& c = acc[ti];
    int mode = 0;
    std::string mk;
    for (auto& [k, n] : c.keys)
      if (n > mode) mode = n, mk = k;
    auto fb = [&](const char* t) {
      auto it = c.false_by_type.find(t);
      return it == c.false_by_type.end() ? 0 : it->second;
    };
    std::printf("| %s | %.1f %% | %.1f %% | %.1f | %.1f | %d/%d | %d/%d/%d/%d/%d | %d/%d | %d/%d (%s) |\n", tries[ti].c_str(),
                100.0 * c.found / std::max(1, c.truth), 100.0 * c.correct / std::max(1, c.joints), double(c.joints) / poses,
                double(c.constr) / poses, c.elbows_c, c.elbows, fb("root"), fb("branch"), fb("base"), fb("extremity"),
                fb("constriction"), c.j_in, c.j_all, mode, poses, mk.c_str());
  }
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  int poses = 10, resolution = 0, first = 1;
  double noise = 0.005;
  bool diagnose = false;
  std::string rules_kind;  // --rules KIND: compare constriction selection rules on that kind and stop
  std::string arcs_kind;  // --arcs KIND: dump every arc's minima of that kind and stop
  bool quick = false;  // --quick: only the main table (no parameter sweeps, no variants)
  std::string branches_kind;  // --branches KIND: branch placement study of that kind and stop
  std::string sections_kind;  // --sections KIND: perpendicular cross-sections against f_I contours, and stop
  double section_prom = 0.02;  // --section-prominence P: the relative prominence of --sections' per-arc counts
  std::string minima_kind;  // --minima KIND: every minimum of the Gaussian g with depth and prominence, and stop
  std::string profile;    // --profile KIND:TIP: g_hat along the arc ending at that tip, every pose
  SkeletonParams base;  // the evaluated setting (defaults unless --junction is given)  // print every miss and false joint, skip the parameter sweeps
  std::string json_out;
  std::vector<std::string> tries;  // --try SPEC: settings compared on the same analysed poses
  std::string try_kinds = "all";   // --try-kinds hand|humanoid|quadruped|all
  std::string real;                // --real MESH|gen:KIND:SEED: the section girth per arc of that mesh, and stop
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    auto next = [&]() -> std::string { return i + 1 < argc ? argv[++i] : ""; };
    if (a == "--poses") poses = std::stoi(next());
    else if (a == "--first") first = std::stoi(next());
    else if (a == "--noise") noise = std::stod(next());
    else if (a == "--resolution") resolution = std::stoi(next());
    else if (a == "--json") json_out = next();
    else if (a == "--diagnose") diagnose = true;
    else if (a == "--arcs") arcs_kind = next();
    else if (a == "--minima") minima_kind = next();
    else if (a == "--sections") sections_kind = next();
    else if (a == "--section-prominence") section_prom = std::stod(next());
    else if (a == "--rules") rules_kind = next();
    else if (a == "--junction") base.junction_offset = std::stod(next());
    else if (a == "--perimeter") base.perimeter_prominence = std::stod(next());
    else if (a == "--section") base.section_prominence = std::stod(next());
    else if (a == "--taper") base.section_taper = std::stod(next());
    else if (a == "--bend") base.section_bend = std::stod(next());
    else if (a == "--taper-window") base.section_taper_window = std::stod(next());
    else if (a == "--denoise" || a == "--pos-smooth") g_position_passes = std::stoi(next());
    else if (a == "--curv-smooth") g_curvature.smoothing_passes = std::stoi(next());
    else if (a == "--curv-weight") g_curvature.smoothing_weight = std::stod(next());
    else if (a == "--cutoff") base.cutoff = std::stod(next());
    else if (a == "--delta") base.delta = std::stod(next());
    else if (a == "--min-depth") base.min_depth = std::stod(next());
    else if (a == "--profile") profile = next();
    else if (a == "--branches") branches_kind = next();
    else if (a == "--limb-base") base.limb_base_offset = std::stod(next());
    else if (a == "--limb-min") base.limb_base_min_length = std::stod(next());
    else if (a == "--quick") quick = true;
    else if (a == "--limb-merge") base.limb_base_merge = std::stod(next());
    else if (a == "--merge-radius") base.joint_merge_radius = std::stod(next());
    else if (a == "--base-merge-radius") base.base_merge_radius = std::stod(next());
    else if (a == "--root-merge") base.root_merge_radius = std::stod(next());
    else if (a == "--try") tries.push_back(next());
    else if (a == "--try-kinds") try_kinds = next();
    else if (a == "--real") real = next();
    else {
      std::fprintf(stderr, "usage: bench_skeleton_eval [--poses N] [--first SEED] [--noise X] [--resolution R] [--json out.json] [--diagnose] [--junction X] [--perimeter X] [--arcs KIND] [--rules KIND|all] [--denoise N] [--curv-smooth N] [--curv-weight W] [--cutoff F] [--delta D] [--min-depth X] [--profile KIND:TIP] [--branches KIND] [--limb-base X] [--limb-min X] [--limb-merge R] [--merge-radius R] [--base-merge-radius R] [--try NAME:key=value,...]... [--try-kinds KIND|all] [--quick] [--minima KIND] [--section X] [--sections KIND] [--section-prominence P] [--taper T] [--taper-window W] [--real MESH|gen:KIND:SEED]\n");
      return 2;
    }
  }
  if (!real.empty()) {
    dump_real(real, base);
    return 0;
  }
  if (!tries.empty()) {
    for (const std::string& kn : {std::string("hand"), std::string("humanoid"), std::string("quadruped")}) {
      if (try_kinds != "all" && try_kinds.find(kn) == std::string::npos) continue;
      compare_tries(kn == "hand" ? shapes::Kind::hand : kn == "humanoid" ? shapes::Kind::humanoid : shapes::Kind::quadruped,
                    kn.c_str(), first, poses, noise, resolution, base, tries);
    }
    return 0;
  }
  if (!rules_kind.empty()) {
    std::vector<Rule> rules;
    rules.push_back({});  // the current default
    for (bool gauss : {false, true})
      for (bool dip : {true, false})
        for (double neg : {0.0, 0.01})
          for (double prom : {0.0, 0.01, 0.02})
            for (double de : {0.1, 0.125, 0.15}) rules.push_back({neg, prom, dip, de, 0.0, gauss});
    for (double pr : {0.01, 0.02, 0.04, 0.08})
      for (double de : {0.1, 0.15})
        for (double end : {0.0, 0.03}) rules.push_back({0, 0, false, de, end, false, pr});
    for (const std::string& kn : {std::string("hand"), std::string("humanoid"), std::string("quadruped")}) {
      if (rules_kind != "all" && rules_kind != kn) continue;
      std::printf("## %s\n", kn.c_str());
      compare_rules(kn == "hand" ? shapes::Kind::hand : kn == "humanoid" ? shapes::Kind::humanoid : shapes::Kind::quadruped,
                    first, poses, noise, resolution, base, rules);
    }
    return 0;
  }
  auto kind_of = [](const std::string& k) {
    return k == "hand" ? shapes::Kind::hand : k == "humanoid" ? shapes::Kind::humanoid : shapes::Kind::quadruped;
  };
  if (!branches_kind.empty()) {
    study_branches(kind_of(branches_kind), first, poses, noise, resolution, base);
    return 0;
  }
  if (!profile.empty()) {
    auto colon = profile.find(':');
    profile_arc(kind_of(profile.substr(0, colon)), colon == std::string::npos ? "" : profile.substr(colon + 1), first, poses,
                noise, resolution, base);
    return 0;
  }
  if (!sections_kind.empty()) {
    study_sections(kind_of(sections_kind), first, poses, noise, resolution, base, section_prom);
    return 0;
  }
  if (!minima_kind.empty()) {
    dump_minima(kind_of(minima_kind), first, poses, noise, resolution, base);
    return 0;
  }
  if (!arcs_kind.empty()) {
    dump_arcs(arcs_kind == "hand" ? shapes::Kind::hand : arcs_kind == "humanoid" ? shapes::Kind::humanoid : shapes::Kind::quadruped,
              first, poses, noise, resolution, base);
    return 0;
  }
  const std::vector<double> cutoffs = {1, 5, 8, 10, 20};
  const std::vector<double> deltas = {0, 0.05, 0.1, 0.2};
  const std::vector<double> margins = {0, 0.03, 0.05, 0.08, 0.12};  // min_depth sweep (0 = thesis criterion only)
  std::map<std::string, std::vector<std::string>> table_margin;
  json report;
  report["poses"] = poses;
  report["noise"] = noise;
  std::printf("# control skeleton vs ground truth: %d random poses per kind (seeds %d-%d), noise +-%.2f %% of the bbox diagonal\n\n",
              poses, first, first + poses - 1, 100 * noise);
  std::printf("| kind | triangles | true joints | recall | precision | joints (mean) | constrictions (mean) | joints inside | polyline points inside | pose-invariant counts | time per shape s |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|\n");
  std::map<std::string, std::vector<std::string>> table61, table62;
  std::string names_section;
  for (auto kind : {shapes::Kind::hand, shapes::Kind::humanoid, shapes::Kind::quadruped}) {
    const char* kname = kind == shapes::Kind::hand ? "hand" : kind == shapes::Kind::humanoid ? "humanoid" : "quadruped";
    int truth = 0, found = 0, joints = 0, correct = 0, constr = 0, j_in = 0, j_all = 0, p_in = 0, p_all = 0;
    std::size_t tris = 0;
    std::map<std::string, int> key_count;
    std::map<std::string, std::array<int, 3>> by_name;  // name -> {found, found as constriction, total}
    std::vector<double> c_cut(cutoffs.size(), 0), c_del(deltas.size(), 0);
    // Per variant: constrictions, found, truth, correct, joints (recall / precision of each setting).
    std::vector<std::array<double, 5>> v_cut(cutoffs.size()), v_del(deltas.size()), v_mar(margins.size());
    for (auto* v : {&v_cut, &v_del, &v_mar})
      for (auto& a : *v) a.fill(0);
    auto score = [&](Analysed& a, const SkeletonParams& sp, std::array<double, 5>& acc) {
      ControlSkeleton k = compute_skeleton(a.shape.mesh, a.graph, sp);
      keep_inside(a.shape.mesh, k);  // as extract_skeleton does
      JointMatch m = match_joints(k, joint_positions(a.shape.truth), 0.05 * a.diag, a.shape.truth.tips);
      acc[0] += k.count(JointType::constriction), acc[1] += m.found, acc[2] += m.truth, acc[3] += m.correct,
          acc[4] += m.joints;
    };
    std::vector<SkeletonParams> variants;
    for (double per : {0.0, 0.01, 0.02, 0.04})
      for (double jo : {-1.0, 0.02})
        for (double de : {0.1, 0.15}) {
          SkeletonParams v = base;
          v.min_persistence = per, v.junction_offset = jo, v.delta = de;
          variants.push_back(v);
        }
    for (double ratio : {0.3, 0.5}) {
      SkeletonParams v = base;
      v.junction_offset = 0.02, v.junction_ratio = ratio;
      variants.push_back(v);
    }
    std::vector<std::array<double, 4>> var_acc(variants.size(), {0, 0, 0, 0});
    std::vector<std::map<std::string, int>> var_keys(variants.size());
    std::map<std::string, std::map<std::string, int>> miss_why;  // --diagnose: true joint -> why missed -> poses
    std::map<std::string, int> false_where;                      // --diagnose: "type near joint" -> count
    double seconds = 0;
    for (int s = first; s < first + poses; ++s) {
      auto t0 = std::chrono::steady_clock::now();
      Analysed a = analyse(kind, static_cast<std::uint64_t>(s), noise, resolution);
      ControlSkeleton sk = compute_skeleton(a.shape.mesh, a.graph, base);
      keep_inside(a.shape.mesh, sk);  // as extract_skeleton does (the generated shapes are closed)
      seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      tris = a.shape.mesh.n_faces();
      const double radius = 0.05 * a.diag;
      JointMatch jm = match_joints(sk, joint_positions(a.shape.truth), radius, a.shape.truth.tips);
      truth += jm.truth, found += jm.found, joints += jm.joints, correct += jm.correct;
      constr += sk.count(JointType::constriction);
      for (std::size_t t = 0; t < a.shape.truth.joints.size(); ++t) {
        auto& e = by_name[a.shape.truth.joints[t].name];
        ++e[2];
        if (jm.nearest[t] >= 0) {
          ++e[0];
          if (sk.joints[jm.nearest[t]].type == JointType::constriction) ++e[1];
        }
      }
      InsideCheck ic = inside_check(a.shape.mesh, sk);
      j_in += ic.joints_inside, j_all += ic.joints, p_in += ic.points_inside, p_all += ic.points;
      ++key_count[counts_key(sk)];
      if (quick && !diagnose) continue;
      if (diagnose) {
        // Candidate settings: recall / precision and the counts of each (summarised after the poses).
        for (std::size_t vi = 0; vi < variants.size() && !quick; ++vi) {
          ControlSkeleton k = compute_skeleton(a.shape.mesh, a.graph, variants[vi]);
          keep_inside(a.shape.mesh, k);
          JointMatch m = match_joints(k, joint_positions(a.shape.truth), radius, a.shape.truth.tips);
          auto& acc = var_acc[vi];
          acc[0] += m.found, acc[1] += m.truth, acc[2] += m.correct, acc[3] += m.joints;
          ++var_keys[vi][counts_key(k)];
        }
        std::printf("%s seed %d: counts %s\n", kname, s, counts_key(sk).c_str());
        const auto& tj = a.shape.truth.joints;
        for (std::size_t t = 0; t < tj.size(); ++t) {
          if (jm.nearest[t] >= 0) continue;
          int best = -1;
          double bd = 1e300;
          for (const auto& j : sk.joints)
            if ((j.position - tj[t].position).norm() < bd) bd = (j.position - tj[t].position).norm(), best = j.id;
          // Signed f_I offset of that joint from the skeleton point nearest to the true joint (> 0: toward the tip).
          int pv = -1;
          double pd = 1e300;
          for (std::size_t v = 0; v < sk.vertex_point.size(); ++v)
            if ((sk.vertex_point[v] - tj[t].position).norm() < pd) pd = (sk.vertex_point[v] - tj[t].position).norm(), pv = int(v);
          auto fprop = require(a.shape.mesh, attr::morse_f_initial);
          double df = best >= 0 && pv >= 0 ? sk.joints[best].f_initial - fprop[VertexHandle(pv)] : 0;
          {
            std::string why = best < 0 ? "none" : joint_type_name(sk.joints[best].type);
            why += bd <= 0.08 * a.diag ? " at 0.05-0.08" : " beyond 0.08";
            ++miss_why[tj[t].name][why];
          }
          std::printf("  miss %-16s nearest %-12s at %.3f diag, df %+.3f; skeleton point at %.3f diag\n", tj[t].name.c_str(),
                      best >= 0 ? joint_type_name(sk.joints[best].type) : "-", bd / a.diag, df, pd / a.diag);
        }
        for (const auto& j : sk.joints) {
          double bd = 1e300;
          std::string bn;
          std::size_t bt = 0;
          for (std::size_t t = 0; t < tj.size(); ++t)
            if ((j.position - tj[t].position).norm() < bd) bd = (j.position - tj[t].position).norm(), bn = tj[t].name, bt = t;
          bool tip = false;
          for (const auto& p : a.shape.truth.tips) tip = tip || (j.position - p).norm() <= radius;
          if (bd <= radius || tip) continue;
          // Is that true joint found by another skeleton joint (this one is then an extra joint), or missed (this one
          // is a misplaced joint)? And the nearest other skeleton joint (duplicates).
          const bool base_joint = j.type == JointType::branch && j.arc >= 0;
          const std::string jt = std::string(base_joint ? "base" : joint_type_name(j.type));
          const std::string fate = jm.nearest[bt] >= 0 ? std::string(" (truth found by ") + joint_type_name(sk.joints[jm.nearest[bt]].type) + ")"
                                                       : std::string(" (truth missed)");
          double od = 1e300;
          int oj = -1;
          for (const auto& o : sk.joints)
            if (o.id != j.id && (o.position - j.position).norm() < od) od = (o.position - j.position).norm(), oj = o.id;
          ++false_where[jt + " near " + bn + (bd <= 0.08 * a.diag ? " (0.05-0.08)" : " (beyond 0.08)") + fate];
          std::printf("  false %-12s nearest %-16s at %.3f diag (g_hat %.3f)%s; nearest joint %s at %.3f diag\n", jt.c_str(),
                      bn.c_str(), bd / a.diag, j.g_hat, fate.c_str(), oj >= 0 ? joint_type_name(sk.joints[oj].type) : "-",
                      od / a.diag);
        }
        continue;
      }
      for (std::size_t c = 0; c < cutoffs.size(); ++c) {
        SkeletonParams sp = base;  // the sweep varies one parameter of the evaluated setting
        sp.cutoff = cutoffs[c];
        score(a, sp, v_cut[c]);
        c_cut[c] = v_cut[c][0];
      }
      for (std::size_t d = 0; d < deltas.size(); ++d) {
        SkeletonParams sp = base;  // the sweep varies one parameter of the evaluated setting
        sp.delta = deltas[d];
        score(a, sp, v_del[d]);
        c_del[d] = v_del[d][0];
      }
      for (std::size_t e = 0; e < margins.size(); ++e) {
        SkeletonParams sp = base;  // the sweep varies one parameter of the evaluated setting
        sp.min_depth = margins[e];
        score(a, sp, v_mar[e]);
      }
    }
    if (diagnose) {
      std::printf("%s misses over %d poses (true joint: nearest skeleton joint's type and distance in diag x poses):\n", kname, poses);
      for (auto& [name, m] : miss_why) {
        std::printf("  %-16s", name.c_str());
        for (auto& [why, n] : m) std::printf(" %s x%d;", why.c_str(), n);
        std::printf("\n");
      }
      std::printf("%s false joints over %d poses (type, nearest true joint, distance):\n", kname, poses);
      for (auto& [w, n] : false_where) std::printf("  %-80s x%d\n", w.c_str(), n);
    }
    for (std::size_t vi = 0; vi < variants.size() && diagnose && !quick; ++vi) {
      int best = 0;
      std::string bk;
      for (auto& [k, n] : var_keys[vi])
        if (n > best) best = n, bk = k;
      std::printf("%s variant ratio %.2f persistence %.3f junction %.3f delta %.2f min_depth %.2f: R %.1f %% P %.1f %% invariant %d/%d (%s)\n", kname, variants[vi].junction_ratio,
                  variants[vi].min_persistence, variants[vi].junction_offset, variants[vi].delta, variants[vi].min_depth,
                  100 * var_acc[vi][0] / std::max(1.0, var_acc[vi][1]), 100 * var_acc[vi][2] / std::max(1.0, var_acc[vi][3]), best,
                  poses, bk.c_str());
    }
    int mode = 0;
    std::string mode_key;
    for (auto& [k, n] : key_count)
      if (n > mode) mode = n, mode_key = k;
    std::printf("| %s | %zu | %.1f | %.1f %% | %.1f %% | %.1f | %.1f | %d/%d | %.2f %% | %d/%d (%s) | %.2f |\n", kname, tris,
                double(truth) / poses, 100.0 * found / std::max(1, truth), 100.0 * correct / std::max(1, joints),
                double(joints) / poses, double(constr) / poses, j_in, j_all, 100.0 * p_in / std::max(1, p_all), mode,
                poses, mode_key.c_str(), seconds / poses);
    std::vector<std::string> row61, row62;
    auto cell = [&](const std::array<double, 5>& a) {
      char b[96];
      std::snprintf(b, sizeof b, "%.1f (R %.0f %%, P %.0f %%)", a[0] / poses, 100 * a[1] / std::max(1.0, a[2]),
                    100 * a[3] / std::max(1.0, a[4]));
      return std::string(b);
    };
    for (auto& a : v_cut) row61.push_back(cell(a));
    for (auto& a : v_del) row62.push_back(cell(a));
    std::vector<std::string> rowm;
    for (auto& a : v_mar) rowm.push_back(cell(a));
    table_margin[kname] = rowm;
    table61[kname] = row61;
    table62[kname] = row62;
    char buf[256];
    names_section += std::string("\n**") + kname + "**: ";
    json names = json::object();
    for (auto& [name, e] : by_name) {
      std::snprintf(buf, sizeof buf, "%s %d/%d (%d as constriction); ", name.c_str(), e[0], e[2], e[1]);
      names_section += buf;
      names[name] = {{"found", e[0]}, {"as_constriction", e[1]}, {"total", e[2]}};
    }
    report["kinds"][kname] = {{"triangles", tris},
                              {"recall", double(found) / std::max(1, truth)},
                              {"precision", double(correct) / std::max(1, joints)},
                              {"joints_inside", j_in},
                              {"joints", j_all},
                              {"points_inside_fraction", double(p_in) / std::max(1, p_all)},
                              {"pose_invariant", mode},
                              {"counts_mode", mode_key},
                              {"names", names},
                              {"constrictions_by_cutoff", c_cut},
                              {"constrictions_by_delta", c_del}};
  }
  std::printf("\ncounts are root/branch/extremity/constriction; pose-invariant = poses whose counts equal the most common ones\n");
  std::printf("\n## true joints found (within 5 %% of the diagonal), and how many of them as constrictions\n%s\n",
              names_section.c_str());
  if (diagnose) return 0;  // the parameter sweeps were skipped
  std::printf("\n## mean number of constrictions vs f_tau (Delta = %g), like thesis Table 6.1\n\n| kind |", base.delta);
  for (double c : cutoffs) std::printf(" f_tau = %g |", c);
  std::printf("\n|---|");
  for (std::size_t i = 0; i < cutoffs.size(); ++i) std::printf("---|");
  std::printf("\n");
  for (auto& [k, row] : table61) {
    std::printf("| %s |", k.c_str());
    for (auto& x : row) std::printf(" %s |", x.c_str());
    std::printf("\n");
  }
  std::printf("\n## mean number of constrictions vs Delta (f_tau = %g), like thesis Table 6.2\n\n| kind |", base.cutoff);
  for (double d : deltas) std::printf(" Delta = %g |", d);
  std::printf("\n|---|");
  for (std::size_t i = 0; i < deltas.size(); ++i) std::printf("---|");
  std::printf("\n");
  for (auto& [k, row] : table62) {
    std::printf("| %s |", k.c_str());
    for (auto& x : row) std::printf(" %s |", x.c_str());
    std::printf("\n");
  }
  std::printf("\n## min_depth (beyond the thesis): local minima of g_hat this far below their surroundings (within 0.1 in f_I) are constrictions too; 0 = thesis (negative minima only)\n\n| kind |");
  for (double e : margins) std::printf(" min_depth = %g |", e);
  std::printf("\n|---|");
  for (std::size_t i = 0; i < margins.size(); ++i) std::printf("---|");
  std::printf("\n");
  for (auto& [k, row] : table_margin) {
    std::printf("| %s |", k.c_str());
    for (auto& x : row) std::printf(" %s |", x.c_str());
    std::printf("\n");
  }
  std::printf("\ncells: mean constrictions per shape (recall, precision of the whole skeleton with that setting)\n");
  if (!json_out.empty()) {
    FILE* f = std::fopen(json_out.c_str(), "w");
    if (f) {
      std::fputs(report.dump(2).c_str(), f);
      std::fclose(f);
    }
  }
  return 0;
}
#else
#include <cstdio>
int main() {
  std::puts("bench_skeleton_eval: this build has no reeb::shapes module (generated characters unavailable)");
  return 0;
}
#endif
