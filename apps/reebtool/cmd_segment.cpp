// reebtool segment: hierarchical semantic segmentation (thesis §8.2).

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <limits>
#include <optional>

#include "command.h"
#include "common.h"
#include "heap.h"
#include "reeb/mesh/cap.h"
#include "reeb/mesh/errors.h"
#include "reeb/mesh/io.h"
#include "reeb/render/render.h"
#include "reeb/segmentation/evaluate.h"
#include "reeb/segmentation/segment.h"

namespace {

struct SegmentOptions {
  std::string mesh;
  std::string json_out;
  std::string seg_out;
  std::string level = "default";
  std::string ply_out;
  std::string png_out;
  double omega0 = 0.05;
  double g0 = -0.2;
  double delta = 0.1;
  bool thesis_boundaries = false;
};

/// Level index from "coarsest", "finest", "default" or an integer K (0 = coarsest).
int pick_level(const std::string& text, const reeb::segmentation::SegmentationResult& r) {
  const int n = static_cast<int>(r.levels.size());
  if (text == "coarsest") return 0;
  if (text == "finest") return n - 1;
  if (text == "default") return reeb::segmentation::default_level(r);
  try {
    std::size_t used = 0;
    int k = std::stoi(text, &used);
    if (used == text.size() && k >= 0 && k < n) return k;
  } catch (const std::exception&) {
  }
  throw reeb::InvalidInputError("--level " + text + ": expected coarsest, finest, default or a level in [0, " +
                                std::to_string(n - 1) + "]");
}

void write_ply(const reeb::Mesh& mesh, const std::vector<int>& labels, const std::string& path) {
  std::ofstream out(path);
  if (!out) throw reeb::InvalidInputError(path + ": cannot write PLY file");
  out << "ply\nformat ascii 1.0\nelement vertex " << mesh.n_vertices()
      << "\nproperty double x\nproperty double y\nproperty double z\nelement face " << mesh.n_faces()
      << "\nproperty list uchar int vertex_indices\nproperty uchar red\nproperty uchar green\nproperty uchar "
         "blue\nproperty int segment\nend_header\n";
  out.precision(17);
  for (auto v : mesh.vertices()) {
    const auto& p = mesh.point(v);
    out << p[0] << ' ' << p[1] << ' ' << p[2] << '\n';
  }
  for (auto f : mesh.faces()) {
    out << 3;
    for (auto v : mesh.fv_range(f)) out << ' ' << v.idx();
    const auto c = reeb::render::label_color(labels[f.idx()]);
    out << ' ' << int(c[0]) << ' ' << int(c[1]) << ' ' << int(c[2]) << ' ' << labels[f.idx()] << '\n';
  }
  if (!out) throw reeb::InvalidInputError(path + ": error while writing PLY file");
}

}  // namespace

