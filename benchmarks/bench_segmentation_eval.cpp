// Segmentation on the Princeton Segmentation Benchmark meshes in
// ../shared/data/psb: the benchmark's metrics per category and overall for
// (a) the default level and (b) the level whose segment count is nearest to
// the most common human count, plus the human-vs-human reference and the time
// per mesh. With --seg-dir DIR, segmentations DIR/<id>.seg computed elsewhere
// (e.g. benchmarks/peers/cgal_peer sdf) are evaluated with the same code.
//
//   bench_segmentation_eval [--psb DIR] [--out DIR] [--seg-dir DIR] [--only ID] [--detail] [--no-constrictions]
//                           [--g0 G] [--delta D] [--omega0 W] [--min-depth M] [--max-g G] [--max-cross C] [--thesis]
//                           [--half odd|even] [--overlap]
//
// The last table splits 1-RI into odd PSB ids (the first model of each
// category: use these for any tuning) and even ids (held out).
//
// --detail prints, per mesh, why boundaries are where they are: the number of
// topological and concavity boundaries, the ĝ of the topological ones, the
// lowest raw and filtered contour measure g / ĝ over all Reeb arcs of f_δκ
// (a constriction needs a negative minimum of ĝ), the fraction of concave
// vertices (κ_I < 0) and the merges. --no-constrictions: topological
// boundaries only (SegmentParams::constrictions = false).
//
// --overlap prints, per mesh, each segment of the default level (largest
// first, share of the faces) and the human segments it covers (shares of all
// faces >= 0.005), against the first human segmentation with the most common count.
//
// --out DIR writes DIR/<id>_default.seg and DIR/<id>_nearest.seg.
// --levels also prints, per mesh, the 1-RI of every level ("| levels | id | k:segments:1-RI ... |"),
// the data behind the choice of default_level().

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "reeb/mesh/attributes.h"
#include "reeb/mesh/io.h"
#include "reeb/reebgraph/reeb_graph.h"
#include "reeb/segmentation/evaluate.h"
#include "reeb/segmentation/segment.h"

namespace fs = std::filesystem;
using namespace reeb;
using namespace reeb::segmentation;

