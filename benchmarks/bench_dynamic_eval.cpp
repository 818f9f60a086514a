// bench_dynamic_eval: motion segmentation (thesis §8.3) against ground truth (issue 9).
//
//   bench_dynamic_eval [--poses N] [--first-pose P] [--frames F] [--kinds hand,humanoid,quadruped] [--resolution R]
//                      [--min-relative X] [--arc-relative A] [--floor-relative F] [--threshold-radius-power P] [--merge-ratio M] [--merge-span S] [--[no-]merge-above-threshold] [--delta D] [--cutoff C] [--band B] [--end-drop E] [--end-drop-deepest|--end-drop-at-delta] [--[no-]end-limb-level]
//                      [--barycenter] [--no-fit] [--rigid-fraction R] [--end-centroid-prior] [--refit N] [--refit-any] [--closed-saddle-sides] [--merge-cut-midway] [--saddle-side-fit 0|1|2] [--saddle-side-reach F] [--saddle-side-rigid R] [--[no-]saddle-side-split] [--[no-]end-saddle-side-fit] [--[no-]unfiltered-support] [--merge-prefer-fit R] [--end-trim T] [--[no-]end-prefer-limb] [--end-reach F] [--end-blend-fit] [--end-axis-step S] [--data DIR] [--skip-generated]
//                      [--skip-cylinder] [--skip-speed] [--repeats K] [--full-load] [--load-threads N]
//                      [--verbose] [--json out.json] [--bend JOINT:X,Y,Z ...]
//
// Item 1 (generated animations, reeb::shapes::generate_animation: rest pose ->
// random pose SEED, F frames): every truth joint whose bend over the sequence
// exceeds 15 degrees is a target. The bend of joint j is the largest angle, over
// frames and children c, between the child bone j->c and its rest direction once
// the parent bone p->j is aligned with its rest direction (minimal rotation).
// Targets and elastic nodes are matched one to one, closest pairs first, when
// closer than min(5 % of the bbox diagonal, half the distance from the joint to
// its nearest other joint). Errors are measured in the first frame, where the
// nodes live: |node - joint| / bbox diagonal and |dy| / bbox height.
// Poses P..P+N-1 (--first-pose P, default 1): tune on 1-3, hold out 4-6 with
// --first-pose 4 --poses 3. "Spurious" elastic nodes have no joint bending
// more than 5 degrees within that joint's matching radius ("unmatched" =
// elastic - matched, which counts nodes at joints bending 5-15 degrees too).
// Item 2 (the rigged cylinder of DIR/anim/cylinder-all): rest + poses-K frames;
// joints from the .tgf, bends from the per-bone transforms (.Tmat), parts from
// the largest weight of each vertex (.DMAT), compared with our segments.
// Item 4 (speed): the 12 horse-gallop frames resampled to 48 frames (4 per
// interval, linear, cyclic) written to a scratch folder; loading timed apart
// from the analysis, wall clock and process CPU time (all threads).
// --bend JOINT:X,Y,Z (repeatable) animates only the named joints (axis * degrees, world axes of
// the rest pose) instead of the random poses: single-joint probes of a miss.
// --full-load loads every frame with load_mesh (the reader before the
// positions-only path), --load-threads N its thread count.
#if __has_include("reeb/shapes/shapes.h") && __has_include("reeb/dynamic/motion.h")
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <numeric>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "reeb/dynamic/animation.h"
#include "reeb/dynamic/motion.h"
#include "reeb/mesh/attributes.h"
#include "reeb/mesh/errors.h"
#include "reeb/mesh/io.h"
#include "reeb/shapes/shapes.h"

using namespace reeb;
using json = nlohmann::json;
namespace fs = std::filesystem;

