// Robustness of the segmentation (thesis §8.2.4, Fig. 8.8; issue 8 item 4) on
// generated characters with known parts (reeb::shapes, face_part labels).
//
// For each kind (default: humanoid and hand) the segmentation of the rest
// shape is the reference. Every condition below is segmented and compared
// with it:
//   pose S          independently generated random pose S (new mesh, new connectivity)
//   noise 0.5%      rest shape with +-0.5 % of the bbox diagonal per coordinate
//   pose+noise      pose 1 with the same noise
//   half res        rest shape at half the grid resolution (about 1/4 of the faces)
//   similarity      rest shape rotated 40 deg about (1,2,3) and scaled by 2.5 (same faces)
//   frame K         frame K of generate_animation (rest -> pose 1), same connectivity as rest
//
// Columns: segment counts per level (coarsest first), the Rand-index error
// (1 - RI) between the condition's default level and the rest's default level
// and between their finest levels, and 1 - RI of the default level against the
// generator's parts. Two segmentations of different meshes are compared
// "through face_part": each part takes the segment holding most of its area,
// and the Rand index is taken over face pairs with every face carrying its
// part's segment (pairs within one part always agree), the parts weighted by
// their face counts averaged over the two meshes. Same-connectivity
// conditions (similarity, frames) are also compared face by face (column
// "face RI"). Pose pairs: 1 - RI between every pair of the poses' default
// levels, through face_part.
//
//   bench_segmentation_robustness [--kinds humanoid,hand] [--poses N] [--noise F] [--frames N]

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "reeb/mesh/mesh.h"
#include "reeb/segmentation/evaluate.h"
#include "reeb/segmentation/segment.h"
#include "reeb/shapes/shapes.h"

using namespace reeb;
using namespace reeb::segmentation;

