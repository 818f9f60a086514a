// reebtool render MESH -o view.png: a shaded picture of a mesh, optionally
// coloured by curvature or component, optionally with a skeleton drawn over it.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "command.h"
#include "common.h"
#include "reeb/mesh/components.h"
#include "reeb/mesh/curvature.h"
#include "reeb/mesh/errors.h"
#include "reeb/mesh/io.h"
#include "reeb/render/render.h"

namespace {

struct Options {
  std::string mesh;
  std::string output;
  std::string color_by = "none";
  std::vector<double> view;
  std::vector<double> up;
  std::vector<int> size;
  std::string skeleton;
  bool flat = false;
  bool perspective = false;
  bool xray = true;
  int supersample = 2;
};

using reeb::render::Color;

// Joint colours by type (skeleton JSON of `reebtool skeleton`).
Color joint_color(const std::string& type) {
  if (type == "root") return {220, 30, 30};
  if (type == "branch") return {255, 150, 0};
  if (type == "extremity") return {40, 110, 230};
  if (type == "constriction") return {40, 170, 60};
  return {230, 230, 230};
}

// Reads joints and bones from a skeleton JSON file into the overlay.
void add_skeleton(const std::string& path, reeb::render::RenderParams& rp) {
  std::ifstream in(path);
  if (!in) throw reeb::InvalidInputError(path + ": cannot open skeleton file");
  reebtool::json j;
  try {
    in >> j;
    std::map<int, reeb::Vec3> pos;
    for (const auto& joint : j.at("joints")) {
      const auto& p = joint.at("position");
      reeb::Vec3 x(p.at(0).get<double>(), p.at(1).get<double>(), p.at(2).get<double>());
      pos[joint.at("id").get<int>()] = x;
      const std::string type = joint.value("type", std::string());
      rp.points.push_back({x, joint_color(type), type == "constriction" ? 4.0 : 5.0});
    }
    for (const auto& bone : j.at("bones")) {
      const int a = bone.at("from").get<int>(), b = bone.at("to").get<int>();
      if (!pos.count(a) || !pos.count(b))
        throw reeb::InvalidInputError(path + ": bone " + std::to_string(a) + "-" + std::to_string(b) +
                                      " refers to an unknown joint");
      rp.segments.push_back({pos[a], pos[b], Color{255, 230, 60}, 3.0});
    }
  } catch (const reebtool::json::exception& e) {
    throw reeb::InvalidInputError(path + ": not a skeleton JSON file (" + e.what() + ")");
  }
}

}  // namespace

REEBTOOL_COMMAND("render", "Render a mesh (and optionally its skeleton) to a PNG picture",
                 [](CLI::App& sub) -> reebtool::Runner {
  auto opts = std::make_shared<Options>();
  sub.add_option("mesh", opts->mesh, "Input mesh (off obj ply stl om)")->required();
  sub.add_option("-o,--output", opts->output, "Output PNG file")->required();
  sub.add_option("--color-by", opts->color_by,
                 "Colouring: none, curvature_index, mean_curvature, gaussian_curvature or component")
      ->check(CLI::IsMember({"none", "curvature_index", "mean_curvature", "gaussian_curvature", "component"}))
      ->capture_default_str();
  sub.add_option("--view", opts->view, "Direction from the object towards the camera, x,y,z (default 0.55,0.35,1)")
      ->delimiter(',')
      ->expected(3);
  sub.add_option("--up", opts->up, "World direction shown upwards, x,y,z (default 0,1,0)")->delimiter(',')->expected(3);
  sub.add_option("--size", opts->size, "Image size W,H in pixels (default 800,800)")->delimiter(',')->expected(2);
  sub.add_option("--skeleton", opts->skeleton, "Skeleton JSON (from reebtool skeleton) drawn over the mesh");
  sub.add_flag("--flat", opts->flat, "Flat shading (one normal per face)");
  sub.add_flag("--perspective", opts->perspective, "Perspective projection (default orthographic)");
  sub.add_flag("!--depth-test", opts->xray, "Hide the skeleton behind the surface (default: always on top)");
  sub.add_option("--supersample", opts->supersample, "Anti-aliasing samples per pixel side (1-4)")
      ->check(CLI::Range(1, 4))
      ->capture_default_str();
  return [opts] {
    reeb::Mesh mesh = reeb::load_mesh(opts->mesh);
    reeb::render::RenderParams rp;
    if (!opts->size.empty()) {
      rp.width = opts->size[0];
      rp.height = opts->size[1];
    }
    if (!opts->view.empty()) rp.view = reeb::Vec3(opts->view[0], opts->view[1], opts->view[2]);
    if (!opts->up.empty()) rp.up = reeb::Vec3(opts->up[0], opts->up[1], opts->up[2]);
    rp.smooth_shading = !opts->flat;
    rp.perspective = opts->perspective;
    rp.overlay_depth_test = !opts->xray;
    rp.supersample = opts->supersample;
    if (opts->color_by == "component") {
      rp.face_colors = reeb::render::colors_from_labels(reeb::label_components(mesh).face_label);
    } else if (opts->color_by != "none") {
      const reeb::Curvature c = reeb::curvature(mesh);
      if (opts->color_by == "curvature_index") {
        rp.vertex_colors = reeb::render::colors_from_scalar(c.index, -1, 1, true);
      } else {
        // Symmetric range at the 95th percentile of |x|: outliers do not wash out the picture.
        const std::vector<double>& x = opts->color_by == "mean_curvature" ? c.mean : c.gaussian;
        std::vector<double> a(x.size());
        std::transform(x.begin(), x.end(), a.begin(), [](double v) { return std::abs(v); });
        double r = 1;
        if (!a.empty()) {
          auto it = a.begin() + static_cast<std::ptrdiff_t>(0.95 * (a.size() - 1));
          std::nth_element(a.begin(), it, a.end());
          if (*it > 0) r = *it;
        }
        rp.vertex_colors = reeb::render::colors_from_scalar(x, -r, r, true);
      }
    }
    if (!opts->skeleton.empty()) add_skeleton(opts->skeleton, rp);
    const reeb::render::Image img = reeb::render::render(mesh, rp);
    reeb::render::write_png(img, opts->output);
    reebtool::note("wrote " + opts->output + " (" + std::to_string(img.width) + "x" + std::to_string(img.height) + ")");
    return 0;
  };
});