namespace {

constexpr double kPi = 3.14159265358979323846;

/// Connected pieces (over shared edges) of the faces of each segment label:
/// pieces[label] = the face counts of its pieces, largest first.
std::vector<std::vector<int>> label_pieces(const Mesh& mesh, const std::vector<int>& face_segment, int n_labels) {
  const int nf = static_cast<int>(face_segment.size());
  std::vector<int> comp(nf, -1);
  std::vector<std::vector<int>> pieces(n_labels);
  std::vector<int> stack;
  for (int s = 0; s < nf; ++s) {
    if (comp[s] >= 0 || face_segment[s] < 0) continue;
    const int l = face_segment[s];
    int size = 0;
    comp[s] = s;
    stack.assign(1, s);
    while (!stack.empty()) {
      const int f = stack.back();
      stack.pop_back();
      ++size;
      for (auto g : mesh.ff_range(FaceHandle(f))) {
        const int gi = g.idx();
        if (gi < nf && comp[gi] < 0 && face_segment[gi] == l) comp[gi] = s, stack.push_back(gi);
      }
    }
    if (l < n_labels) pieces[l].push_back(size);
  }
  for (auto& p : pieces) std::sort(p.rbegin(), p.rend());
  return pieces;
}

/// The filtered L_d profile (g_hat / max g_hat over the mesh) of the arc whose
/// contour barycenter passes nearest to `joint`, in 32 bins, the joint's level
/// marked with '|', found maxima with '*'. For --verbose diagnostics of misses.
std::string profile_near(dynamic::Animation& anim, const dynamic::MotionSegmentation& ms, const Vec3& joint,
                         double diag, int only_arc = -1, double node_f = NAN) {
  const auto& g = ms.graph;
  int best = -1;
  double bd = 1e300;
  for (std::size_t v = 0; v < anim.original_vertices && v < g.vertex_arc.size(); ++v)
    if (g.vertex_arc[v] >= 0 && (only_arc < 0 || g.vertex_arc[v] == only_arc) &&
        (g.contour_barycenter[v] - joint).norm() < bd)
      bd = (g.contour_barycenter[v] - joint).norm(), best = static_cast<int>(v);
  if (best < 0) return "      (no regular vertex)\n";
  const int arc = g.vertex_arc[best];
  const auto f = require(anim.mesh, attr::morse_f_initial);
  double gmax = 0;
  for (const auto& sg : ms.signals)
    for (double x : sg.g_hat.values)
      if (std::isfinite(x)) gmax = std::max(gmax, x);
  std::ostringstream o;
  const auto& sig = ms.signals[arc].g_hat;
  const double fv = f[VertexHandle(best)];
  o << "      arc " << arc << " (" << g.arcs[arc].vertices.size() << " vertices, f_I " << sig.start << ".."
    << sig.start + sig.length() << "), nearest barycenter " << bd / diag << " diag at f_I " << fv
    << (std::isfinite(node_f) ? "; node at f_I " + std::to_string(node_f) : std::string()) << "; g_hat / max (%):";
  const std::size_t n = sig.values.size(), bins = 32;
  for (std::size_t b = 0; b < bins && n; ++b) {
    const std::size_t i0 = b * n / bins, i1 = std::max(i0 + 1, (b + 1) * n / bins);
    double mx = 0;
    bool has_max = false, here = false, node_here = false;
    for (std::size_t i = i0; i < i1 && i < n; ++i) {
      if (std::isfinite(sig.values[i])) mx = std::max(mx, sig.values[i]);
      for (std::size_t k : ms.signals[arc].maxima) has_max = has_max || k == i;
      here = here || std::abs(sig.position(i) - fv) <= 0.5 * sig.step;
      node_here = node_here || (std::isfinite(node_f) && std::abs(sig.position(i) - node_f) <= 0.5 * sig.step);
    }
    char buf[40];
    std::snprintf(buf, sizeof buf, " %s%s%.2g%s", here ? "|" : "", node_here ? "^" : "", 100 * mx / std::max(gmax, 1e-300),
                  has_max ? "*" : "");
    o << buf;
  }
  o << "\n";
  return o.str();
}

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }
/// CPU time of the process (all threads), seconds.
double cpu_now() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

struct Options {
  int poses = 5;
  int first_pose = 1;
  int frames = 8;
  int resolution = 0;
  int repeats = 5;
  std::vector<std::string> kinds{"humanoid", "quadruped", "hand"};
  std::string data = "../shared/data";
  std::string json_out;
  bool generated = true, cylinder = true, speed = true, verbose = false;
  bool full_load = false;     // item 4: load every frame with load_mesh (no positions-only fast path)
  unsigned load_threads = 0;  // item 4: threads of the positions-only reader (0 = up to 2)
  dynamic::MotionParams motion;
  std::map<std::string, Vec3> bend;  // --bend NAME:X,Y,Z: that joint alone (no random pose), axis * degrees
};

struct Box {
  Vec3 lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
  void add(const Vec3& p) {
    for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], p[k]), hi[k] = std::max(hi[k], p[k]);
  }
  double diagonal() const { return (hi - lo).norm(); }
  double height() const { return hi[1] - lo[1]; }
};

Box box_of(const std::vector<Vec3>& pts, std::size_t n) {
  Box b;
  for (std::size_t i = 0; i < n; ++i) b.add(pts[i]);
  return b;
}

double angle_between(Vec3 a, Vec3 b) {
  const double na = a.norm(), nb = b.norm();
  if (na <= 0 || nb <= 0) return 0;
  return std::acos(std::clamp(dot(a, b) / (na * nb), -1.0, 1.0));
}

/// Rotates x by the minimal rotation that takes direction `from` onto direction `to`.
Vec3 align(const Vec3& from, const Vec3& to, const Vec3& x) {
  Vec3 a = from.normalized(), b = to.normalized();
  Vec3 axis = cross(a, b);
  const double s = axis.norm(), c = dot(a, b);
  if (s < 1e-12) return c > 0 ? x : -x;  // parallel / antiparallel (the latter does not occur here)
  axis /= s;
  const double ang = std::atan2(s, c);
  // Rodrigues.
  return x * std::cos(ang) + cross(axis, x) * std::sin(ang) + axis * dot(axis, x) * (1 - std::cos(ang));
}

/// A target joint and the node matched to it (-1 when none).
struct Match {
  int joint = -1;
  int node = -1;
  double dist = 0, dy = 0;
};

/// One-to-one greedy matching, closest pairs first, within radius[j].
std::vector<Match> match(const std::vector<int>& targets, const std::vector<Vec3>& joint_pos,
                         const std::vector<double>& radius, const std::vector<dynamic::Node>& nodes) {
  struct Pair {
    double d;
    int t, n;
  };
  std::vector<Pair> pairs;
  for (int t = 0; t < static_cast<int>(targets.size()); ++t)
    for (const auto& n : nodes) {
      if (n.type != dynamic::NodeType::elastic) continue;
      const double d = (n.position - joint_pos[targets[t]]).norm();
      if (d < radius[targets[t]]) pairs.push_back({d, t, n.id});
    }
  std::sort(pairs.begin(), pairs.end(), [](const Pair& a, const Pair& b) { return a.d < b.d; });
  std::vector<Match> out(targets.size());
  std::vector<char> used(nodes.size(), 0);
  for (int t = 0; t < static_cast<int>(targets.size()); ++t) out[t].joint = targets[t];
  for (const auto& p : pairs) {
    if (out[p.t].node >= 0 || used[p.n]) continue;
    out[p.t].node = p.n;
    used[p.n] = 1;
    out[p.t].dist = p.d;
    out[p.t].dy = std::abs(nodes[p.n].position[1] - joint_pos[targets[p.t]][1]);
  }
  return out;
}

