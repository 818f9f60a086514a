// reebtool motion: motion segmentation and kinematic skeleton of an animation (thesis §8.3).
#include <algorithm>
#include <array>
#include <cmath>
#include <chrono>
#include <fstream>
#include <sstream>

#include "command.h"
#include "common.h"
#include "reeb/dynamic/animation.h"
#include "reeb/dynamic/motion.h"
#include "reeb/mesh/errors.h"
#if __has_include("reeb/render/render.h")
#include "reeb/render/render.h"
#define REEBTOOL_HAS_RENDER 1
#endif

namespace {

using reebtool::json;
namespace dy = reeb::dynamic;

struct Options {
  std::vector<std::string> frames;
  std::string folder;
  std::string json_out;
  std::string ply_out;
  std::string png_out;
  std::string deviation_png;
  dy::MotionParams motion;
  std::vector<double> view, up;
  int size = 800;
  bool times = false;
  bool barycenter = false;
  bool no_fit = false;
  bool refit_any = false;
  bool end_centroid_prior = false;
  bool closed_saddle_sides = false;
  bool merge_cut_midway = false;
  bool whole_face_charts = false;
};

json motion_json(const dy::Animation& anim, const dy::MotionSegmentation& m, const Options& o) {
  json j;
  j["frames"] = anim.names;
  j["vertices"] = anim.original_vertices;
  j["faces"] = anim.original_faces;
  j["capped_loops"] = anim.cap.loops_capped;
  j["parameters"] = {{"cutoff", o.motion.cutoff}, {"delta", o.motion.delta}, {"min_relative", o.motion.min_relative},
                     {"arc_relative", o.motion.arc_relative}, {"floor_relative", o.motion.floor_relative},
                     {"threshold_radius_power", o.motion.threshold_radius_power},
                     {"merge_ratio", o.motion.merge_ratio}, {"merge_span", o.motion.merge_span},
                     {"merge_above_threshold", o.motion.merge_above_threshold},
                     {"position", o.motion.joint_fit ? "joint_fit" : o.motion.weighted_position ? "weighted" : "barycenter"},
                     {"band", o.motion.band},
                     {"end_drop", o.motion.end_drop},
                     {"end_reach", o.motion.end_reach},
                     {"end_drop_deepest", o.motion.end_drop_deepest},
                     {"end_limb_level", o.motion.end_limb_level},
                     {"refit", o.motion.refit_iterations},
                     {"refit_keep_better", o.motion.refit_keep_better},
                     {"rigid_fraction", o.motion.fit_rigid_fraction},
                     {"end_trim", o.motion.end_trim_fraction},
                     {"end_prefer_limb", o.motion.end_merge_prefer_limb},
                     {"end_blend_fit", o.motion.end_blend_fit},
                     {"end_axis_step", o.motion.end_axis_step},
                     {"end_barycenter_prior", o.motion.end_barycenter_prior},
                     {"open_saddle_sides", o.motion.open_saddle_sides},
                     {"saddle_side_fit", o.motion.saddle_side_fit},
                     {"saddle_side_reach", o.motion.saddle_side_reach},
                     {"saddle_side_rigid", o.motion.saddle_side_rigid_fraction},
                     {"saddle_side_split", o.motion.saddle_side_split},
                     {"end_saddle_side_fit", o.motion.end_saddle_side_fit},
                     {"unfiltered_support", o.motion.unfiltered_support},
                     {"merge_prefer_fit", o.motion.merge_prefer_fit},
                     {"merge_cut_at_point", o.motion.merge_cut_at_point},
                     {"exact_charts", o.motion.exact_charts},
                     {"min_arc_vertices", o.motion.min_arc_vertices},
                     {"samples_per_unit", o.motion.samples_per_unit},
                     {"epsilon", o.motion.epsilon}};
  j["L_d"] = {{"min", m.deviation_min}, {"max", m.deviation_max}};
  j["counts"] = {{"critical", m.count(dy::NodeType::critical)},
                 {"elastic", m.count(dy::NodeType::elastic)},
                 {"edges", m.edges.size()},
                 {"regions", m.components}};
  json nodes = json::array();
  for (const auto& n : m.nodes) {
    json x = {{"id", n.id}, {"type", dy::node_type_name(n.type)}, {"position", reebtool::to_json(n.position)},
              {"f_initial", n.f_initial}, {"component", n.component}};
    if (n.type == dy::NodeType::critical) x["critical"] = n.critical;
    else
      x["measure"] = n.measure, x["arc"] = n.arc, x["arc_end"] = n.arc_end, x["fitted"] = n.fitted,
      x["contour_barycenter"] = reebtool::to_json(n.contour_barycenter);
    nodes.push_back(x);
  }
  j["nodes"] = nodes;
  json edges = json::array();
  for (const auto& e : m.edges)
    edges.push_back({{"id", e.id}, {"from", e.from}, {"to", e.to}, {"arc", e.arc}, {"faces", e.faces}});
  j["edges"] = edges;
  j["face_labels"] = m.face_segment;
  return j;
}

std::array<std::uint8_t, 3> segment_color(int s) {
#ifdef REEBTOOL_HAS_RENDER
  return reeb::render::label_color(s);
#else
  return {static_cast<std::uint8_t>(37 * s % 200 + 40), static_cast<std::uint8_t>(91 * s % 200 + 40),
          static_cast<std::uint8_t>(53 * s % 200 + 40)};
#endif
}

void write_ply(const dy::Animation& anim, const dy::MotionSegmentation& m, const std::string& path) {
  std::ofstream out(path);
  if (!out) throw reeb::InvalidInputError(path + ": cannot open for writing");
  out.precision(17);
  const std::size_t nv = anim.original_vertices, nf = anim.original_faces;
  out << "ply\nformat ascii 1.0\ncomment reebtool motion: first frame, faces coloured by motion segment\n"
      << "element vertex " << nv << "\nproperty double x\nproperty double y\nproperty double z\nproperty double L_d\n"
      << "element face " << nf
      << "\nproperty list uchar int vertex_indices\nproperty uchar red\nproperty uchar green\nproperty uchar "
         "blue\nproperty int segment\nend_header\n";
  for (std::size_t v = 0; v < nv; ++v) {
    const auto& p = anim.frames[0][v];
    out << p[0] << ' ' << p[1] << ' ' << p[2] << ' ' << m.deviation[v] << '\n';
  }
  std::size_t f = 0;
  for (auto fh : anim.mesh.faces()) {
    if (f >= nf) break;
    out << '3';
    for (auto v : anim.mesh.fv_range(fh)) out << ' ' << v.idx();
    const int s = m.face_segment[f++];
    const auto c = segment_color(s);
    out << ' ' << int(c[0]) << ' ' << int(c[1]) << ' ' << int(c[2]) << ' ' << s << '\n';
  }
  if (!out) throw reeb::InvalidInputError(path + ": write failed");
}

#ifdef REEBTOOL_HAS_RENDER
void write_view(const dy::Animation& anim, const dy::MotionSegmentation& m, const Options& o, bool deviation,
                const std::string& path) {
  namespace rd = reeb::render;
  rd::RenderParams rp;
  rp.width = rp.height = o.size;
  if (o.view.size() == 3) rp.view = reeb::Vec3(o.view[0], o.view[1], o.view[2]);
  if (o.up.size() == 3) rp.up = reeb::Vec3(o.up[0], o.up[1], o.up[2]);
  const reeb::Mesh& mesh = anim.mesh;  // capped first frame: cap faces shown with their neighbours' colour
  if (deviation) {
    // sqrt spreads the quadratic measure over the colormap.
    std::vector<double> s(m.deviation.size());
    for (std::size_t i = 0; i < s.size(); ++i) s[i] = std::sqrt(std::max(0.0, m.deviation[i]));
    // Colour range up to the 99th percentile: a few extreme vertices would darken everything else.
    std::vector<double> sorted(s.begin(), s.begin() + static_cast<std::ptrdiff_t>(anim.original_vertices));
    const std::size_t k = sorted.size() * 99 / 100;
    std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(k), sorted.end());
    const double hi = sorted.empty() ? 0.0 : sorted[k];
    rp.vertex_colors = hi > 0 ? rd::colors_from_scalar(s, 0.0, hi) : rd::colors_from_scalar(s);
  } else {
    std::vector<int> labels(mesh.n_faces(), -1);
    for (std::size_t f = 0; f < m.face_segment.size(); ++f) labels[f] = m.face_segment[f];
    // Cap faces: the label of an adjacent original face.
    for (auto fh : mesh.faces())
      if (labels[fh.idx()] < 0)
        for (auto g : mesh.ff_range(fh))
          if (static_cast<std::size_t>(g.idx()) < m.face_segment.size()) {
            labels[fh.idx()] = m.face_segment[g.idx()];
            break;
          }
    rp.face_colors.reserve(labels.size());
    for (int l : labels) {
      auto c = rd::label_color(l);
      for (auto& x : c) x = static_cast<std::uint8_t>(0.6 * x + 0.4 * 255);
      rp.face_colors.push_back(c);
    }
  }
  const double px = o.size / 800.0;
  for (const auto& e : m.edges)
    rp.segments.push_back({m.nodes[e.from].position, m.nodes[e.to].position, {20, 20, 20}, 3.0 * px});
  for (const auto& n : m.nodes)
    rp.points.push_back({n.position, n.type == dy::NodeType::elastic ? rd::Color{225, 30, 30} : rd::Color{30, 90, 220},
                         (n.type == dy::NodeType::elastic ? 6.0 : 5.0) * px});
  rd::write_png(rd::render(mesh, rp), path);
}
#else
void write_view(const dy::Animation&, const dy::MotionSegmentation&, const Options&, bool, const std::string& path) {
  throw reeb::InvalidInputError(path + ": this build has no render module (PNG output unavailable)");
}
#endif

}  // namespace