namespace {

const char* category_name(int id) {
  static const char* names[] = {"human", "cup",   "glasses", "airplane",  "ant",  "chair",   "octopus",
                                "table", "teddy", "hand",    "plier",     "fish", "bird",    "spring",
                                "armadillo", "bust", "mech", "bearing", "vase", "fourleg"};
  const int c = (id - 1) / 20;
  return c >= 0 && c < 20 ? names[c] : "other";
}

struct Sums {
  double cd = 0, hd = 0, rm = 0, rf = 0, ri = 0, gce = 0, lce = 0;
  int n = 0, cd_n = 0;
  void add(const SegmentationMetrics& m) {
    if (m.cut_discrepancy_defined) {
      cd += m.cut_discrepancy;
      ++cd_n;
    }
    hd += m.hamming;
    rm += m.hamming_rm;
    rf += m.hamming_rf;
    ri += m.rand_index;
    gce += m.gce;
    lce += m.lce;
    ++n;
  }
  void print(const std::string& name) const {
    if (n == 0) return;
    std::printf("| %-10s | %2d | %s | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f |\n", name.c_str(), n,
                cd_n ? (std::to_string(cd / cd_n).substr(0, 5)).c_str() : "  -  ", hd / n, rm / n, rf / n, ri / n,
                gce / n, lce / n);
  }
};

void print_table(const std::string& title, const std::map<std::string, Sums>& by_cat, const Sums& all) {
  std::printf("\n### %s\n\n| category | n | CD | Hamming | Rm | Rf | 1-RI | GCE | LCE |\n"
              "|---|---|---|---|---|---|---|---|---|\n",
              title.c_str());
  for (const auto& [c, s] : by_cat) s.print(c);
  all.print("**all**");
}

/// One line on the boundaries of `r` (see --detail in the file comment).
void print_detail(Mesh& mesh, const SegmentationResult& r) {
  std::vector<double> gt;
  for (const auto& b : r.boundaries)
    if (b.topological) gt.push_back(b.g);
  std::sort(gt.begin(), gt.end());
  std::vector<double> kappa(mesh.n_vertices()), f(mesh.n_vertices());
  {
    auto ci = require(mesh, attr::curvature_index);
    auto mf = require(mesh, attr::morse_f);
    for (auto v : mesh.vertices()) {
      kappa[v.idx()] = ci[v];
      f[v.idx()] = mf[v];
    }
  }
  const double concave =
      static_cast<double>(std::count_if(kappa.begin(), kappa.end(), [](double k) { return k < 0; })) / kappa.size();
  reebgraph::ReebParams rp;
  rp.fields = {&kappa};
  const reebgraph::ReebGraph rg = reebgraph::compute_reeb_graph(mesh, f, rp);
  const skeleton::ControlSkeleton sk = skeleton::compute_skeleton(mesh, rg, SegmentParams{}.skeleton);
  double g_min = 1e300, gh_min = 1e300;
  int neg_interior = 0, neg_end = 0;  // arcs whose lowest ĝ is negative, inside the arc / at one of its ends
  for (const auto& s : sk.signals) {
    for (double x : s.g.values) g_min = std::min(g_min, x);
    for (double x : s.g_hat.values) gh_min = std::min(gh_min, x);
    if (s.g_hat.values.empty()) continue;
    const auto it = std::min_element(s.g_hat.values.begin(), s.g_hat.values.end());
    if (*it >= 0) continue;
    const auto k = static_cast<std::size_t>(it - s.g_hat.values.begin());
    (k == 0 || k + 1 == s.g_hat.values.size() ? neg_end : neg_interior)++;
  }
  std::printf("|   | detail | topological %zu (ĝ %s..%s) | constrictions %d | min g %.3f, min ĝ %.3f | concave vertices %.0f%% "
              "| negative ĝ minimum: %d arcs inside, %d at an end | merged: concavity %d, length %d | fine pieces %d, nodes %zu |\n",
              gt.size(), gt.empty() ? "-" : std::to_string(gt.front()).substr(0, 6).c_str(),
              gt.empty() ? "-" : std::to_string(gt.back()).substr(0, 6).c_str(), r.constrictions, g_min, gh_min,
              100 * concave, neg_interior, neg_end, r.merged_by_concavity, r.merged_by_length, r.fine_nodes, r.nodes.size());
  std::printf("|   | boundaries (T topological / C constriction, ĝ, x dropped) |");
  for (const auto& b : r.boundaries) std::printf(" %c%.2f/%.2f%s", b.topological ? 'T' : 'C', b.g, b.cross, b.kept ? "" : "x");
  std::printf(" |\n");
}

/// --overlap: each of our segments (largest first) with its share of the faces
/// and the human segments it covers, against the first human segmentation
/// whose segment count is the most common one (face counts).
void print_overlap(const std::vector<int>& ours, const std::vector<int>& human) {
  const double n = static_cast<double>(ours.size());
  std::map<int, std::map<int, int>> tab;
  std::map<int, int> osz, hsz;
  for (std::size_t f = 0; f < ours.size(); ++f) {
    ++tab[ours[f]][human[f]];
    ++osz[ours[f]];
    ++hsz[human[f]];
  }
  std::vector<std::pair<int, int>> hs(hsz.begin(), hsz.end()), os(osz.begin(), osz.end());
  auto larger = [](const std::pair<int, int>& a, const std::pair<int, int>& b) { return a.second > b.second; };
  std::sort(hs.begin(), hs.end(), larger);
  std::sort(os.begin(), os.end(), larger);
  std::printf("|   | overlap | human segments:");
  for (const auto& [h, c] : hs) std::printf(" h%d %.3f", h, c / n);
  std::printf(" |\n");
  for (const auto& [o, c] : os) {
    std::printf("|   | overlap | ours %d %.3f covers:", o, c / n);
    std::vector<std::pair<int, int>> row(tab[o].begin(), tab[o].end());
    std::sort(row.begin(), row.end(), larger);
    for (const auto& [h, k] : row)
      if (k / n >= 0.005) std::printf(" h%d %.3f", h, k / n);
    std::printf(" |\n");
  }
}

}  // namespace

