// reebtool generate: synthetic shapes with exact ground truth (reeb::shapes).

#include <filesystem>
#include <map>
#include <optional>
#include <sstream>

#include "command.h"
#include "common.h"
#include "reeb/mesh/errors.h"
#include "reeb/mesh/io.h"
#include "reeb/shapes/shapes.h"

namespace {

struct Options {
  std::string kind;
  std::string output;
  std::string truth;
  int resolution = 0;
  int arms = 5;
  int genus = 2;
  std::optional<std::uint64_t> random_pose;
  double max_bend = 60.0;
  std::vector<std::string> pose;
  double noise = 0.0;
  std::uint64_t seed = 1;
  int frames = 0;
};

/// "name=ax,ay,az" -> (name, rotation vector in degrees).
std::pair<std::string, reeb::Vec3> parse_rotation(const std::string& text) {
  auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw reeb::InvalidInputError("--pose '" + text + "': expected JOINT=AX,AY,AZ (degrees)");
  std::string name = text.substr(0, eq);
  std::stringstream ss(text.substr(eq + 1));
  reeb::Vec3 r(0, 0, 0);
  char c1 = 0, c2 = 0;
  if (!(ss >> r[0] >> c1 >> r[1] >> c2 >> r[2]) || c1 != ',' || c2 != ',' || !(ss >> std::ws).eof())
    throw reeb::InvalidInputError("--pose '" + text + "': expected JOINT=AX,AY,AZ (degrees)");
  return {name, r};
}

/// Expands a printf-style pattern with exactly one integer conversion
/// (%d, %03d, ...); any other use of '%' is rejected.
std::string expand_pattern(const std::string& pattern, int index) {
  std::string out;
  int conversions = 0;
  for (std::size_t i = 0; i < pattern.size(); ++i) {
    if (pattern[i] != '%') {
      out += pattern[i];
      continue;
    }
    std::size_t j = i + 1;
    bool zero = j < pattern.size() && pattern[j] == '0';
    int width = 0;
    while (j < pattern.size() && std::isdigit(static_cast<unsigned char>(pattern[j])) && width < 100)
      width = width * 10 + (pattern[j++] - '0');
    if (j >= pattern.size() || pattern[j] != 'd' || ++conversions > 1)
      throw reeb::InvalidInputError("'" + pattern + "': a frame pattern needs exactly one %d (e.g. frame_%03d.obj)");
    std::string num = std::to_string(index);
    if (static_cast<int>(num.size()) < width) num.insert(0, static_cast<std::size_t>(width) - num.size(), zero ? '0' : ' ');
    out += num;
    i = j;
  }
  return out;
}

/// Per-frame path: `target` is a pattern (contains '%') or a folder (created).
std::string frame_path(const std::string& target, int index, const std::string& ext) {
  if (target.find('%') != std::string::npos) return expand_pattern(target, index);
  std::error_code ec;
  std::filesystem::create_directories(target, ec);
  if (ec) throw reeb::InvalidInputError(target + ": cannot create the frame folder (" + ec.message() + ")");
  return (std::filesystem::path(target) / expand_pattern("frame_%03d." + ext, index)).string();
}

}  // namespace

REEBTOOL_COMMAND("generate", "Generate a synthetic shape (and its ground truth)", [](CLI::App& sub) -> reebtool::Runner {
  auto opts = std::make_shared<Options>();
  sub.add_option("kind", opts->kind, "sphere, ellipsoid, torus, genus, star, hand, humanoid, quadruped or centaur")->required();
  sub.add_option("-o,--output", opts->output,
                 "Output mesh (.off .obj .ply .stl .om; default KIND.off). With --frames: a pattern "
                 "(frame_%03d.obj) or a folder");
  sub.add_option("--truth", opts->truth, "Ground-truth JSON (with --frames: a pattern or a folder)");
  sub.add_option("--resolution", opts->resolution,
                 "Grid cells along the longest side (0 = the kind's default); triangles ~ c * N^2")
      ->check(CLI::Range(0, 3000));
  sub.add_option("--arms", opts->arms, "star: number of arms (2..12)")->check(CLI::Range(2, 12));
  sub.add_option("--genus", opts->genus, "genus: number of holes (0..32)")->check(CLI::Range(0, 32));
  sub.add_option("--random-pose", opts->random_pose, "Seed of a random pose (bends up to --max-bend)");
  sub.add_option("--max-bend", opts->max_bend, "Largest random bend at limb joints, degrees")->check(CLI::Range(0.0, 90.0));
  sub.add_option("--pose", opts->pose, "Explicit joint rotation JOINT=AX,AY,AZ (rotation vector, degrees); repeatable");
  sub.add_option("--noise", opts->noise, "Vertex noise, +-fraction of the bbox diagonal (e.g. 0.005)")
      ->check(CLI::Range(0.0, 0.1));
  sub.add_option("--seed", opts->seed, "Seed of the noise (and of the animation's pose when none is given)");
  sub.add_option("--frames", opts->frames, "Animation: N frames rest -> pose by linear blend skinning")
      ->check(CLI::Range(1, 100000));
  return [opts] {
    reeb::shapes::ShapeParams p;
    p.kind = reeb::shapes::parse_kind(opts->kind);
    p.resolution = opts->resolution;
    p.arms = opts->arms;
    p.genus = opts->genus;
    p.random_pose = opts->random_pose;
    p.max_bend_deg = opts->max_bend;
    for (const std::string& r : opts->pose) {
      auto rotation = parse_rotation(r);
      p.pose[rotation.first] = rotation.second;
    }
    p.noise = opts->noise;
    p.seed = opts->seed;
    p.progress = reebtool::make_progress();
    if (opts->frames == 0) {
      std::string out = opts->output.empty() ? opts->kind + ".off" : opts->output;
      reeb::shapes::Shape shape = reeb::shapes::generate_shape(p);
      reebtool::end_progress();
      reeb::save_mesh(shape.mesh, out);
      if (!opts->truth.empty()) reeb::shapes::write_truth_json(shape.truth, opts->truth);
      reebtool::note(out + ": " + opts->kind + ", " + std::to_string(shape.mesh.n_vertices()) + " vertices, " +
                     std::to_string(shape.mesh.n_faces()) + " faces, genus " + std::to_string(shape.truth.genus) +
                     ", " + std::to_string(shape.truth.tips.size()) + " tips");
      return 0;
    }
    std::string out = opts->output.empty() ? opts->kind + "_frames" : opts->output;
    std::string ext = "off";
    if (out.find('%') != std::string::npos) ext = reeb::mesh_extension(out);
    // check the patterns before the (long) generation
    frame_path(out, 0, "off");
    if (!opts->truth.empty()) frame_path(opts->truth, 0, "json");
    auto frames = reeb::shapes::generate_animation(p, opts->frames);
    reebtool::end_progress();
    for (int i = 0; i < opts->frames; ++i) {
      reeb::save_mesh(frames[i].mesh, frame_path(out, i, ext));
      if (!opts->truth.empty()) reeb::shapes::write_truth_json(frames[i].truth, frame_path(opts->truth, i, "json"));
    }
    reebtool::note(out + ": " + std::to_string(opts->frames) + " frames of " + opts->kind + ", " +
                   std::to_string(frames[0].mesh.n_vertices()) + " vertices, " +
                   std::to_string(frames[0].mesh.n_faces()) + " faces each");
    return 0;
  };
});
