// reebtool info MESH [--json]: what the loader saw and repaired, and the
// validation report (counts, components, boundary loops, Euler, genus).
#include <cstdio>
#include <iostream>
#include <sstream>

#include "command.h"
#include "common.h"
#include "reeb/mesh/io.h"
#include "reeb/mesh/validate.h"

namespace {

struct InfoOptions {
  std::string mesh;
  bool json = false;
  bool no_repair = false;
  bool split_nonmanifold = false;
};

reebtool::json info_json(const reeb::LoadReport& lr, const reeb::ValidationReport& vr) {
  using reebtool::json;
  json comps = json::array();
  for (const auto& c : vr.component_details)
    comps.push_back({{"vertices", c.vertices},
                     {"faces", c.faces},
                     {"edges", c.edges},
                     {"boundary_loops", c.boundary_loops},
                     {"boundary_loop_edges", c.boundary_loop_edges},
                     {"euler", c.euler},
                     {"genus", c.genus},
                     {"closed", c.closed},
                     {"manifold", c.manifold}});
  std::vector<int> loop_edges;
  for (const auto& c : vr.component_details)
    loop_edges.insert(loop_edges.end(), c.boundary_loop_edges.begin(), c.boundary_loop_edges.end());
  return json{{"file", lr.path},
              {"format", lr.format},
              {"vertices", vr.vertices},
              {"faces", vr.faces},
              {"edges", vr.edges},
              {"components", vr.components},
              {"boundary_loops", vr.boundary_loops},
              {"boundary_loop_edges", loop_edges},
              {"euler", vr.euler},
              {"genus", vr.genus},
              {"closed", vr.closed},
              {"manifold", vr.manifold},
              {"orientable", vr.orientable},
              {"degenerate_faces", vr.degenerate_faces},
              {"isolated_vertices", vr.isolated_vertices},
              {"nonmanifold_vertices", vr.nonmanifold_vertices},
              {"declared_vertices", lr.declared_vertices},
              {"declared_faces", lr.declared_faces},
              {"dropped_faces", lr.dropped_faces},
              {"drop_reasons", lr.drop_reasons},
              {"repairs", lr.repairs},
              {"bbox", {{"min", reebtool::to_json(vr.bbox_min)},
                        {"max", reebtool::to_json(vr.bbox_max)},
                        {"diagonal", vr.bbox_diagonal}}},
              {"component_details", comps}};
}

std::string yes_no(bool b) { return b ? "yes" : "no"; }

std::string vec_str(const reeb::Vec3& p) {
  char buf[128];
  std::snprintf(buf, sizeof buf, "(%.6g, %.6g, %.6g)", p[0], p[1], p[2]);
  return buf;
}

void print_summary(const reeb::LoadReport& lr, const reeb::ValidationReport& vr) {
  std::ostringstream o;
  o << lr.path << " (" << lr.format << ")\n";
  o << "  vertices " << vr.vertices << ", faces " << vr.faces << ", edges " << vr.edges << "\n";
  o << "  components " << vr.components << ", boundary loops " << vr.boundary_loops << ", euler " << vr.euler
    << ", genus " << vr.genus << "\n";
  o << "  closed " << yes_no(vr.closed) << ", manifold " << yes_no(vr.manifold) << ", orientable "
    << yes_no(vr.orientable) << ", degenerate (zero-area) faces " << vr.degenerate_faces << "\n";
  o << "  bounding box " << vec_str(vr.bbox_min) << " - " << vec_str(vr.bbox_max) << ", diagonal "
    << vr.bbox_diagonal << "\n";
  o << "  file declares " << lr.declared_vertices << " vertices, " << lr.declared_faces << " faces; dropped faces "
    << lr.dropped_faces << "\n";
  for (const auto& d : lr.drop_reasons) o << "    dropped: " << d << "\n";
  if (lr.repairs.empty()) o << "  repairs: none\n";
  for (const auto& r : lr.repairs) o << "  repair: " << r << "\n";
  const std::size_t shown = std::min<std::size_t>(vr.component_details.size(), 20);
  for (std::size_t i = 0; i < shown; ++i) {
    const auto& c = vr.component_details[i];
    o << "  component " << i << ": " << c.vertices << " vertices, " << c.faces << " faces, " << c.boundary_loops
      << " boundary loops";
    if (!c.boundary_loop_edges.empty()) {
      o << " (edges:";
      for (int e : c.boundary_loop_edges) o << ' ' << e;
      o << ")";
    }
    o << ", euler " << c.euler << ", genus " << c.genus << "\n";
  }
  if (shown < vr.component_details.size())
    o << "  ... " << (vr.component_details.size() - shown) << " more components (see --json)\n";
  std::cout << o.str();
}

}  // namespace

REEBTOOL_COMMAND("info", "Load a mesh, repair what keeps the shape, and report its topology",
                 [](CLI::App& sub) -> reebtool::Runner {
                   auto opts = std::make_shared<InfoOptions>();
                   sub.add_option("mesh", opts->mesh, "Input mesh (.off .obj .ply .stl .om)")->required();
                   sub.add_flag("--json", opts->json, "Print one JSON object on stdout");
                   sub.add_flag("--no-repair", opts->no_repair,
                                "Reject files that need a repair instead of repairing them");
                   sub.add_flag("--split-nonmanifold", opts->split_nonmanifold,
                                "Split bow-tie vertices (one vertex per fan) instead of rejecting the file");
                   return [opts] {
                     reeb::LoadParams lp;
                     lp.repair = !opts->no_repair;
                     lp.split_nonmanifold_vertices = opts->split_nonmanifold;
                     reeb::LoadReport lr;
                     reeb::Mesh mesh = reeb::load_mesh(opts->mesh, &lr, lp);
                     const reeb::ValidationReport vr = reeb::validate_mesh(mesh);
                     if (opts->json)
                       reebtool::write_json(info_json(lr, vr), "-");
                     else
                       print_summary(lr, vr);
                     return 0;
                   };
                 });