/// Matching radius of each joint: min(cap, half the distance to the nearest other joint).
std::vector<double> match_radius(const std::vector<Vec3>& joints, double cap) {
  std::vector<double> r(joints.size(), cap);
  for (std::size_t i = 0; i < joints.size(); ++i)
    for (std::size_t k = 0; k < joints.size(); ++k) {
      if (i == k) continue;
      const double d = (joints[i] - joints[k]).norm();
      if (d > 1e-9) r[i] = std::min(r[i], 0.5 * d);
    }
  return r;
}

struct Tally {
  int shapes = 0, targets = 0, matched = 0, elastic = 0, unmatched = 0, spurious = 0, reachable = 0, matched_reachable = 0;
  double sum_err = 0, sum_dy = 0, max_err = 0, max_dy = 0;
  double seconds = 0;
  std::size_t triangles = 0;
  std::map<std::string, std::array<int, 2>> per_joint;  // name -> (matched, targets)
  std::map<std::string, std::vector<double>> per_joint_err;  // name -> errors / diag of its matches
  void add_match(const Match& m, double diag, double height) {
    ++targets;
    if (m.node < 0) return;
    ++matched;
    sum_err += m.dist / diag;
    sum_dy += m.dy / height;
    max_err = std::max(max_err, m.dist / diag);
    max_dy = std::max(max_dy, m.dy / height);
  }
};

