// reebtool skeleton: control skeleton of a mesh (thesis chapter 6).
#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <optional>
#include <sstream>

#include "command.h"
#include "common.h"
#include "heap.h"
#include "probe.h"
#include "reeb/mesh/errors.h"
#include "reeb/mesh/io.h"
#include "reeb/skeleton/skeleton.h"
#if __has_include("reeb/render/render.h")
#include "reeb/render/render.h"
#define REEBTOOL_HAS_RENDER 1
#endif

namespace {

using reebtool::json;
namespace sk = reeb::skeleton;

struct Options {
  std::string mesh;
  std::string json_out;
  std::string obj_out;
  std::string ply_out;
  std::string png_out;
  double cutoff = 8.0;
  double delta = 0.1;
  double epsilon = 0.05;
  double end_margin = 0.0;
  double min_depth = sk::SkeletonParams{}.min_depth;
  double depth_window = sk::SkeletonParams{}.depth_window;
  double tip_offset = 0.02;
  double perimeter_prominence = sk::SkeletonParams{}.perimeter_prominence;
  double section_prominence = sk::SkeletonParams{}.section_prominence;
  double section_taper = sk::SkeletonParams{}.section_taper;
  double section_bend = sk::SkeletonParams{}.section_bend;
  double section_bend_reach = sk::SkeletonParams{}.section_bend_reach;
  double section_open_end = sk::SkeletonParams{}.section_open_end;
  double limb_base = sk::SkeletonParams{}.limb_base_offset;
  double limb_merge = sk::SkeletonParams{}.limb_base_merge;
  double merge_radius = sk::SkeletonParams{}.joint_merge_radius;
  double root_merge = sk::SkeletonParams{}.root_merge_radius;
  int curvature_denoise = sk::PipelineParams{}.curvature_denoise;
  std::string preset = "thesis";
  bool times = false;
  bool thesis_barycenters = false;
  std::vector<double> view, up;
  int size = 800;
};

std::array<std::uint8_t, 3> bone_color(int bone) {
#ifdef REEBTOOL_HAS_RENDER
  return reeb::render::label_color(bone);
#else
  // Golden-ratio hue walk (used only when the render module is absent).
  double h = std::fmod(0.61803398875 * (bone + 1), 1.0) * 6.0;
  double x = 1 - std::abs(std::fmod(h, 2.0) - 1);
  double rgb[3] = {0, 0, 0};
  int i = static_cast<int>(h);
  const int idx[6][3] = {{0, 1, 2}, {1, 0, 2}, {2, 0, 1}, {2, 1, 0}, {1, 2, 0}, {0, 2, 1}};
  rgb[idx[i][0]] = 0.9, rgb[idx[i][1]] = 0.9 * x, rgb[idx[i][2]] = 0.2;
  return {static_cast<std::uint8_t>(255 * rgb[0]), static_cast<std::uint8_t>(255 * rgb[1]),
          static_cast<std::uint8_t>(255 * rgb[2])};
#endif
}

json skeleton_json(const sk::ControlSkeleton& s, const Options& o, const reeb::Mesh& mesh) {
  json j;
  j["mesh"] = o.mesh;
  j["vertices"] = mesh.n_vertices();
  j["parameters"] = {{"preset", o.preset}, {"cutoff", o.cutoff}, {"delta", o.delta}, {"epsilon", o.epsilon},
                     {"end_margin", o.end_margin}, {"tip_offset", o.tip_offset},
                     {"min_depth", o.min_depth}, {"depth_window", o.depth_window},
                     {"perimeter_prominence", o.perimeter_prominence},
                     {"section_prominence", o.section_prominence}, {"section_taper", o.section_taper},
                     {"section_bend", o.section_bend},
                     {"section_bend_reach", o.section_bend_reach},
                     {"section_open_end", o.section_open_end},
                     {"limb_base", o.limb_base},
                     {"limb_merge", o.limb_merge}, {"merge_radius", o.merge_radius},
                     {"root_merge", o.root_merge},
                     {"curvature_denoise", o.curvature_denoise}};
  j["counts"] = {{"root", s.count(sk::JointType::root)},
                 {"branch", s.count(sk::JointType::branch)},
                 {"extremity", s.count(sk::JointType::extremity)},
                 {"constriction", s.count(sk::JointType::constriction)},
                 {"bones", s.bones.size()}};
  json joints = json::array();
  for (const auto& jt : s.joints)
    joints.push_back({{"id", jt.id}, {"type", sk::joint_type_name(jt.type)}, {"parent", jt.parent},
                      {"position", reebtool::to_json(jt.position)}, {"component", jt.component},
                      {"f_initial", jt.f_initial}});
  j["joints"] = joints;
  json bones = json::array();
  for (const auto& b : s.bones)
    bones.push_back({{"id", b.id}, {"from", b.from}, {"to", b.to}, {"arc", b.arc}, {"tree", b.tree}});
  j["bones"] = bones;
  j["vertex_bone"] = s.vertex_bone;
  return j;
}

/// The text of skeleton_json(s, o, mesh).dump(2), byte for byte, with the one
/// large member (vertex_bone: one integer per vertex) formatted here instead of
/// through a json array of #V elements (half the cost of writing the JSON of a
/// 50k-triangle mesh; tests/reebtool compares both).
std::string skeleton_json_text(const sk::ControlSkeleton& s, const Options& o, const reeb::Mesh& mesh) {
  static const std::string placeholder = "\x01vertex_bone\x01";
  sk::ControlSkeleton head;  // everything but the per-vertex map
  head.joints = s.joints;
  head.bones = s.bones;
  json j = skeleton_json(head, o, mesh);
  j["vertex_bone"] = placeholder;
  std::string text = j.dump(2);
  // Keys are sorted and strings escaped, so the member "vertex_bone" of the
  // top-level object appears exactly once, at the start of a line indented by 2.
  const std::string quoted = json(placeholder).dump();
  const std::string member = "\n  \"vertex_bone\": " + quoted;
  const auto at = text.find(member);
  if (at == std::string::npos) return skeleton_json(s, o, mesh).dump(2);  // cannot happen; stay correct
  std::string array;
  if (s.vertex_bone.empty()) {
    array = "[]";
  } else {
    // dump(2) of an array at depth 1: "[", each element on its own line
    // indented by 4, "," between elements, "]" indented by 2.
    array.reserve(s.vertex_bone.size() * 8 + 8);
    array += "[\n";
    char digits[16];
    for (std::size_t i = 0; i < s.vertex_bone.size(); ++i) {
      array += "    ";
      const auto r = std::to_chars(digits, digits + sizeof digits, s.vertex_bone[i]);
      array.append(digits, r.ptr);
      array += i + 1 < s.vertex_bone.size() ? ",\n" : "\n";
    }
    array += "  ]";
  }
  text.replace(at + member.size() - quoted.size(), quoted.size(), array);
  return text;
}

// The OBJ and PLY texts are formatted in memory, then written by write_file.
std::ostringstream text_out() {
  std::ostringstream out;
  out.precision(17);
  return out;
}

void write_obj(const sk::ControlSkeleton& s, const std::string& path) {
  auto out = text_out();
  out << "# reebtool control skeleton: " << s.joints.size() << " joints (first vertices), " << s.bones.size()
      << " bones as polylines\n";
  for (const auto& j : s.joints) out << "v " << j.position[0] << ' ' << j.position[1] << ' ' << j.position[2] << '\n';
  std::size_t next = s.joints.size() + 1;  // OBJ indices are 1-based
  for (const auto& b : s.bones) {
    // Joint vertices at the ends, the interior contour barycenters in between.
    out << "o bone_" << b.id << '\n';
    std::vector<std::size_t> ids;
    ids.push_back(static_cast<std::size_t>(b.from) + 1);
    for (std::size_t i = 1; i + 1 < b.polyline.size(); ++i) {
      const auto& p = b.polyline[i];
      out << "v " << p[0] << ' ' << p[1] << ' ' << p[2] << '\n';
      ids.push_back(next++);
    }
    ids.push_back(static_cast<std::size_t>(b.to) + 1);
    out << 'l';
    for (auto id : ids) out << ' ' << id;
    out << '\n';
  }
  reebtool::write_file(path, {out.str()});
}

void write_ply(const reeb::Mesh& mesh, const sk::ControlSkeleton& s, const std::string& path) {
  auto out = text_out();
  out << "ply\nformat ascii 1.0\ncomment reebtool: mesh coloured by skeleton bone\nelement vertex "
      << mesh.n_vertices()
      << "\nproperty double x\nproperty double y\nproperty double z\nproperty uchar red\nproperty uchar "
         "green\nproperty uchar blue\nproperty int bone\nelement face "
      << mesh.n_faces() << "\nproperty list uchar int vertex_indices\nend_header\n";
  for (auto v : mesh.vertices()) {
    const auto& p = mesh.point(v);
    int b = s.vertex_bone[v.idx()];
    auto c = b >= 0 ? bone_color(b) : std::array<std::uint8_t, 3>{128, 128, 128};
    out << p[0] << ' ' << p[1] << ' ' << p[2] << ' ' << int(c[0]) << ' ' << int(c[1]) << ' ' << int(c[2]) << ' '
        << b << '\n';
  }
  for (auto f : mesh.faces()) {
    out << '3';
    for (auto v : mesh.fv_range(f)) out << ' ' << v.idx();
    out << '\n';
  }
  reebtool::write_file(path, {out.str()});
}

#ifdef REEBTOOL_HAS_RENDER
reeb::render::Color joint_color(sk::JointType t) {
  switch (t) {
    case sk::JointType::root: return {20, 20, 20};
    case sk::JointType::branch: return {30, 90, 220};
    case sk::JointType::extremity: return {30, 160, 60};
    case sk::JointType::constriction: return {225, 30, 30};
  }
  return {0, 0, 0};
}

/// The mesh coloured (lightly) by bone, bones drawn as polylines on top, joints as discs.
void write_view(const reeb::Mesh& mesh, const sk::ControlSkeleton& s, const std::string& path,
                const std::vector<double>& view, const std::vector<double>& up, int size) {
  reeb::render::RenderParams rp;
  rp.width = rp.height = size;
  if (view.size() == 3) rp.view = reeb::Vec3(view[0], view[1], view[2]);
  if (up.size() == 3) rp.up = reeb::Vec3(up[0], up[1], up[2]);
  rp.vertex_colors.reserve(mesh.n_vertices());
  for (int b : s.vertex_bone) {
    auto c = reeb::render::label_color(b);
    // Pastel: mix with white so that the overlay stands out.
    for (auto& x : c) x = static_cast<std::uint8_t>(0.55 * x + 0.45 * 255);
    rp.vertex_colors.push_back(c);
  }
  const double px = size / 800.0;
  for (const auto& b : s.bones)
    for (std::size_t i = 0; i + 1 < b.polyline.size(); ++i)
      rp.segments.push_back({b.polyline[i], b.polyline[i + 1], {30, 30, 30}, 3.0 * px});
  for (const auto& j : s.joints)
    rp.points.push_back({j.position, joint_color(j.type), (j.type == sk::JointType::constriction ? 6.0 : 5.0) * px});
  reeb::render::write_png(reeb::render::render(mesh, rp), path);
}
#else
void write_view(const reeb::Mesh&, const sk::ControlSkeleton&, const std::string& path, const std::vector<double>&,
                const std::vector<double>&, int) {
  throw reeb::InvalidInputError(path + ": this build has no render module (PNG output unavailable)");
}
#endif

}  // namespace