REEBTOOL_COMMAND("motion", "motion segmentation and kinematic skeleton of an animation, thesis §8.3",
                 [](CLI::App& sub) -> reebtool::Runner {
  auto o = std::make_shared<Options>();
  sub.add_option("frames", o->frames, "Frame meshes in order (same connectivity)");
  sub.add_option("--frames", o->folder, "Folder of frame meshes (natural order of file names)");
  sub.add_option("-o,--output", o->json_out, "JSON (frames, nodes, edges, face_labels, L_d range); '-' = stdout");
  sub.add_option("--ply", o->ply_out, "First frame with faces coloured by segment and L_d per vertex (PLY)");
  sub.add_option("--png", o->png_out, "Picture: segments and kinematic skeleton on the first frame (PNG)");
  sub.add_option("--deviation-png", o->deviation_png, "Picture: sqrt(L_d) on the first frame with the skeleton (PNG)");
  // Range checks at parse time (exit status 2 with the option's name), mirroring analyze_motion's checks.
  const auto unit_open = CLI::Validator(
      [](std::string& s) -> std::string {
        double x = 0;
        try {
          std::size_t used = 0;
          x = std::stod(s, &used);
          if (used != s.size()) return "not a number: " + s;
        } catch (const std::exception&) {
          return "not a number: " + s;
        }
        return x > 0 && x <= 1 ? std::string() : "Value " + s + " not in range (0, 1]";
      },
      "FLOAT in (0, 1]");
  const auto& non_negative = CLI::NonNegativeNumber;
  const auto unit = CLI::Range(0.0, 1.0);
  sub.add_option("--cutoff", o->motion.cutoff, "Low-pass cut-off f_tau, cycles per unit of f_I (eq. 6.5)")
      ->check(non_negative)->capture_default_str();
  sub.add_option("--delta", o->motion.delta, "Minimal f_I spacing of elastic contours on an arc")
      ->check(non_negative)->capture_default_str();
  sub.add_option("--min-relative", o->motion.min_relative,
                 "Elastic contours need this fraction of the largest filtered L_d measure")
      ->check(unit)->capture_default_str();
  sub.add_option("--merge-ratio", o->motion.merge_ratio,
                 "Merge consecutive maxima of one arc into one elastic contour when the measure between them stays "
                 "above this fraction of the smaller (0 = every maximum)")->check(non_negative)->capture_default_str();
  sub.add_option("--merge-span", o->motion.merge_span,
                 "Largest f_I span of one merged band of maxima (0 = unbounded)")->check(non_negative)->capture_default_str();
  sub.add_flag("--merge-above-threshold,!--no-merge-above-threshold", o->motion.merge_above_threshold,
               std::string("Merge consecutive maxima only when the measure between them also stays above the arc's "
                           "threshold (one band = one run of elastic contours; default ") +
                   (o->motion.merge_above_threshold ? "on)" : "off)"));
  sub.add_option("--arc-relative", o->motion.arc_relative,
                 "Per-arc threshold: an arc's maxima also count above this fraction of the arc's own largest "
                 "measure, down to --floor-relative of the mesh's largest (0 = global threshold only)")
      ->check(unit)->capture_default_str();
  sub.add_option("--floor-relative", o->motion.floor_relative,
                 "Lowest per-arc threshold, fraction of the mesh's largest measure")->check(unit)->capture_default_str();
  sub.add_option("--threshold-radius-power", o->motion.threshold_radius_power,
                 "Scale-free threshold: an arc's threshold times min(1, (r_arc / r_max)^P), the contour radii "
                 "at the arc's and at the mesh's largest measure (0 = off)")->check(non_negative)->capture_default_str();
  sub.add_flag("--unfiltered-support,!--no-unfiltered-support", o->motion.unfiltered_support,
               std::string("Every band needs an unfiltered measure of at least --floor-relative of the largest under "
                           "it (filter lobes on rigid parts give no elastic contour; default ") +
                   (o->motion.unfiltered_support ? "on)" : "off)"));
  sub.add_option("--band", o->motion.band, "f_I half-width of the band whose L_d centroid places an elastic node")
      ->check(non_negative)->capture_default_str();
  sub.add_option("--end-drop", o->motion.end_drop,
                 "Saddle-end maxima of the measure count when it falls to this fraction within delta (0 = off)")
      ->check(non_negative)->capture_default_str();
  sub.add_flag("--end-drop-deepest,!--end-drop-at-delta", o->motion.end_drop_deepest,
               std::string("Saddle ends: the fall by --end-drop measured at the deepest sample within delta (such ends "
                           "need a fitted node) instead of at delta (default ") +
                   (o->motion.end_drop_deepest ? "deepest)" : "at delta)"));
  sub.add_flag("--end-limb-level,!--no-end-limb-level", o->motion.end_limb_level,
               std::string("Saddle ends of a limb's arc whose measure reaches the threshold but fails the --end-drop "
                           "shape tests are elastic contours when their node is fitted (default ") +
                   (o->motion.end_limb_level ? "on)" : "off)"));
  sub.add_option("--refit", o->motion.refit_iterations,
                 "Re-centred joint fits of interior elastic nodes (band moved to the fitted point; 0 = off)")
      ->check(CLI::Range(0, 10))
      ->capture_default_str();
  sub.add_flag("--refit-any", o->refit_any,
               "A re-centred fit always replaces the previous one (default: only when its misfit is smaller)");
  sub.add_option("--rigid-fraction", o->motion.fit_rigid_fraction,
                 "Fraction of each fit side, lowest L_d first, that the rigid fits use (1 = all)")
      ->check(unit_open)->capture_default_str();
  sub.add_option("--end-trim", o->motion.end_trim_fraction,
                 "Arc-end nodes: each fit side keeps this fraction of its vertices, those its own first rigid fit "
                 "carries best (1 = off)")
      ->check(unit_open)->capture_default_str();
  sub.add_option("--end-axis-step", o->motion.end_axis_step,
                 "Arc-end nodes at a saddle shared by two limbs: the fit's prior on the limb's axis, through the "
                 "barycenters of contours 1-3 x this f_I past the band (0 = off)")
      ->check(non_negative)->capture_default_str();
  sub.add_flag("--end-blend-fit", o->motion.end_blend_fit,
               "Arc-end nodes: across the fitted rotation axis, the instantaneous rotation centre of the limb's band "
               "seen from the body side (blend-aware; default off)");
  sub.add_flag("--end-prefer-limb,!--no-end-prefer-limb", o->motion.end_merge_prefer_limb,
               std::string("Arc-end nodes of one saddle that are one joint: keep the node of a limb's arc (saddle to "
                           "extremity) over one of an arc between two saddles, instead of the larger measure (default ") +
                   (o->motion.end_merge_prefer_limb ? "on)" : "off)"));
  sub.add_option("--end-reach", o->motion.end_reach,
                 "Limb roots: on a limb's arc, a maximum of the measure within this f_I of the saddle end, rising all "
                 "the way from the end, also gives the limb-body joint an arc-end node (dropped when it fits the "
                 "maximum's point; 0 = off)")
      ->check(non_negative)->capture_default_str();
  sub.add_flag("--end-centroid-prior", o->end_centroid_prior,
               "Arc-end nodes: the band's L_d centroid as the fit's prior instead of the limb contour's barycenter");
  sub.add_flag("--closed-saddle-sides", o->closed_saddle_sides,
               "Interior nodes near a saddle end: keep both fit sides on the node's arc (default: the side towards "
               "the saddle may take the body beyond it)");
  sub.add_option("--saddle-side-fit", o->motion.saddle_side_fit,
                 "Interior nodes near a saddle end fitted again from the saddle's level: 0 off, 1 when the first fit "
                 "fell back, 2 also when it did not (the lower misfit kept)")
      ->check(CLI::Range(0, 2))->capture_default_str();
  sub.add_flag("--end-saddle-side-fit,!--no-end-saddle-side-fit", o->motion.end_saddle_side_fit,
               std::string("Arc-end nodes of saddle-end bands also fitted from the saddle's level to past the elastic "
                           "region (with --saddle-side-fit > 0; kept when the misfit is lower and the body side moves "
                           "less; default ") +
                   (o->motion.end_saddle_side_fit ? "on)" : "off)"));
  sub.add_option("--saddle-side-reach", o->motion.saddle_side_reach,
                 "Largest f_I gap between a node's band and the saddle for the saddle-side fit")
      ->check(non_negative)->capture_default_str();
  sub.add_option("--saddle-side-rigid", o->motion.saddle_side_rigid_fraction,
                 "Fraction of each side (lowest L_d) the saddle-side fit takes")
      ->check(unit_open)->capture_default_str();
  sub.add_flag("--saddle-side-split,!--no-saddle-side-split", o->motion.saddle_side_split,
               std::string("Saddle-side fits also tried with the limb side cut to the vertices one rigid motion other "
                           "than the body's carries, the lower misfit kept (default ") +
                   (o->motion.saddle_side_split ? "on)" : "off)"));
  sub.add_option("--merge-prefer-fit", o->motion.merge_prefer_fit,
                 "Two nodes of an arc fitting one point: when one misfit is below this fraction of the other's, the "
                 "merged node takes that fit's point instead of the midpoint (0 = always the midpoint)")
      ->check(unit)->capture_default_str();
  sub.add_flag("--merge-cut-midway", o->merge_cut_midway,
               "Two nodes of an arc merged into one: cut midway between their contours (default: through the merged point)");
  sub.add_flag("--whole-face-charts", o->whole_face_charts,
               "Face labels from the graph's whole-face charts instead of the exact Reeb charts");
  sub.add_option("--min-arc-vertices", o->motion.min_arc_vertices, "Arcs with fewer regular vertices get no elastic contour")
      ->check(CLI::Range(0, 1 << 30))->capture_default_str();
  sub.add_option("--samples-per-unit", o->motion.samples_per_unit, "Resampling density of the measure on the f_I grid")
      ->check(CLI::Range(1.0, 1e6))->capture_default_str();
  sub.add_flag("--barycenter", o->barycenter, "Elastic nodes at their contour's barycenter (thesis) instead of the joint fit");
  sub.add_flag("--no-fit", o->no_fit, "Elastic nodes at the L_d centroid of their band, without the joint fit");
  sub.add_option("--epsilon", o->motion.epsilon, "Feature-vertex radius of the Morse function (eq. 5.5)")->capture_default_str();
  sub.add_option("--view", o->view, "PNG: direction from the object towards the camera (x y z)")->expected(3);
  sub.add_option("--up", o->up, "PNG: world direction shown upwards (x y z)")->expected(3);
  sub.add_option("--size", o->size, "PNG: width and height in pixels")->capture_default_str()->check(CLI::Range(16, 8192));
  sub.add_flag("--times", o->times, "Print loading and analysis times on stderr");
  // Usage check at parse time, so that it exits with the usage status (2).
  sub.callback([o] {
    if (o->frames.empty() == o->folder.empty())
      throw CLI::ValidationError("motion", "give either frame files or --frames DIR (not both)");
  });
  return [o] {
    using Clock = std::chrono::steady_clock;
    auto t0 = Clock::now();
    dy::AnimationParams ap;
    ap.progress = reebtool::make_progress();
    dy::Animation anim = o->folder.empty() ? dy::load_animation(o->frames, ap) : dy::load_animation_folder(o->folder, ap);
    reebtool::end_progress();
    const double load_s = std::chrono::duration<double>(Clock::now() - t0).count();
    const std::string what = o->folder.empty() ? o->frames.front() : o->folder;
    if (anim.capped())
      reebtool::note(what + ": capped " + std::to_string(anim.cap.loops_capped) + " boundary loop(s) in every frame");
    o->motion.progress = reebtool::make_progress();
    dy::MotionSegmentation m;
    try {
      o->motion.weighted_position = !o->barycenter;
      o->motion.joint_fit = !o->barycenter && !o->no_fit;
      if (o->refit_any) o->motion.refit_keep_better = false;
      if (o->end_centroid_prior) o->motion.end_barycenter_prior = false;
      if (o->closed_saddle_sides) o->motion.open_saddle_sides = false;
      if (o->merge_cut_midway) o->motion.merge_cut_at_point = false;
      if (o->whole_face_charts) o->motion.exact_charts = false;
      m = dy::analyze_motion(anim, o->motion);
    } catch (const reeb::Error& e) {
      throw reeb::ComputationError(what + ": " + e.what());
    }
    reebtool::end_progress();
    std::ostringstream msg;
    msg << what << ": " << anim.n_frames() << " frames, " << anim.original_faces << " faces; "
        << m.count(dy::NodeType::critical) << " critical and " << m.count(dy::NodeType::elastic)
        << " elastic nodes, " << m.edges.size() << " segments; L_d in [" << m.deviation_min << ", "
        << m.deviation_max << "]";
    reebtool::note(msg.str());
    if (o->times) {
      std::ostringstream tm;
      tm.precision(4);
      tm << "times (s): loading " << load_s << "; analysis " << m.times.total() << " (L_d " << m.times.deviation
         << ", morse " << m.times.morse << ", reeb graph " << m.times.reeb << ", elastic " << m.times.elastic
         << ", segments " << m.times.segments << ")";
      reebtool::note(tm.str());
    }
    if (!o->json_out.empty()) reebtool::write_json(motion_json(anim, m, *o), o->json_out);
    if (!o->ply_out.empty()) write_ply(anim, m, o->ply_out);
    if (!o->png_out.empty()) write_view(anim, m, *o, false, o->png_out);
    if (!o->deviation_png.empty()) write_view(anim, m, *o, true, o->deviation_png);
    if (o->json_out.empty() && o->ply_out.empty() && o->png_out.empty() && o->deviation_png.empty())
      reebtool::write_json(motion_json(anim, m, *o), "-");
    return 0;
  };
});