int main(int argc, char** argv) {
  std::string psb = "../shared/data/psb", out_dir, seg_dir;
  int only = -1;
  int half_only = -1;  // --half odd|even: only the odd (tuning) or even (held-out) PSB ids
  bool detail = false, all_levels = false, overlap = false;
  SegmentParams params;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    if (a == "--psb" && i + 1 < argc) psb = argv[++i];
    else if (a == "--out" && i + 1 < argc) out_dir = argv[++i];
    else if (a == "--seg-dir" && i + 1 < argc) seg_dir = argv[++i];
    else if (a == "--only" && i + 1 < argc) only = std::stoi(argv[++i]);
    else if (a == "--detail") detail = true;
    else if (a == "--levels") all_levels = true;
    else if (a == "--overlap") overlap = true;
    else if (a == "--no-constrictions") params.constrictions = false;
    else if (a == "--g0" && i + 1 < argc) params.g0 = std::stod(argv[++i]);
    else if (a == "--delta" && i + 1 < argc) params.delta = std::stod(argv[++i]);
    else if (a == "--omega0" && i + 1 < argc) params.metric.omega0 = std::stod(argv[++i]);
    else if (a == "--half" && i + 1 < argc) half_only = std::string(argv[++i]) == "even" ? 0 : 1;  // id % 2
    else if (a == "--min-depth" && i + 1 < argc) params.skeleton.min_depth = std::stod(argv[++i]);
    else if (a == "--max-g" && i + 1 < argc) params.max_boundary_g = std::stod(argv[++i]);
    else if (a == "--max-cross" && i + 1 < argc) params.max_boundary_cross = std::stod(argv[++i]);
    else if (a == "--thesis")
      params.max_boundary_g = params.max_boundary_cross = std::numeric_limits<double>::infinity();
    else {
      std::fprintf(stderr, "usage: bench_segmentation_eval [--psb DIR] [--out DIR] [--seg-dir DIR] [--only ID] "
                           "[--detail] [--levels] [--no-constrictions]\n");
      return 2;
    }
  }
  std::vector<int> ids;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(psb + "/off", ec))
    if (e.path().extension() == ".off") ids.push_back(std::stoi(e.path().stem().string()));
  if (ids.empty()) {
    std::fprintf(stderr, "bench_segmentation_eval: no meshes in %s/off\n", psb.c_str());
    return 1;
  }
  std::sort(ids.begin(), ids.end());
  if (!out_dir.empty()) fs::create_directories(out_dir);

  std::map<std::string, Sums> cat_default, cat_nearest, cat_human, cat_external, cat_coarsest, cat_finest;
  Sums all_default, all_nearest, all_human, all_external, all_coarsest, all_finest;
  // Held-out split: odd PSB ids (first model of each category) for tuning, even ids held out.
  Sums split_default[2], split_nearest[2], split_coarsest[2], split_finest[2];
  double total_time = 0;
  std::printf("| id | category | faces | features | levels (segments) | human mode | default | nearest | 1-RI default | 1-RI nearest | seconds |\n"
              "|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (int id : ids) {
    if (only >= 0 && id != only) continue;
    if (half_only >= 0 && id % 2 != half_only) continue;
    const std::string cat = category_name(id);
    Mesh mesh;
    try {
      mesh = load_mesh(psb + "/off/" + std::to_string(id) + ".off");
    } catch (const std::exception& e) {
      std::fprintf(stderr, "%d: %s\n", id, e.what());
      continue;
    }
    std::vector<std::vector<int>> humans;
    std::vector<std::string> files;
    for (const auto& e : fs::directory_iterator(psb + "/seg/" + std::to_string(id), ec))
      if (e.path().extension() == ".seg") files.push_back(e.path().string());
    std::sort(files.begin(), files.end());
    for (const auto& f : files) humans.push_back(read_seg(f, mesh.n_faces()));
    if (humans.empty()) continue;
    const SegmentationEvaluator ev(mesh);

    // Human vs human: each human against the others.
    if (humans.size() > 1) {
      Sums h;
      for (std::size_t i = 0; i < humans.size(); ++i) {
        std::vector<std::vector<int>> others;
        for (std::size_t j = 0; j < humans.size(); ++j)
          if (j != i) others.push_back(humans[j]);
        h.add(evaluate_segmentation(ev, humans[i], others).mean);
      }
      // Average of the per-human means counts as one model.
      SegmentationMetrics avg;
      avg.cut_discrepancy_defined = h.cd_n > 0;
      avg.cut_discrepancy = h.cd_n ? h.cd / h.cd_n : 0;
      avg.hamming = h.hd / h.n;
      avg.hamming_rm = h.rm / h.n;
      avg.hamming_rf = h.rf / h.n;
      avg.rand_index = h.ri / h.n;
      avg.gce = h.gce / h.n;
      avg.lce = h.lce / h.n;
      cat_human[cat].add(avg);
      all_human.add(avg);
    }

    if (!seg_dir.empty()) {
      const std::string p = seg_dir + "/" + std::to_string(id) + ".seg";
      if (fs::exists(p)) {
        const auto m = evaluate_segmentation(ev, read_seg(p, mesh.n_faces()), humans).mean;
        cat_external[cat].add(m);
        all_external.add(m);
      }
      continue;
    }

    // Most common human segment count (ties: the smaller).
    std::map<int, int> freq;
    for (const auto& h : humans) ++freq[count_segments(h)];
    int mode = 0, best = -1;
    for (const auto& [c, k] : freq)
      if (k > best) {
        best = k;
        mode = c;
      }

    const auto t0 = std::chrono::steady_clock::now();
    SegmentationResult r;
    try {
      r = segment_mesh(mesh, params);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "%d: segmentation failed: %s\n", id, e.what());
      continue;
    }
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    total_time += secs;
    const int def = default_level(r);
    int nearest = 0;
    for (int k = 0; k < static_cast<int>(r.levels.size()); ++k)
      if (std::abs(r.levels[k].segments - mode) < std::abs(r.levels[nearest].segments - mode)) nearest = k;
    const auto md = evaluate_segmentation(ev, r.levels[def].face_labels, humans).mean;
    const auto mn = evaluate_segmentation(ev, r.levels[nearest].face_labels, humans).mean;
    cat_default[cat].add(md);
    all_default.add(md);
    cat_nearest[cat].add(mn);
    all_nearest.add(mn);
    const int last = static_cast<int>(r.levels.size()) - 1;
    const auto mc = def == 0 ? md : nearest == 0 ? mn : evaluate_segmentation(ev, r.levels[0].face_labels, humans).mean;
    const auto mf = def == last ? md : nearest == last ? mn : evaluate_segmentation(ev, r.levels[last].face_labels, humans).mean;
    cat_coarsest[cat].add(mc);
    all_coarsest.add(mc);
    cat_finest[cat].add(mf);
    all_finest.add(mf);
    const int half = id % 2 == 0 ? 1 : 0;
    split_default[half].add(md);
    split_nearest[half].add(mn);
    split_coarsest[half].add(mc);
    split_finest[half].add(mf);
    std::string counts;
    for (const auto& L : r.levels) counts += (counts.empty() ? "" : " ") + std::to_string(L.segments);
    std::printf("| %d | %s | %zu | %d | %s | %d | %d | %d | %.3f | %.3f | %.2f |\n", id, cat.c_str(),
                mesh.n_faces(), r.features, counts.c_str(), mode, r.levels[def].segments,
                r.levels[nearest].segments, md.rand_index, mn.rand_index, secs);
    if (detail) print_detail(mesh, r);
    if (overlap)
      for (const auto& h : humans)
        if (count_segments(h) == mode) {
          print_overlap(r.levels[def].face_labels, h);
          break;
        }
    if (all_levels) {
      std::printf("| levels | %d |", id);
      for (int k = 0; k <= last; ++k) {
        const double ri = k == 0 ? mc.rand_index : k == last ? mf.rand_index
                                                 : evaluate_segmentation(ev, r.levels[k].face_labels, humans).mean.rand_index;
        std::printf(" %d:%d:%.3f", k, r.levels[k].segments, ri);
      }
      std::printf(" |\n");
    }
    std::fflush(stdout);
    if (!out_dir.empty()) {
      write_seg(out_dir + "/" + std::to_string(id) + "_default.seg", r.levels[def].face_labels);
      write_seg(out_dir + "/" + std::to_string(id) + "_nearest.seg", r.levels[nearest].face_labels);
    }
  }
  if (!seg_dir.empty()) {
    print_table("segmentations of " + seg_dir, cat_external, all_external);
  } else {
    print_table("(a) default level", cat_default, all_default);
    print_table("(b) level nearest to the most common human count", cat_nearest, all_nearest);
    print_table("(c) coarsest level", cat_coarsest, all_coarsest);
    print_table("(d) finest level", cat_finest, all_finest);
    std::printf("\nsegmentation time: %.2f s total over %d meshes\n", total_time, all_default.n);
    std::printf("\n### 1-RI on odd ids (tuning) / even ids (held out) / all\n\n| level | odd | even | all |\n|---|---|---|---|\n");
    auto row = [&](const char* name, const Sums* s, const Sums& all) {
      auto ri = [](const Sums& x) { return x.n ? x.ri / x.n : 0.0; };
      std::printf("| %s | %.3f (%d) | %.3f (%d) | %.3f (%d) |\n", name, ri(s[0]), s[0].n, ri(s[1]), s[1].n, ri(all), all.n);
    };
    row("default", split_default, all_default);
    row("nearest", split_nearest, all_nearest);
    row("coarsest", split_coarsest, all_coarsest);
    row("finest", split_finest, all_finest);
  }
  print_table("human vs human (each human against the other humans of the model)", cat_human, all_human);
  return 0;
}