REEBTOOL_COMMAND("skeleton", "control skeleton (joints, bones, vertex-to-bone map) of a mesh, thesis ch. 6",
                 [](CLI::App& sub) -> reebtool::Runner {
  auto o = std::make_shared<Options>();
  sub.add_option("mesh", o->mesh, "Input mesh (off, obj, ply, stl, om)")->required();
  sub.add_option("-o,--output", o->json_out, "Skeleton JSON (joints, bones, vertex_bone); '-' = stdout");
  sub.add_option("--obj", o->obj_out, "Skeleton as OBJ v/l polylines");
  sub.add_option("--ply", o->ply_out, "Mesh coloured by bone (PLY)");
  sub.add_option("--png", o->png_out, "Picture of the mesh coloured by bone with the skeleton (PNG)");
  sub.add_option("--cutoff", o->cutoff, "Low-pass cut-off f_tau, cycles per unit of f_I (eq. 6.5)")->capture_default_str();
  sub.add_option("--delta", o->delta, "Minimal f_I spacing of constrictions on an arc")->capture_default_str();
  sub.add_option("--epsilon", o->epsilon, "Feature-vertex radius of the Morse function (eq. 5.5)")->capture_default_str();
  auto* end_margin_opt =
      sub.add_option("--end-margin", o->end_margin, "Drop constrictions closer than this (f_I) to an arc end")->capture_default_str();
  sub.add_option("--min-depth", o->min_depth,
                 "Minima of g_hat this far below their surroundings are constrictions even when positive (0 = thesis: negative only)")
      ->capture_default_str();
  sub.add_option("--depth-window", o->depth_window, "Half-width (f_I) of the surroundings of --min-depth")->capture_default_str();
  sub.add_option("--perimeter-prominence", o->perimeter_prominence,
                 "Beyond the thesis: constrictions at the minima of the contour perimeter this prominent (fraction; 0 = thesis g)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0));
  sub.add_option("--preset", o->preset,
                 "Default setting: 'thesis' (the thesis' curvature measure) or 'articulated' (characters: --section-prominence "
                 "0.015 --limb-base 0 --merge-radius 0.75 --root-merge 1 --section-bend 25 --section-bend-reach 2 "
                 "--section-open-end 0.1 --end-margin 0.07; options given explicitly still win)")
      ->capture_default_str()
      ->check(CLI::IsMember({"thesis", "articulated"}));
  auto* section_opt = sub.add_option("--section-prominence", o->section_prominence,
                 "Beyond the thesis: constrictions at the minima of the girth of sections perpendicular to the skeleton this "
                 "prominent (fraction; 0 = off; overrides --perimeter-prominence)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0));
  sub.add_option("--section-taper", o->section_taper,
                 "With --section-prominence: also a constriction where the girth lies this fraction below its chord over "
                 "+-0.1 of f_I (a tapering limb's joint; 0 = off)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0));
  auto* bend_opt = sub.add_option("--section-bend", o->section_bend,
                 "With --section-prominence: also a constriction where the skeleton's axis turns by at least this many "
                 "degrees over one limb radius each side, away from every girth minimum (a joint bent far; 0 = off)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 180.0));
  auto* bend_reach_opt = sub.add_option("--section-bend-reach", o->section_bend_reach,
                 "With --section-bend: the length of the axis chords each side of the bend, in limb radii")
      ->capture_default_str()
      ->check(CLI::Range(0.01, 100.0));
  auto* open_end_opt = sub.add_option("--section-open-end", o->section_open_end,
                 "With --section-prominence: on a limb (saddle to tip) also a constriction at the first measured section "
                 "when the girth rises by this fraction beyond it before falling (a neck flat down to the body; 0 = off)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 10.0));
  auto* limb_base_opt = sub.add_option("--limb-base", o->limb_base,
                 "Beyond the thesis: a protrusion (arc from a saddle to a maximum) gets a branch joint at its first contour "
                 "this far (f_I) above the saddle (< 0 = off)")
      ->capture_default_str()
      ->check(CLI::Range(-1.0, 1.0));
  auto* limb_merge_opt = sub.add_option("--limb-merge", o->limb_merge,
                 "With --limb-base: a saddle whose arcs are all protrusions of similar girth (thinnest >= this fraction of "
                 "the widest) moves to the nearest base instead of adding one (< 0 = never)")
      ->capture_default_str()
      ->check(CLI::Range(-1.0, 1.0));
  auto* merge_radius_opt = sub.add_option("--merge-radius", o->merge_radius,
                 "Beyond the thesis: drop a constriction within this many contour radii of the previous joint on its arc "
                 "or of the saddle above it (< 0 = off)")
      ->capture_default_str()
      ->check(CLI::Range(-1.0, 100.0));
  auto* root_merge_opt = sub.add_option("--root-merge", o->root_merge,
                 "Beyond the thesis: a root whose minimum lies within this many contour radii of the saddle above it (a cap "
                 "on the body's surface, not a limb's tip) moves onto that saddle (< 0 = off)")
      ->capture_default_str()
      ->check(CLI::Range(-1.0, 100.0));
  sub.add_option("--curvature-denoise", o->curvature_denoise,
                 "Taubin passes on a copy of the positions before the curvature index (0 = thesis; beyond the thesis, for noisy meshes)")
      ->capture_default_str()
      ->check(CLI::Range(0, 1000));
  sub.add_option("--tip-offset", o->tip_offset, "Extremity/root joints sit this far (f_I) inside their arc")->capture_default_str();
  sub.add_option("--view", o->view, "PNG: direction from the object towards the camera (x y z)")->expected(3);
  sub.add_option("--up", o->up, "PNG: world direction shown upwards (x y z)")->expected(3);
  sub.add_option("--size", o->size, "PNG: width and height in pixels")->capture_default_str()->check(CLI::Range(16, 8192));
  sub.add_flag("--times", o->times, "Print the time of each stage, and the process CPU time and page faults of each phase, on stderr");
  sub.add_flag("--thesis-barycenters", o->thesis_barycenters,
               "Keep joints and polyline points at the contour barycenters even where they fall outside the shape");
  return [=] {  // o and the option pointers (a capture list with commas would split the macro)
    if (o->preset == "articulated") {  // the preset's values, unless the option was given
      const sk::SkeletonParams a = sk::articulated_params();
      if (section_opt->count() == 0) o->section_prominence = a.section_prominence;
      if (limb_base_opt->count() == 0) o->limb_base = a.limb_base_offset;
      if (limb_merge_opt->count() == 0) o->limb_merge = a.limb_base_merge;
      if (merge_radius_opt->count() == 0) o->merge_radius = a.joint_merge_radius;
      if (root_merge_opt->count() == 0) o->root_merge = a.root_merge_radius;
      if (bend_opt->count() == 0) o->section_bend = a.section_bend;
      if (bend_reach_opt->count() == 0) o->section_bend_reach = a.section_bend_reach;
      if (open_end_opt->count() == 0) o->section_open_end = a.section_open_end;
      if (end_margin_opt->count() == 0) o->end_margin = a.end_margin;
    }
    std::optional<reebtool::PhaseProbe> probe;
    if (o->times) probe.emplace();
    auto mark = [&](const char* phase) {
      if (probe) probe->mark(phase);
    };
    reebtool::prepare_heap(o->mesh);
    mark("heap set-up");
    {  // scope of the mesh and the skeleton, so that --times can show the cost of freeing them
      reeb::LoadReport report;
      reeb::Mesh mesh = reeb::load_mesh(o->mesh, &report);
      mark("load");
      for (const auto& r : report.repairs) reebtool::note(o->mesh + ": " + r);
      for (const auto& r : report.drop_reasons) reebtool::note(o->mesh + ": dropped " + r);
      sk::PipelineParams p;
      p.epsilon = o->epsilon;
      p.skeleton.cutoff = o->cutoff;
      p.skeleton.delta = o->delta;
      p.skeleton.end_margin = o->end_margin;
      p.skeleton.min_depth = o->min_depth;
      p.skeleton.depth_window = o->depth_window;
      p.skeleton.tip_offset = o->tip_offset;
      p.skeleton.perimeter_prominence = o->perimeter_prominence;
      p.skeleton.section_prominence = o->section_prominence;
      p.skeleton.section_taper = o->section_taper;
      p.skeleton.section_bend = o->section_bend;
      p.skeleton.section_bend_reach = o->section_bend_reach;
      p.skeleton.section_open_end = o->section_open_end;
      p.skeleton.limb_base_offset = o->limb_base;
      p.skeleton.limb_base_merge = o->limb_merge;
      p.skeleton.joint_merge_radius = o->merge_radius;
      p.skeleton.root_merge_radius = o->root_merge;
      p.keep_inside = !o->thesis_barycenters;
      p.curvature_denoise = o->curvature_denoise;
      p.progress = reebtool::make_progress();
      sk::StageTimes t;
      sk::ControlSkeleton s;
      try {
        s = sk::extract_skeleton(mesh, p, &t);
      } catch (const reeb::Error& e) {
        throw reeb::ComputationError(o->mesh + ": " + e.what());
      }
      reebtool::end_progress();
      mark("pipeline (stages below)");
      std::ostringstream msg;
      msg << o->mesh << ": " << s.joints.size() << " joints (" << s.count(sk::JointType::root) << " root, "
          << s.count(sk::JointType::branch) << " branch, " << s.count(sk::JointType::extremity) << " extremity, "
          << s.count(sk::JointType::constriction) << " constriction), " << s.bones.size() << " bones";
      reebtool::note(msg.str());
      if (o->times) {
        std::ostringstream tm;
        tm.precision(4);
        tm << "times (s): cap " << t.cap << ", curvature " << t.curvature << ", morse " << t.morse << ", reeb graph "
           << t.reeb << ", skeleton " << t.skeleton;
        reebtool::note(tm.str());
      }
      mark("summary");
      if (!o->json_out.empty()) reebtool::write_text(skeleton_json_text(s, *o, mesh), o->json_out);
      if (o->json_out.empty() && o->obj_out.empty() && o->ply_out.empty() && o->png_out.empty())
        reebtool::write_text(skeleton_json_text(s, *o, mesh), "-");
      mark("json");
      if (!o->obj_out.empty()) write_obj(s, o->obj_out);
      if (!o->ply_out.empty()) write_ply(mesh, s, o->ply_out);
      if (!o->png_out.empty()) write_view(mesh, s, o->png_out, o->view, o->up, o->size);
      mark("obj/ply/png");
    }
    mark("free");
    if (probe) reebtool::note(probe->report());
    return 0;
  };
});