REEBTOOL_COMMAND("segment", "Hierarchical semantic segmentation (thesis 8.2)", [](CLI::App& sub) -> reebtool::Runner {
  auto opts = std::make_shared<SegmentOptions>();
  sub.add_option("mesh", opts->mesh, "Input mesh (an open one is capped for the analysis)")->required();
  sub.add_option("-o,--output", opts->json_out, "Write the hierarchy as JSON ('-' = stdout)");
  sub.add_option("--seg", opts->seg_out, "Write the chosen level as a .seg file (one id per face)");
  sub.add_option("--level", opts->level, "Level for --seg/--ply/--png: coarsest, finest, default or K (0 = coarsest)");
  sub.add_option("--ply", opts->ply_out, "Write the mesh with per-face segment colours (PLY)");
  sub.add_option("--png", opts->png_out, "Render the chosen level to a PNG");
  sub.add_option("--omega0", opts->omega0, "Curvature weight of eq. 8.1 on concave edges (thesis 0.05)");
  sub.add_option("--g0", opts->g0, "Concavity threshold of the core merging rule (thesis -0.2)");
  sub.add_option("--delta", opts->delta, "Length threshold of the core merging rule, in f_I units (thesis 0.1)");
  sub.add_flag("--thesis-boundaries", opts->thesis_boundaries,
               "Keep every constriction (thesis), also those not concave across (dropped by default)");
  return [opts] {
    reebtool::prepare_heap(opts->mesh);
    reeb::LoadReport report;
    reeb::Mesh mesh = reeb::load_mesh(opts->mesh, &report);
    if (report.dropped_faces > 0)
      reebtool::note(opts->mesh + ": " + std::to_string(report.dropped_faces) +
                     " face(s) dropped while loading; labels refer to the loaded faces");
    // An open mesh is analysed capped (one fan per boundary loop, as `reeb` and
    // `skeleton` do); every per-face output is restricted to the faces of the
    // file, which keep their order (cap faces and vertices are appended).
    const reeb::Mesh* shown = &mesh;  // the mesh the outputs describe
    std::optional<reeb::Mesh> uncapped;
    int loops_capped = 0;
    const std::size_t loaded_vertices = mesh.n_vertices();
    if (std::any_of(mesh.halfedges_begin(), mesh.halfedges_end(), [&](auto h) { return mesh.is_boundary(h); })) {
      uncapped.emplace(mesh);
      loops_capped = reeb::cap_boundaries(mesh).loops_capped;
      shown = &*uncapped;
      reebtool::note(opts->mesh + ": open mesh, " + std::to_string(loops_capped) +
                     " boundary loops capped for the analysis");
    }
    auto on_file_faces = [&](const std::vector<int>& labels) {
      return loops_capped ? reeb::restrict_to_original_faces(mesh, labels) : labels;
    };
    reeb::segmentation::SegmentParams params;
    params.metric.omega0 = opts->omega0;
    params.g0 = opts->g0;
    params.delta = opts->delta;
    if (opts->thesis_boundaries)
      params.max_boundary_g = params.max_boundary_cross = std::numeric_limits<double>::infinity();
    params.progress = reebtool::make_progress();
    const auto r = reeb::segmentation::segment_mesh(mesh, params);
    reebtool::end_progress();
    const int level = pick_level(opts->level, r);
    const std::vector<int> chosen = on_file_faces(r.levels[level].face_labels);

    if (!opts->json_out.empty()) {
      reebtool::json j;
      j["mesh"] = opts->mesh;
      j["faces"] = shown->n_faces();
      j["capped_loops"] = loops_capped;
      // Vertex indices from here on are cap centres (boundary_list, open meshes only).
      j["cap_vertices_from"] = loaded_vertices;
      j["features"] = r.features;
      j["boundaries"] = r.boundaries.size();
      j["topological_boundaries"] =
          std::count_if(r.boundaries.begin(), r.boundaries.end(), [](const auto& b) { return b.topological; });
      j["pieces"] = r.fine_nodes;
      j["nodes"] = r.nodes.size();
      j["merged_by_concavity"] = r.merged_by_concavity;
      j["merged_by_length"] = r.merged_by_length;
      j["default_level"] = reeb::segmentation::default_level(r);
      reebtool::json levels = reebtool::json::array();
      for (const auto& L : r.levels) {
        reebtool::json l;
        l["segments"] = L.segments;
        l["face_labels"] = on_file_faces(L.face_labels);
        l["parents"] = L.parents;
        levels.push_back(l);
      }
      j["levels"] = levels;
      reebtool::json nodes = reebtool::json::array();
      for (const auto& n : r.nodes)
        nodes.push_back({{"kind", reeb::segmentation::to_string(n.kind)},
                         {"core", n.core},
                         {"neighbors", n.neighbors},
                         {"faces", n.faces},
                         {"f_min", n.f_min},
                         {"f_max", n.f_max}});
      j["graph"] = nodes;
      reebtool::json bounds = reebtool::json::array();
      for (const auto& b : r.boundaries)
        bounds.push_back({{"vertex", b.vertex},
                          {"topological", b.topological},
                          {"f_initial", b.f_initial},
                          {"g", b.g},
                          {"cross", b.cross},
                          {"kept", b.kept},
                          {"edges", b.edges.size()}});
      j["boundary_list"] = bounds;
      j["piece_labels"] = on_file_faces(r.fine_face_node);
      j["seconds"] = r.timings.total;
      reebtool::write_json(j, opts->json_out);
    }
    if (!opts->seg_out.empty()) reeb::segmentation::write_seg(opts->seg_out, chosen);
    if (!opts->ply_out.empty()) write_ply(*shown, chosen, opts->ply_out);
    if (!opts->png_out.empty()) {
      reeb::render::RenderParams rp;
      rp.face_colors = reeb::render::colors_from_labels(chosen);
      reeb::render::write_png(reeb::render::render(*shown, rp), opts->png_out);
    }
    std::string counts;
    for (const auto& L : r.levels) counts += (counts.empty() ? "" : " ") + std::to_string(L.segments);
    reebtool::note(opts->mesh + ": " + std::to_string(r.levels.size()) + " levels (segments " + counts +
                   "), level " + std::to_string(level) + " chosen, " + std::to_string(r.timings.total) + " s");
    if (opts->json_out.empty() && opts->seg_out.empty() && opts->ply_out.empty() && opts->png_out.empty())
      std::printf("%d levels; segments per level: %s\n", static_cast<int>(r.levels.size()), counts.c_str());
    return 0;
  };
});
