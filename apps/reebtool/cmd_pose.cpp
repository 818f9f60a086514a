// reebtool pose: pose editing by rotating skeleton joints (thesis §6.4).
#include <fstream>
#include <sstream>

#include "command.h"
#include "common.h"
#include "reeb/mesh/errors.h"
#include "reeb/mesh/io.h"
#include "reeb/skeleton/pose.h"

namespace {

using reebtool::json;
namespace sk = reeb::skeleton;

struct Options {
  std::string mesh;
  std::string skeleton;
  std::vector<std::string> rotate;
  std::string output;
  double blend = 0.0;
};

/// Reads the joints, bones and vertex_bone of a `reebtool skeleton` JSON file.
sk::ControlSkeleton read_skeleton(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw reeb::InvalidInputError(path + ": cannot open the skeleton file");
  json j;
  try {
    in >> j;
  } catch (const json::exception& e) {
    throw reeb::InvalidInputError(path + ": not valid JSON (" + e.what() + ")");
  }
  sk::ControlSkeleton s;
  try {
    for (const auto& jj : j.at("joints")) {
      sk::Joint jt;
      jt.id = jj.at("id").get<int>();
      jt.type = sk::parse_joint_type(jj.at("type").get<std::string>());
      jt.parent = jj.at("parent").get<int>();
      auto p = jj.at("position");
      if (!p.is_array() || p.size() != 3) throw reeb::InvalidInputError("a joint position is not [x, y, z]");
      jt.position = reeb::Vec3(p[0].get<double>(), p[1].get<double>(), p[2].get<double>());
      if (jt.id != static_cast<int>(s.joints.size()))
        throw reeb::InvalidInputError("joint ids must be 0, 1, 2, ... in order");
      s.joints.push_back(jt);
    }
    for (const auto& jb : j.at("bones")) {
      sk::Bone b;
      b.id = jb.at("id").get<int>();
      b.from = jb.at("from").get<int>();
      b.to = jb.at("to").get<int>();
      b.tree = jb.value("tree", true);
      if (b.id != static_cast<int>(s.bones.size())) throw reeb::InvalidInputError("bone ids must be 0, 1, 2, ... in order");
      s.bones.push_back(b);
    }
    s.vertex_bone = j.at("vertex_bone").get<std::vector<int>>();
  } catch (const json::exception& e) {
    throw reeb::InvalidInputError(path + ": not a reebtool skeleton (" + e.what() + ")");
  } catch (const reeb::InvalidInputError& e) {
    throw reeb::InvalidInputError(path + ": " + e.what());
  }
  return s;
}

/// "JOINT:AX,AY,AZ:DEGREES"
sk::JointRotation parse_rotation(const std::string& text) {
  auto bad = [&] {
    return reeb::InvalidInputError("--rotate '" + text + "': expected JOINT:AX,AY,AZ:DEGREES, e.g. 3:0,0,1:30");
  };
  auto c1 = text.find(':'), c2 = text.rfind(':');
  if (c1 == std::string::npos || c2 == c1) throw bad();
  sk::JointRotation r;
  try {
    std::size_t used = 0;
    std::string js = text.substr(0, c1), ds = text.substr(c2 + 1);
    r.joint = std::stoi(js, &used);
    if (used != js.size()) throw bad();
    r.degrees = std::stod(ds, &used);
    if (used != ds.size()) throw bad();
    std::string ax = text.substr(c1 + 1, c2 - c1 - 1);
    for (char& ch : ax)
      if (ch == ',') ch = ' ';
    std::istringstream is(ax);
    double x, y, z;
    std::string rest;
    if (!(is >> x >> y >> z) || (is >> rest)) throw bad();
    r.axis = reeb::Vec3(x, y, z);
  } catch (const std::logic_error&) {
    throw bad();
  }
  return r;
}

}  // namespace

REEBTOOL_COMMAND("pose", "pose a mesh by rotating joints of its control skeleton (thesis 6.4)",
                 [](CLI::App& sub) -> reebtool::Runner {
  auto o = std::make_shared<Options>();
  sub.add_option("mesh", o->mesh, "Input mesh (the one the skeleton was computed on)")->required();
  sub.add_option("--skeleton", o->skeleton, "Skeleton JSON written by 'reebtool skeleton -o'")->required();
  sub.add_option("--rotate", o->rotate,
                 "JOINT:AX,AY,AZ:DEGREES: rotate everything below JOINT about it (repeatable)")
      ->required();
  sub.add_option("--blend", o->blend, "Blend radius near joints, fraction of the bone length (0 = rigid, max 0.5)")
      ->capture_default_str();
  sub.add_option("-o,--output", o->output, "Posed mesh (same connectivity)")->required();
  return [o] {
    reeb::Mesh mesh = reeb::load_mesh(o->mesh);
    sk::ControlSkeleton s = read_skeleton(o->skeleton);
    if (s.vertex_bone.size() != mesh.n_vertices())
      throw reeb::InvalidInputError(o->skeleton + ": maps " + std::to_string(s.vertex_bone.size()) +
                                    " vertices but " + o->mesh + " has " + std::to_string(mesh.n_vertices()));
    std::vector<sk::JointRotation> rotations;
    for (const auto& r : o->rotate) rotations.push_back(parse_rotation(r));
    sk::PoseParams pp;
    pp.blend_radius = o->blend;
    reeb::Mesh posed = sk::pose_mesh(mesh, s, rotations, pp);
    reeb::save_mesh(posed, o->output);
    reebtool::note(o->output + ": posed " + std::to_string(mesh.n_vertices()) + " vertices with " +
                   std::to_string(rotations.size()) + " rotation(s)");
    return 0;
  };
});