// ---------------------------------------------------------------- item 1
json run_generated(const Options& o) {
  std::printf("## Item 1: generated animations (random poses %d..%d per kind, %d frames, rest -> pose)\n\n",
              o.first_pose, o.first_pose + o.poses - 1, o.frames);
  std::printf("parameters: f_tau %.3g, Delta %.3g, min_relative %.3g, merge_ratio %.3g, epsilon %.3g, position %s%s, "
              "band %.3g, end_drop %.3g, arc_relative %.3g, floor_relative %.3g, merge_span %.3g\n\n",
              o.motion.cutoff, o.motion.delta, o.motion.min_relative, o.motion.merge_ratio, o.motion.epsilon,
              o.motion.weighted_position ? "weighted" : "barycenter", o.motion.joint_fit ? " + joint fit" : "", o.motion.band, o.motion.end_drop, o.motion.arc_relative, o.motion.floor_relative, o.motion.merge_span);
  json out = json::object();
  std::printf("| kind | triangles | joints > 15 deg | matched | reachable: matched | mean error / diag | max | mean |dy| / height | max | elastic nodes | unmatched elastic | spurious | analysis s |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  std::vector<std::string> detail;
  for (const auto& kname : o.kinds) {
    Tally tally;
    for (int pose = o.first_pose; pose < o.first_pose + o.poses; ++pose) {
      shapes::ShapeParams sp;
      sp.kind = shapes::parse_kind(kname);
      if (o.bend.empty()) sp.random_pose = static_cast<std::uint64_t>(pose);
      else sp.pose = o.bend;
      if (o.resolution > 0) sp.resolution = o.resolution;
      std::vector<shapes::Shape> frames = shapes::generate_animation(sp, o.frames);
      const auto& truth0 = frames.front().truth;
      const int nj = static_cast<int>(truth0.joints.size());
      // Bends.
      std::vector<double> bend(nj, 0.0);
      for (int j = 0; j < nj; ++j) {
        const int p = truth0.joints[j].parent;
        if (p < 0) continue;
        for (int c = 0; c < nj; ++c) {
          if (truth0.joints[c].parent != j) continue;
          for (const auto& fr : frames) {
            const auto& J = fr.truth.joints;
            const Vec3 u0 = truth0.joints[j].position - truth0.joints[p].position;
            const Vec3 ut = J[j].position - J[p].position;
            const Vec3 w0 = truth0.joints[c].position - truth0.joints[j].position;
            const Vec3 wt = J[c].position - J[j].position;
            if (u0.norm() < 1e-9 || w0.norm() < 1e-9) continue;
            bend[j] = std::max(bend[j], angle_between(align(ut, u0, wt), w0) * 180 / kPi);
          }
        }
      }
      std::vector<Mesh> meshes;
      meshes.reserve(frames.size());
      for (auto& fr : frames) meshes.push_back(std::move(fr.mesh));
      dynamic::Animation anim = dynamic::animation_from_meshes(meshes);
      meshes.clear();
      auto t0 = Clock::now();
      dynamic::MotionSegmentation ms = dynamic::analyze_motion(anim, o.motion);
      tally.seconds += since(t0);
      const Box box = box_of(anim.frames[0], anim.original_vertices);
      std::vector<Vec3> jp;
      for (const auto& j : truth0.joints) jp.push_back(j.position);
      const std::vector<double> radius = match_radius(jp, 0.05 * box.diagonal());
      std::vector<int> targets;
      for (int j = 0; j < nj; ++j)
        if (bend[j] > 15.0) targets.push_back(j);
      const std::vector<Match> matches = match(targets, jp, radius, ms.nodes);
      int matched_here = 0;
      // Reachable: some contour barycenter of the first frame lies within the joint's radius
      // (joints inside the torso, where a limb meets it, are not on any contour's axis).
      std::vector<char> reach(nj, 0);
      for (int t : targets)
        for (const auto& b : ms.graph.contour_barycenter)
          if ((b - jp[t]).norm() < radius[t]) {
            reach[t] = 1;
            break;
          }
      for (const auto& m : matches) {
        if (reach[m.joint]) ++tally.reachable, tally.matched_reachable += m.node >= 0;
        tally.add_match(m, box.diagonal(), box.height());
        auto& pj = tally.per_joint[truth0.joints[m.joint].name];
        ++pj[1];
        if (m.node >= 0) {
          ++pj[0], ++matched_here;
          tally.per_joint_err[truth0.joints[m.joint].name].push_back(m.dist / box.diagonal());
        }
      }
      const int elastic = ms.count(dynamic::NodeType::elastic);
      tally.elastic += elastic;
      tally.unmatched += elastic - matched_here;
      for (const auto& n : ms.nodes) {
        if (n.type != dynamic::NodeType::elastic) continue;
        bool near = false;
        for (int j = 0; j < nj; ++j) near = near || (bend[j] > 5.0 && (n.position - jp[j]).norm() < radius[j]);
        tally.spurious += !near;
      }
      ++tally.shapes;
      tally.triangles = anim.original_faces;
      if (o.verbose) {
        std::ostringstream s;
        s << kname << " pose " << pose << ": " << targets.size() << " targets, " << matched_here << " matched, "
          << elastic << " elastic, " << ms.edges.size() << " segments (" << ms.components << " regions), L_d max "
          << ms.deviation_max << "\n";
        const auto pieces = label_pieces(anim.mesh, ms.face_segment, static_cast<int>(ms.edges.size()));
        for (std::size_t e = 0; e < pieces.size(); ++e) {
          if (pieces[e].size() < 2) continue;
          const auto& ed = ms.edges[e];
          s << "    segment " << e << " (arc " << ed.arc << ", " << dynamic::node_type_name(ms.nodes[ed.from].type) << " "
            << ed.from << " -> " << dynamic::node_type_name(ms.nodes[ed.to].type) << " " << ed.to << ") in "
            << pieces[e].size() << " pieces, faces";
          for (int c : pieces[e]) s << " " << c;
          s << "\n";
        }
        for (int j = 0; j < nj; ++j) {
          if (bend[j] <= 1e-6) continue;
          s << "    " << truth0.joints[j].name << " bend " << bend[j];
          for (const auto& m : matches)
            if (m.joint == j) {
              s << (m.node >= 0 ? "  matched, err/diag " + std::to_string(m.dist / box.diagonal()) : "  MISSED");
              if (m.node >= 0) {
                const Vec3 d = (ms.nodes[m.node].position - jp[j]) / box.diagonal();
                char buf[96];
                std::snprintf(buf, sizeof buf, " (node - joint)/diag %+.4f %+.4f %+.4f%s%s", d[0], d[1], d[2],
                              ms.nodes[m.node].arc_end ? " [arc end]" : "", ms.nodes[m.node].fitted ? "" : " [not fitted]");
                s << buf;
              }
            }
          s << "\n";
          bool missed = false;
          for (const auto& m : matches) missed = missed || (m.joint == j && m.node < 0);
          if (missed) s << profile_near(anim, ms, jp[j], box.diagonal());
          // Large errors: the node's arc profile, the joint's level ('|', nearest contour barycenter on
          // that arc) and the node's level ('^').
          for (const auto& m : matches)
            if (m.joint == j && m.node >= 0 && m.dist > 0.01 * box.diagonal())
              s << profile_near(anim, ms, jp[j], box.diagonal(), ms.nodes[m.node].arc, ms.nodes[m.node].f_initial);
        }
        for (const auto& n : ms.nodes) {
          if (n.type != dynamic::NodeType::elastic) continue;
          int nearest = -1;
          double dn = 1e300;
          for (int j = 0; j < nj; ++j)
            if ((jp[j] - n.position).norm() < dn) dn = (jp[j] - n.position).norm(), nearest = j;
          s << "    elastic node " << n.id << " g " << n.measure << " nearest " << truth0.joints[nearest].name
            << " (bend " << bend[nearest] << ") at " << dn / box.diagonal() << " diag"
            << (n.arc_end ? " [arc end]" : "") << (n.fitted ? "" : " [not fitted]") << ", its contour barycenter at "
            << (jp[nearest] - n.contour_barycenter).norm() / box.diagonal() << " diag\n";
        }
        detail.push_back(s.str());
      }
    }
    const double mean_err = tally.matched ? tally.sum_err / tally.matched : NAN;
    const double mean_dy = tally.matched ? tally.sum_dy / tally.matched : NAN;
    std::printf("| %s | %zu | %d | %d (%.1f %%) | %d / %d | %.2f %% | %.2f %% | %.2f %% | %.2f %% | %d | %d | %d | %.3f |\n", kname.c_str(),
                tally.triangles, tally.targets, tally.matched, 100.0 * tally.matched / std::max(1, tally.targets),
                tally.matched_reachable, tally.reachable, 100 * mean_err, 100 * tally.max_err, 100 * mean_dy, 100 * tally.max_dy, tally.elastic, tally.unmatched, tally.spurious,
                tally.seconds / std::max(1, tally.shapes));
    json pj = json::object(), pe = json::object();
    for (const auto& [name, c] : tally.per_joint) pj[name] = {c[0], c[1]};
    for (const auto& [name, e] : tally.per_joint_err) pe[name] = e;
    out[kname] = {{"shapes", tally.shapes},          {"triangles", tally.triangles},
                  {"targets", tally.targets},        {"matched", tally.matched},
                  {"reachable", tally.reachable},    {"matched_reachable", tally.matched_reachable},
                  {"mean_error_diag", mean_err},     {"max_error_diag", tally.max_err},
                  {"mean_dy_height", mean_dy},       {"max_dy_height", tally.max_dy},
                  {"elastic_nodes", tally.elastic},  {"unmatched_elastic", tally.unmatched},
                  {"spurious_elastic", tally.spurious},
                  {"analysis_seconds_mean", tally.seconds / std::max(1, tally.shapes)},
                  {"per_joint", pj}, {"per_joint_errors", pe}};
    std::fflush(stdout);
  }
  std::printf("\nper joint (matched / targets):\n");
  for (const auto& kname : o.kinds) {
    std::printf("- %s:", kname.c_str());
    for (const auto& [name, c] : out[kname]["per_joint"].items())
      std::printf(" %s %d/%d", name.c_str(), c[0].get<int>(), c[1].get<int>());
    std::printf("\n");
  }
  std::printf("\nper joint errors of the matches (%% of the diagonal; mean [min..max]):\n");
  for (const auto& kname : o.kinds) {
    std::printf("- %s:", kname.c_str());
    for (const auto& [name, e] : out[kname]["per_joint_errors"].items()) {
      const std::vector<double> v = e.get<std::vector<double>>();
      if (v.empty()) continue;
      const auto mm = std::minmax_element(v.begin(), v.end());
      std::printf(" %s %.2f [%.2f..%.2f]", name.c_str(), 100 * std::accumulate(v.begin(), v.end(), 0.0) / v.size(),
                  100 * *mm.first, 100 * *mm.second);
    }
    std::printf("\n");
  }
  for (const auto& d : detail) std::printf("%s", d.c_str());
  std::printf("\n");
  return out;
}

// ---------------------------------------------------------------- item 2
std::vector<std::string> read_lines(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InvalidInputError(path + ": cannot open");
  std::vector<std::string> out;
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

/// libigl .DMAT (ascii): "cols rows", then cols * rows values, column-major.
std::vector<std::vector<double>> read_dmat(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InvalidInputError(path + ": cannot open");
  std::size_t cols = 0, rows = 0;
  if (!(in >> cols >> rows) || cols == 0 || rows == 0 || cols > 1000 || rows > 100000000)
    throw InvalidInputError(path + ": bad DMAT header");
  std::vector<std::vector<double>> m(rows, std::vector<double>(cols));
  for (std::size_t c = 0; c < cols; ++c)
    for (std::size_t r = 0; r < rows; ++r)
      if (!(in >> m[r][c])) throw InvalidInputError(path + ": truncated DMAT");
  return m;
}

/// .tgf: "index x y z" rows, '#', bones "a b" (1-based), '#'.
void read_tgf(const std::string& path, std::vector<Vec3>& joints, std::vector<std::array<int, 2>>& bones) {
  int section = 0;
  for (const auto& line : read_lines(path)) {
    if (line.find('#') != std::string::npos) {
      ++section;
      continue;
    }
    std::istringstream s(line);
    if (section == 0) {
      int i;
      double x, y, z;
      if (s >> i >> x >> y >> z) joints.push_back(Vec3(x, y, z));
    } else if (section == 1) {
      int a, b;
      if (s >> a >> b) bones.push_back({a - 1, b - 1});
    }
  }
}

/// .Tmat: per bone a 4 x 3 block (rows: 3 rotation rows, then translation), stacked.
std::vector<std::array<double, 9>> read_tmat_rotations(const std::string& path) {
  std::vector<double> v;
  std::ifstream in(path);
  if (!in) throw InvalidInputError(path + ": cannot open");
  for (double x; in >> x;) v.push_back(x);
  if (v.size() % 12 != 0) throw InvalidInputError(path + ": expected 4 x 3 blocks");
  std::vector<std::array<double, 9>> out;
  for (std::size_t b = 0; b < v.size() / 12; ++b) {
    std::array<double, 9> r{};
    for (int k = 0; k < 9; ++k) r[k] = v[12 * b + k];
    out.push_back(r);
  }
  return out;
}

/// Angle (degrees) of the relative rotation A^T B of two 3 x 3 matrices (row-major).
double relative_angle(const std::array<double, 9>& a, const std::array<double, 9>& b) {
  double tr = 0;  // trace(A^T B) = sum of elementwise products
  for (int k = 0; k < 9; ++k) tr += a[k] * b[k];
  return std::acos(std::clamp((tr - 1) / 2, -1.0, 1.0)) * 180 / kPi;
}

json run_cylinder(const Options& o) {
  const std::string dir = o.data + "/anim/cylinder-all";
  std::printf("## Item 2: rigged cylinder (%s)\n\n", dir.c_str());
  if (!fs::exists(dir)) {
    std::printf("skipped: %s is absent\n\n", dir.c_str());
    return nullptr;
  }
  std::vector<Vec3> joints;
  std::vector<std::array<int, 2>> bones;
  read_tgf(dir + "/cylinder.tgf", joints, bones);
  const auto weights = read_dmat(dir + "/cylinder.DMAT");
  std::printf("tgf: %zu joints, %zu bones; DMAT: %zu vertices x %zu weights (one column per bone)\n\n",
              joints.size(), bones.size(), weights.size(), weights.empty() ? 0 : weights[0].size());
  json out = json::object();
  std::printf("| sequence | frames | joint | bend (deg) | matched | error / diag | |dy| / height | |dx| / length |\n|---|---|---|---|---|---|---|---|\n");
  std::vector<std::string> seg_lines;
  for (const std::string seq : {"poses-1", "poses-2"}) {
    if (!fs::exists(dir + "/" + seq)) continue;
    std::vector<std::string> paths{dir + "/cylinder.obj"};
    std::vector<std::array<double, 9>> ident(bones.size(), {1, 0, 0, 0, 1, 0, 0, 0, 1});
    std::vector<std::vector<std::array<double, 9>>> rots{ident};
    for (int k = 1; k <= 4; ++k) {
      const std::string p = dir + "/" + seq + "/cylinder-" + std::to_string(k);
      if (!fs::exists(p + ".obj")) continue;
      paths.push_back(p + ".obj");
      rots.push_back(read_tmat_rotations(p + ".Tmat"));
    }
    dynamic::Animation anim = dynamic::load_animation(paths);
    dynamic::MotionSegmentation ms = dynamic::analyze_motion(anim, o.motion);
    const Box box = box_of(anim.frames[0], anim.original_vertices);
    // Bend at each joint: the largest relative rotation between two bones meeting there.
    std::vector<double> bend(joints.size(), 0.0);
    for (std::size_t a = 0; a < bones.size(); ++a)
      for (std::size_t b = a + 1; b < bones.size(); ++b) {
        int shared = -1;
        for (int x : bones[a])
          for (int y : bones[b])
            if (x == y) shared = x;
        if (shared < 0) continue;
        for (const auto& r : rots)
          if (a < r.size() && b < r.size()) bend[shared] = std::max(bend[shared], relative_angle(r[a], r[b]));
      }
    std::vector<int> targets;
    for (std::size_t j = 0; j < joints.size(); ++j)
      if (bend[j] > 15.0) targets.push_back(static_cast<int>(j));
    const std::vector<double> radius = match_radius(joints, 0.05 * box.diagonal());
    const std::vector<Match> matches = match(targets, joints, radius, ms.nodes);
    json jm = json::array();
    double sum_err = 0;
    int matched = 0;
    for (std::size_t j = 0; j < joints.size(); ++j) {
      const Match* m = nullptr;
      for (const auto& x : matches)
        if (x.joint == static_cast<int>(j)) m = &x;
      double dx = NAN;
      if (m && m->node >= 0) dx = std::abs(ms.nodes[m->node].position[0] - joints[j][0]) / (box.hi[0] - box.lo[0]);
      std::printf("| %s | %zu | %zu | %.1f | %s | %s | %s | %s |\n", seq.c_str(), paths.size(), j + 1, bend[j],
                  m ? (m->node >= 0 ? "yes" : "no") : "(< 15 deg)",
                  m && m->node >= 0 ? (std::to_string(100 * m->dist / box.diagonal()).substr(0, 5) + " %").c_str() : "",
                  m && m->node >= 0 ? (std::to_string(100 * m->dy / box.height()).substr(0, 5) + " %").c_str() : "",
                  m && m->node >= 0 ? (std::to_string(100 * dx).substr(0, 5) + " %").c_str() : "");
      if (m && m->node >= 0) sum_err += m->dist / box.diagonal(), ++matched;
      jm.push_back({{"joint", j + 1}, {"bend_deg", bend[j]}, {"target", m != nullptr},
                    {"matched", m && m->node >= 0}, {"error_diag", m && m->node >= 0 ? m->dist / box.diagonal() : -1.0},
                    {"dy_height", m && m->node >= 0 ? m->dy / box.height() : -1.0}});
    }
    // Segments vs the parts of the largest weights (face part = majority of its vertices' parts).
    const std::size_t nf = anim.original_faces;
    std::vector<int> part(nf, -1);
    std::size_t fi = 0;
    for (auto f : anim.mesh.faces()) {
      if (fi >= nf) break;
      std::map<int, int> cnt;
      for (auto v : anim.mesh.fv_range(f)) {
        const auto& w = weights.at(v.idx());
        ++cnt[static_cast<int>(std::max_element(w.begin(), w.end()) - w.begin())];
      }
      int best = -1, bc = 0;
      for (auto [p, c] : cnt)
        if (c > bc) best = p, bc = c;
      part[fi++] = best;
    }
    // Accuracy with each segment mapped to its majority part, and the Rand index error.
    std::map<std::pair<int, int>, std::size_t> joint_count;
    std::map<int, std::size_t> seg_count, part_count;
    for (std::size_t f = 0; f < nf; ++f) {
      ++joint_count[{ms.face_segment[f], part[f]}];
      ++seg_count[ms.face_segment[f]];
      ++part_count[part[f]];
    }
    std::map<int, std::pair<int, std::size_t>> seg_major;
    for (const auto& [k, c] : joint_count)
      if (c > seg_major[k.first].second) seg_major[k.first] = {k.second, c};
    std::size_t correct = 0;
    for (const auto& [s, pc] : seg_major) correct += pc.second;
    auto pairs = [](double n) { return n * (n - 1) / 2; };
    double same_both = 0, same_seg = 0, same_part = 0;
    for (const auto& [k, c] : joint_count) same_both += pairs(static_cast<double>(c));
    for (const auto& [k, c] : seg_count) same_seg += pairs(static_cast<double>(c));
    for (const auto& [k, c] : part_count) same_part += pairs(static_cast<double>(c));
    const double total = pairs(static_cast<double>(nf));
    const double rand_error = (same_seg + same_part - 2 * same_both) / total;
    std::ostringstream s;
    s << "- " << seq << ": " << ms.count(dynamic::NodeType::elastic) << " elastic nodes, " << ms.edges.size()
      << " segments (" << ms.components << " regions) vs " << part_count.size()
      << " weight parts; faces in their segment's majority part " << 100.0 * correct / nf << " %, Rand index error "
      << rand_error << "; matched joints mean error " << (matched ? 100 * sum_err / matched : NAN) << " % of diag\n";
    seg_lines.push_back(s.str());
    out[seq] = {{"frames", paths.size()}, {"joints", jm}, {"segments", ms.edges.size()},
                {"regions", ms.components},  {"parts", part_count.size()},
                {"majority_accuracy", static_cast<double>(correct) / nf}, {"rand_error", rand_error}};
  }
  std::printf("\n");
  for (const auto& l : seg_lines) std::printf("%s", l.c_str());
  std::printf("\n");
  return out;
}

// ---------------------------------------------------------------- item 4
json run_speed(const Options& o) {
  const std::string dir = o.data + "/anim/horse-gallop";
  std::printf("## Item 4: speed (horse gallop resampled to 48 frames)\n\n");
  if (!fs::exists(dir)) {
    std::printf("skipped: %s is absent\n\n", dir.c_str());
    return nullptr;
  }
  const std::vector<std::string> src = dynamic::list_frames(dir);
  std::vector<Mesh> meshes;
  for (const auto& p : src) meshes.push_back(load_mesh(p));
  const std::string scratch = (fs::temp_directory_path() / ("reeb_bench_dynamic_" + std::to_string(::getpid()))).string();
  fs::create_directories(scratch);
  const int per = 4;
  int idx = 0;
  for (std::size_t i = 0; i < meshes.size(); ++i) {
    const Mesh& a = meshes[i];
    const Mesh& b = meshes[(i + 1) % meshes.size()];
    for (int k = 0; k < per; ++k) {
      const double t = static_cast<double>(k) / per;
      Mesh m = a;
      for (auto v : m.vertices()) m.set_point(v, a.point(v) * (1 - t) + b.point(v) * t);
      char name[64];
      std::snprintf(name, sizeof name, "/frame_%03d.off", idx++);
      save_mesh(m, scratch + name);
    }
  }
  std::vector<double> load_s, analysis_s, load_cpu, analysis_cpu;
  dynamic::AnimationParams aparams;
  aparams.positions_only = !o.full_load;
  aparams.threads = o.load_threads;
  dynamic::MotionSegmentation last;
  dynamic::MotionTimes stage_sum;
  std::size_t tris = 0, frames = 0;
  for (int r = 0; r < o.repeats; ++r) {
    auto t0 = Clock::now();
    double c0 = cpu_now();
    dynamic::Animation anim = dynamic::load_animation_folder(scratch, aparams);
    load_s.push_back(since(t0));
    load_cpu.push_back(cpu_now() - c0);
    t0 = Clock::now();
    c0 = cpu_now();
    last = dynamic::analyze_motion(anim, o.motion);
    analysis_s.push_back(since(t0));
    analysis_cpu.push_back(cpu_now() - c0);
    stage_sum.deviation += last.times.deviation;
    stage_sum.morse += last.times.morse;
    stage_sum.reeb += last.times.reeb;
    stage_sum.elastic += last.times.elastic;
    stage_sum.segments += last.times.segments;
    tris = anim.original_faces;
    frames = anim.n_frames();
  }
  fs::remove_all(scratch);
  auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
  };
  const double n = o.repeats;
  std::vector<double> total_s, total_cpu;
  for (std::size_t i = 0; i < load_s.size(); ++i) {
    total_s.push_back(load_s[i] + analysis_s[i]);
    total_cpu.push_back(load_cpu[i] + analysis_cpu[i]);
  }
  std::printf("%zu triangles, %zu frames, %d repeats, %s loading on %u thread(s) (medians, wall / CPU): loading %.3f / %.3f s, "
              "analysis %.3f / %.3f s, total %.3f / %.3f s "
              "(stage means, wall: L_d %.4f, Morse %.4f, Reeb graph %.4f, elastic %.4f, segments %.4f); %d elastic nodes, "
              "%zu segments\n\n",
              tris, frames, o.repeats, o.full_load ? "full" : "positions-only", o.load_threads, median(load_s),
              median(load_cpu), median(analysis_s), median(analysis_cpu), median(total_s), median(total_cpu),
              stage_sum.deviation / n,
              stage_sum.morse / n, stage_sum.reeb / n, stage_sum.elastic / n, stage_sum.segments / n,
              last.count(dynamic::NodeType::elastic), last.edges.size());
  return {{"triangles", tris},
          {"frames", frames},
          {"load_seconds_median", median(load_s)},
          {"analysis_seconds_median", median(analysis_s)},
          {"load_cpu_seconds_median", median(load_cpu)},
          {"analysis_cpu_seconds_median", median(analysis_cpu)},
          {"total_seconds_median", median(total_s)},
          {"total_cpu_seconds_median", median(total_cpu)},
          {"positions_only", !o.full_load},
          {"load_threads", o.load_threads},
          {"stages_mean", {{"deviation", stage_sum.deviation / n}, {"morse", stage_sum.morse / n},
                           {"reeb", stage_sum.reeb / n}, {"elastic", stage_sum.elastic / n},
                           {"segments", stage_sum.segments / n}}}};
}

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  for (std::string x; std::getline(ss, x, ',');)
    if (!x.empty()) out.push_back(x);
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "%s needs a value\n", a.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--poses") o.poses = std::stoi(next());
    else if (a == "--first-pose") o.first_pose = std::stoi(next());
    else if (a == "--frames") o.frames = std::stoi(next());
    else if (a == "--resolution") o.resolution = std::stoi(next());
    else if (a == "--repeats") o.repeats = std::max(1, std::stoi(next()));
    else if (a == "--kinds") o.kinds = split(next());
    else if (a == "--data") o.data = next();
    else if (a == "--json") o.json_out = next();
    else if (a == "--min-relative") o.motion.min_relative = std::stod(next());
    else if (a == "--merge-ratio") o.motion.merge_ratio = std::stod(next());
    else if (a == "--merge-span") o.motion.merge_span = std::stod(next());
    else if (a == "--merge-above-threshold") o.motion.merge_above_threshold = true;
    else if (a == "--no-merge-above-threshold") o.motion.merge_above_threshold = false;
    else if (a == "--arc-relative") o.motion.arc_relative = std::stod(next());
    else if (a == "--floor-relative") o.motion.floor_relative = std::stod(next());
    else if (a == "--threshold-radius-power") o.motion.threshold_radius_power = std::stod(next());
    else if (a == "--delta") o.motion.delta = std::stod(next());
    else if (a == "--cutoff") o.motion.cutoff = std::stod(next());
    else if (a == "--epsilon") o.motion.epsilon = std::stod(next());
    else if (a == "--band") o.motion.band = std::stod(next());
    else if (a == "--end-drop") o.motion.end_drop = std::stod(next());
    else if (a == "--barycenter") o.motion.weighted_position = false;
    else if (a == "--no-fit") o.motion.joint_fit = false;
    else if (a == "--rigid-fraction") o.motion.fit_rigid_fraction = std::stod(next());
    else if (a == "--end-trim") o.motion.end_trim_fraction = std::stod(next());
    else if (a == "--end-prefer-limb") o.motion.end_merge_prefer_limb = true;
    else if (a == "--end-blend-fit") o.motion.end_blend_fit = true;
    else if (a == "--end-axis-step") o.motion.end_axis_step = std::stod(next());
    else if (a == "--no-end-prefer-limb") o.motion.end_merge_prefer_limb = false;
    else if (a == "--end-reach") o.motion.end_reach = std::stod(next());
    else if (a == "--end-centroid-prior") o.motion.end_barycenter_prior = false;
    else if (a == "--refit") o.motion.refit_iterations = std::stoi(next());
    else if (a == "--refit-any") o.motion.refit_keep_better = false;
    else if (a == "--closed-saddle-sides") o.motion.open_saddle_sides = false;
    else if (a == "--merge-cut-midway") o.motion.merge_cut_at_point = false;
    else if (a == "--saddle-side-fit") o.motion.saddle_side_fit = std::stoi(next());
    else if (a == "--saddle-side-reach") o.motion.saddle_side_reach = std::stod(next());
    else if (a == "--saddle-side-rigid") o.motion.saddle_side_rigid_fraction = std::stod(next());
    else if (a == "--saddle-side-split") o.motion.saddle_side_split = true;
    else if (a == "--no-saddle-side-split") o.motion.saddle_side_split = false;
    else if (a == "--merge-prefer-fit") o.motion.merge_prefer_fit = std::stod(next());
    else if (a == "--end-drop-deepest") o.motion.end_drop_deepest = true;
    else if (a == "--end-drop-at-delta") o.motion.end_drop_deepest = false;
    else if (a == "--end-limb-level") o.motion.end_limb_level = true;
    else if (a == "--no-end-limb-level") o.motion.end_limb_level = false;
    else if (a == "--end-saddle-side-fit") o.motion.end_saddle_side_fit = true;
    else if (a == "--no-end-saddle-side-fit") o.motion.end_saddle_side_fit = false;
    else if (a == "--unfiltered-support") o.motion.unfiltered_support = true;
    else if (a == "--no-unfiltered-support") o.motion.unfiltered_support = false;
    else if (a == "--skip-generated") o.generated = false;
    else if (a == "--skip-cylinder") o.cylinder = false;
    else if (a == "--skip-speed") o.speed = false;
    else if (a == "--full-load") o.full_load = true;
    else if (a == "--load-threads") o.load_threads = static_cast<unsigned>(std::max(0, std::stoi(next())));
    else if (a == "--verbose") o.verbose = true;
    else if (a == "--bend") {
      const std::string v = next();
      const auto c = v.find(':');
      double x = 0, y = 0, z = 0;
      if (c == std::string::npos || std::sscanf(v.c_str() + c + 1, "%lf,%lf,%lf", &x, &y, &z) != 3) {
        std::fprintf(stderr, "--bend needs NAME:X,Y,Z\n");
        return 2;
      }
      o.bend[v.substr(0, c)] = Vec3(x, y, z);
    }
    else {
      std::fprintf(stderr, "unknown option %s (see the header of bench_dynamic_eval.cpp)\n", a.c_str());
      return 2;
    }
  }
  try {
    json out;
    if (o.generated) out["generated"] = run_generated(o);
    if (o.cylinder) out["cylinder"] = run_cylinder(o);
    if (o.speed) out["speed"] = run_speed(o);
    if (!o.json_out.empty()) {
      std::ofstream f(o.json_out);
      f << out.dump(2) << "\n";
    }
  } catch (const reeb::Error& e) {
    std::fprintf(stderr, "bench_dynamic_eval: %s\n", e.what());
    return 1;
  }
  return 0;
}
#else
#include <cstdio>
int main() {
  std::puts("bench_dynamic_eval: needs the shapes and dynamic modules");
  return 0;
}
#endif