namespace {

/// Segment holding most of each part's area (-1 for parts without faces).
std::vector<int> part_majority(const Mesh& mesh, const std::vector<int>& face_part, const std::vector<int>& labels,
                               int parts) {
  std::vector<std::map<int, double>> area(parts);
  for (auto f : mesh.faces()) {
    std::vector<Vec3> p;
    for (auto v : mesh.fv_range(f)) p.push_back(mesh.point(v));
    const double a = 0.5 * ((p[1] - p[0]) % (p[2] - p[0])).norm();
    const int q = face_part[f.idx()];
    if (q >= 0 && q < parts) area[q][labels[f.idx()]] += a;
  }
  std::vector<int> out(parts, -1);
  for (int q = 0; q < parts; ++q) {
    double best = -1;
    for (const auto& [s, a] : area[q])
      if (a > best) {
        best = a;
        out[q] = s;
      }
  }
  return out;
}

std::vector<double> part_faces(const std::vector<int>& face_part, int parts) {
  std::vector<double> n(parts, 0);
  for (int q : face_part)
    if (q >= 0 && q < parts) n[q] += 1;
  return n;
}

/// 1 - RI between two segmentations of (possibly different) meshes of the same
/// rig, through the part labels (see the file comment).
double part_rand_error(const Mesh& ma, const std::vector<int>& pa, const std::vector<int>& la, const Mesh& mb,
                       const std::vector<int>& pb, const std::vector<int>& lb, int parts) {
  const auto a = part_majority(ma, pa, la, parts), b = part_majority(mb, pb, lb, parts);
  const auto na = part_faces(pa, parts), nb = part_faces(pb, parts);
  std::vector<double> w(parts);
  double total = 0;
  for (int q = 0; q < parts; ++q) {
    w[q] = (a[q] < 0 || b[q] < 0) ? 0 : 0.5 * (na[q] + nb[q]);
    total += w[q];
  }
  double disagree = 0;
  for (int p = 0; p < parts; ++p)
    for (int q = p + 1; q < parts; ++q)
      if ((a[p] == a[q]) != (b[p] == b[q])) disagree += w[p] * w[q];
  const double pairs = 0.5 * total * (total - 1);
  return pairs > 0 ? disagree / pairs : 0;
}

struct Run {
  std::string name;
  shapes::Shape shape;
  SegmentationResult seg;
  double seconds = 0;
};

Run run(const std::string& name, shapes::Shape shape) {
  Run r;
  r.name = name;
  r.shape = std::move(shape);
  const auto t0 = std::chrono::steady_clock::now();
  r.seg = segment_mesh(r.shape.mesh);
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

const std::vector<int>& def_labels(const Run& r) { return r.seg.levels[default_level(r.seg)].face_labels; }
const std::vector<int>& fine_labels(const Run& r) { return r.seg.levels.back().face_labels; }

std::string counts(const SegmentationResult& s) {
  std::string c;
  for (const auto& L : s.levels) c += (c.empty() ? "" : " ") + std::to_string(L.segments);
  return c;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> kinds{"humanoid", "hand"};
  int poses = 4, frames = 4;
  double noise = 0.005;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    if (a == "--kinds" && i + 1 < argc) {
      kinds.clear();
      std::stringstream ss(argv[++i]);
      for (std::string k; std::getline(ss, k, ',');) kinds.push_back(k);
    } else if (a == "--poses" && i + 1 < argc) {
      poses = std::stoi(argv[++i]);
    } else if (a == "--noise" && i + 1 < argc) {
      noise = std::stod(argv[++i]);
    } else if (a == "--frames" && i + 1 < argc) {
      frames = std::stoi(argv[++i]);
    } else {
      std::fprintf(stderr, "usage: bench_segmentation_robustness [--kinds humanoid,hand] [--poses N] [--noise F] [--frames N]\n");
      return 2;
    }
  }

  for (const auto& kname : kinds) {
    shapes::ShapeParams base;
    base.kind = shapes::parse_kind(kname);
    const int res = shapes::default_resolution(base.kind);
    std::vector<Run> runs;
    runs.reserve(static_cast<std::size_t>(poses + frames + 8));  // `rest` must stay valid while runs grows
    runs.push_back(run("rest", shapes::generate_shape(base)));
    const Run& rest = runs[0];
    const int parts = static_cast<int>(rest.shape.truth.part_names.size());
    std::vector<int> pose_runs;
    for (int s = 1; s <= poses; ++s) {
      shapes::ShapeParams p = base;
      p.random_pose = static_cast<std::uint64_t>(s);
      pose_runs.push_back(static_cast<int>(runs.size()));
      runs.push_back(run("pose " + std::to_string(s), shapes::generate_shape(p)));
    }
    char nname[64];
    std::snprintf(nname, sizeof nname, "noise %.1f%%", 100 * noise);
    {
      shapes::ShapeParams p = base;
      p.noise = noise;
      runs.push_back(run(nname, shapes::generate_shape(p)));
      p.random_pose = 1;
      runs.push_back(run("pose 1+" + std::string(nname), shapes::generate_shape(p)));
    }
    {
      shapes::ShapeParams p = base;
      p.resolution = std::max(res / 2, shapes::min_resolution(p));
      runs.push_back(run("half res (" + std::to_string(p.resolution) + ")", shapes::generate_shape(p)));
    }
    std::vector<int> same_conn;  // runs with the rest's connectivity
    {
      shapes::Shape s = shapes::generate_shape(base);
      const Vec3 axis = Vec3(1, 2, 3).normalized();
      const double ang = 40.0 * M_PI / 180.0, c = std::cos(ang), sn = std::sin(ang);
      for (auto v : s.mesh.vertices()) {
        const Vec3 p = s.mesh.point(v);
        const Vec3 rot = p * c + (axis % p) * sn + axis * ((axis | p) * (1 - c));  // Rodrigues
        s.mesh.set_point(v, rot * 2.5);
      }
      same_conn.push_back(static_cast<int>(runs.size()));
      runs.push_back(run("similarity", std::move(s)));
    }
    if (frames > 1) {
      shapes::ShapeParams p = base;
      p.random_pose = 1;
      std::vector<shapes::Shape> anim = shapes::generate_animation(p, frames);
      // Frame 0 is the rest pose of the same rig: compare frames with frame 0.
      for (int k = 1; k < frames; ++k) {
        same_conn.push_back(static_cast<int>(runs.size()));
        runs.push_back(run("frame " + std::to_string(k) + "/" + std::to_string(frames - 1), std::move(anim[k])));
      }
      if (anim[0].mesh.n_faces() != rest.shape.mesh.n_faces())
        std::fprintf(stderr, "note: animation frame 0 has %zu faces, rest %zu\n", anim[0].mesh.n_faces(),
                     rest.shape.mesh.n_faces());
    }

    std::printf("\n### %s (resolution %d, %d parts)\n\n", kname.c_str(), res, parts);
    std::printf("| condition | faces | features | levels (segments) | 1-RI default vs rest | 1-RI finest vs rest "
                "| face RI default | 1-RI vs parts | seconds |\n|---|---|---|---|---|---|---|---|---|\n");
    for (std::size_t i = 0; i < runs.size(); ++i) {
      const Run& r = runs[i];
      const auto& pa = rest.shape.truth.face_part;
      const auto& pb = r.shape.truth.face_part;
      const double rd = part_rand_error(rest.shape.mesh, pa, def_labels(rest), r.shape.mesh, pb, def_labels(r), parts);
      const double rfine =
          part_rand_error(rest.shape.mesh, pa, fine_labels(rest), r.shape.mesh, pb, fine_labels(r), parts);
      std::string face = "-";
      if (std::find(same_conn.begin(), same_conn.end(), static_cast<int>(i)) != same_conn.end() &&
          r.shape.mesh.n_faces() == rest.shape.mesh.n_faces()) {
        SegmentationEvaluator ev(r.shape.mesh);
        char b[32];
        std::snprintf(b, sizeof b, "%.3f", ev.compare(def_labels(r), def_labels(rest)).rand_index);
        face = b;
      }
      SegmentationEvaluator ev(r.shape.mesh);
      const double vs_parts = ev.compare(def_labels(r), pb).rand_index;
      std::printf("| %s | %zu | %d | %s | %.3f | %.3f | %s | %.3f | %.2f |\n", r.name.c_str(), r.shape.mesh.n_faces(),
                  r.seg.features, counts(r.seg).c_str(), rd, rfine, face.c_str(), vs_parts, r.seconds);
      std::fflush(stdout);
    }
    // Every pair of poses (rest included), default level, through face_part.
    std::vector<int> set{0};
    set.insert(set.end(), pose_runs.begin(), pose_runs.end());
    double sum = 0, worst = 0;
    int n = 0;
    for (std::size_t i = 0; i < set.size(); ++i)
      for (std::size_t j = i + 1; j < set.size(); ++j) {
        const Run& a = runs[set[i]];
        const Run& b = runs[set[j]];
        const double e = part_rand_error(a.shape.mesh, a.shape.truth.face_part, def_labels(a), b.shape.mesh,
                                         b.shape.truth.face_part, def_labels(b), parts);
        sum += e;
        worst = std::max(worst, e);
        ++n;
      }
    std::printf("\npose pairs (rest + %d poses, %d pairs, default level, through face_part): mean 1-RI %.3f, worst %.3f\n",
                poses, n, n ? sum / n : 0.0, worst);
  }
  return 0;
}
