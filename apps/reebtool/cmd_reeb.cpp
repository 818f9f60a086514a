// reebtool reeb MESH [--json] [-o graph.json]: the enhanced Reeb graph of the
// Morse function of thesis Algorithm 2 (nodes, arcs, charts, loops).
#include <cmath>
#include <iostream>
#include <memory>
#include <sstream>

#include "command.h"
#include "common.h"
#include "reeb/mesh/attributes.h"
#include "reeb/mesh/cap.h"
#include "reeb/mesh/errors.h"
#include "reeb/mesh/io.h"
#include "reeb/morse/morse.h"
#include "reeb/reebgraph/reeb_graph.h"

namespace {

struct Options {
  std::string mesh;
  std::string output;
  bool json = false;
  double epsilon = 0.05;
  double persistence = reeb::morse::MorseParams{}.persistence;
  std::string geodesic = "fmm";
};

reebtool::Runner setup(CLI::App& sub) {
  auto opts = std::make_shared<Options>();
  sub.add_option("mesh", opts->mesh, "Input mesh (off obj ply stl om)")->required();
  sub.add_flag("--json", opts->json, "Print the graph as JSON on stdout");
  sub.add_option("-o,--output", opts->output, "Write the graph as JSON to this file");
  sub.add_option("--epsilon", opts->epsilon, "Normalized radius of the F1/F2 intersection (eq. 5.5)")
      ->check(CLI::Range(1e-9, 1.0))
      ->capture_default_str();
  sub.add_option("--persistence", opts->persistence,
                 "Persistence threshold tau (fraction of the diameter) on the extrema of f1, f2; 0 = thesis")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  sub.add_option("--geodesic", opts->geodesic, "Geodesic method: dijkstra or fmm")
      ->check(CLI::IsMember({"dijkstra", "fmm"}))
      ->capture_default_str();
  return [opts] {
    using reebtool::json;
    using namespace reeb::reebgraph;
    reeb::LoadReport report;
    reeb::Mesh mesh = reeb::load_mesh(opts->mesh, &report);
    const std::size_t original_vertices = mesh.n_vertices();
    bool open = false;
    for (auto h : mesh.halfedges())
      if (mesh.is_boundary(h)) {
        open = true;
        break;
      }
    int loops_capped = 0;
    if (open) {
      loops_capped = reeb::cap_boundaries(mesh).loops_capped;
      reebtool::note(opts->mesh + ": open mesh, " + std::to_string(loops_capped) +
                     " boundary loops capped for the analysis");
    }
    reeb::morse::MorseParams mp;
    mp.epsilon = opts->epsilon;
    mp.persistence = opts->persistence;
    mp.method = opts->geodesic == "dijkstra" ? reeb::geodesics::Method::dijkstra
                                             : reeb::geodesics::Method::fast_marching;
    mp.progress = reebtool::make_progress();
    const reeb::morse::MorseResult morse = reeb::morse::compute_morse_function(mesh, mp);
    ReebParams rp;
    rp.progress = mp.progress;
    const ReebGraph g = compute_reeb_graph(mesh, morse.f, rp);
    reebtool::end_progress();

    // Results are reported on the original vertices: a node at a cap centre is
    // reported at its original neighbour with the closest f (flag "cap").
    std::vector<int> orig(mesh.n_vertices());
    for (std::size_t v = 0; v < orig.size(); ++v) orig[v] = static_cast<int>(v);
    if (reeb::has(mesh, reeb::attr::original_vertex)) {
      auto ov = reeb::require(mesh, reeb::attr::original_vertex);
      for (auto v : mesh.vertices()) orig[v.idx()] = ov[v];
    }
    auto reported = [&](int v) {
      if (orig[v] >= 0) return v;
      int best = v;
      double best_d = INFINITY;
      for (auto n : mesh.vv_range(reeb::VertexHandle(v)))
        if (orig[n.idx()] >= 0 && std::abs(morse.f[n.idx()] - morse.f[v]) < best_d) {
          best_d = std::abs(morse.f[n.idx()] - morse.f[v]);
          best = n.idx();
        }
      return best;
    };

    int minima = 0, maxima = 0, saddles = 0, splits = 0, merges = 0;
    json nodes = json::array();
    for (const auto& n : g.nodes) {
      minima += n.type == NodeType::minimum;
      maxima += n.type == NodeType::maximum;
      splits += n.type == NodeType::split_saddle;
      merges += n.type == NodeType::merge_saddle;
      const int rv = reported(n.vertex);
      json arcs = json::array();
      for (int a : n.arcs) arcs.push_back(a);
      nodes.push_back({{"id", n.id},
                       {"vertex", orig[rv]},
                       {"type", to_string(n.type)},
                       {"f", n.f},
                       {"position", reebtool::to_json(mesh.point(reeb::VertexHandle(rv)))},
                       {"component", n.component},
                       {"arcs", arcs},
                       {"cap", orig[n.vertex] < 0}});
    }
    saddles = splits + merges;
    int disks = 0, annuli = 0;
    json arcs = json::array();
    for (const auto& a : g.arcs) {
      int count = 0;
      for (int v : a.vertices) count += orig[v] >= 0;
      (a.chart == ChartType::disk ? disks : annuli) += 1;
      arcs.push_back({{"id", a.id},
                      {"from", a.from},
                      {"to", a.to},
                      {"vertex_count", count},
                      {"chart", to_string(a.chart)}});
    }
    json out;
    out["mesh"] = opts->mesh;
    out["vertices"] = original_vertices;
    out["capped_loops"] = loops_capped;
    out["nodes"] = nodes;
    out["arcs"] = arcs;
    out["components"] = g.components;
    out["loops"] = g.loops();
    out["critical"] = {{"minima", minima}, {"maxima", maxima}, {"saddles", saddles}};
    out["saddle_types"] = {{"split", splits}, {"merge", merges}};
    out["charts"] = {{"disk", disks}, {"annulus", annuli}};

    if (!opts->output.empty()) reebtool::write_json(out, opts->output);
    if (opts->json) {
      reebtool::write_json(out, "-");
    } else {
      std::ostringstream o;
      o << opts->mesh << ": Reeb graph of " << original_vertices << " vertices\n";
      o << "  nodes " << g.nodes.size() << " (minima " << minima << ", maxima " << maxima << ", split saddles "
        << splits << ", merge saddles " << merges << ")\n";
      o << "  arcs " << g.arcs.size() << " (disk charts " << disks << ", annulus charts " << annuli << ")\n";
      o << "  components " << g.components << ", loops " << g.loops() << "\n";
      std::cout << o.str();
    }
    return 0;
  };
}

}  // namespace

REEBTOOL_COMMAND("reeb", "Enhanced Reeb graph of the Morse function (nodes, arcs, charts, loops)", setup);
