// reebtool evalseg: compares a segmentation with reference (human)
// segmentations using the Princeton Segmentation Benchmark metrics.

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "command.h"
#include "common.h"
#include "reeb/mesh/errors.h"
#include "reeb/mesh/io.h"
#include "reeb/segmentation/evaluate.h"

namespace {

struct EvalOptions {
  std::string mesh;
  std::string seg;
  std::vector<std::string> truth;
  bool json = false;
};

/// Expands folders into their .seg files (sorted); keeps files as given.
std::vector<std::string> expand_truth(const std::vector<std::string>& args) {
  namespace fs = std::filesystem;
  std::vector<std::string> files;
  for (const auto& a : args) {
    std::error_code ec;
    if (fs::is_directory(a, ec)) {
      std::vector<std::string> found;
      for (const auto& e : fs::directory_iterator(a, ec))
        if (e.is_regular_file() && e.path().extension() == ".seg") found.push_back(e.path().string());
      if (found.empty()) throw reeb::InvalidInputError(a + ": folder holds no .seg file");
      std::sort(found.begin(), found.end());
      files.insert(files.end(), found.begin(), found.end());
    } else {
      files.push_back(a);
    }
  }
  return files;
}

reebtool::json metrics_json(const reeb::segmentation::SegmentationMetrics& m) {
  reebtool::json j;
  j["cut_discrepancy"] = m.cut_discrepancy_defined ? reebtool::json(m.cut_discrepancy) : reebtool::json(nullptr);
  j["hamming"] = m.hamming;
  j["hamming_rm"] = m.hamming_rm;
  j["hamming_rf"] = m.hamming_rf;
  j["rand_index"] = m.rand_index;
  j["gce"] = m.gce;
  j["lce"] = m.lce;
  j["gce_area"] = m.gce_area;
  j["lce_area"] = m.lce_area;
  return j;
}

}  // namespace

REEBTOOL_COMMAND("evalseg", "Compare a segmentation with human ones (Princeton benchmark metrics)",
                 [](CLI::App& sub) -> reebtool::Runner {
                   auto opts = std::make_shared<EvalOptions>();
                   sub.add_option("mesh", opts->mesh, "Input mesh (faces in the order of the .seg files)")
                       ->required();
                   sub.add_option("--seg", opts->seg, "Segmentation to evaluate (.seg: one id per face)")
                       ->required();
                   sub.add_option("--truth", opts->truth, "Reference .seg files or folders of them")
                       ->required()
                       ->expected(1, -1);
                   sub.add_flag("--json", opts->json, "Print JSON on stdout");
                   return [opts] {
                     reeb::LoadReport report;
                     reeb::Mesh mesh = reeb::load_mesh(opts->mesh, &report);
                     if (report.dropped_faces > 0 || report.triangulated_polygons > 0)
                       throw reeb::InvalidInputError(
                           opts->mesh + ": the loader dropped or triangulated faces, so face indices no longer "
                                        "match the .seg files");
                     const std::size_t nf = mesh.n_faces();
                     const auto computed = reeb::segmentation::read_seg(opts->seg, nf);
                     const auto files = expand_truth(opts->truth);
                     std::vector<std::vector<int>> refs;
                     for (const auto& f : files) refs.push_back(reeb::segmentation::read_seg(f, nf));
                     const auto ev = reeb::segmentation::evaluate_segmentation(mesh, computed, refs);

                     if (opts->json) {
                       reebtool::json j = metrics_json(ev.mean);
                       j["mesh"] = opts->mesh;
                       j["seg"] = opts->seg;
                       j["faces"] = nf;
                       j["segments"] = reeb::segmentation::count_segments(computed);
                       j["references"] = ev.references;
                       j["cut_discrepancy_references"] = ev.cut_discrepancy_count;
                       reebtool::json per = reebtool::json::array();
                       for (std::size_t i = 0; i < files.size(); ++i) {
                         reebtool::json r = metrics_json(ev.per_reference[i]);
                         r["file"] = files[i];
                         r["segments"] = reeb::segmentation::count_segments(refs[i]);
                         per.push_back(r);
                       }
                       j["per_reference"] = per;
                       reebtool::write_json(j, "-");
                       return 0;
                     }
                     const auto& m = ev.mean;
                     std::printf("%s: %zu faces, %d segments, %d reference segmentation(s)\n",
                                 opts->seg.c_str(), nf, reeb::segmentation::count_segments(computed),
                                 ev.references);
                     if (m.cut_discrepancy_defined)
                       std::printf("cut discrepancy   %.4f  (over %d references with cuts)\n",
                                   m.cut_discrepancy, ev.cut_discrepancy_count);
                     else
                       std::printf("cut discrepancy   undefined (no cut on one side)\n");
                     std::printf("hamming distance  %.4f  (Rm %.4f, Rf %.4f)\n", m.hamming, m.hamming_rm,
                                 m.hamming_rf);
                     std::printf("rand index error  %.4f\n", m.rand_index);
                     std::printf("consistency error GCE %.4f, LCE %.4f\n", m.gce, m.lce);
                     return 0;
                   };
                 });
