// reebtool features: feature vertices (thesis eq. 5.5), diameter and the
// critical points of the Morse function f (Algorithm 1).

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

namespace {

struct Options {
  std::string mesh;
  bool json = false;
  double epsilon = 0.05;
  double persistence = reeb::morse::MorseParams{}.persistence;
  std::string geodesic = "fmm";
};

// The analysed (capped) mesh reports on original vertices only: a cap vertex
// is replaced by its original neighbour with the largest f_I (the side
// nearest to the feature). Returns a vertex of the analysed mesh.
int kept_vertex(reeb::Mesh& m, int v, const std::vector<double>& f_initial) {
  if (!reeb::has(m, reeb::attr::original_vertex)) return v;
  auto orig = reeb::require(m, reeb::attr::original_vertex);
  const reeb::VertexHandle vh(v);
  if (orig[vh] >= 0) return v;
  int best = v;
  double best_f = -1;
  for (auto n : m.vv_range(vh))
    if (orig[n] >= 0 && f_initial[n.idx()] > best_f) {
      best_f = f_initial[n.idx()];
      best = n.idx();
    }
  return best;
}

// Index in the input file of a vertex of the analysed mesh.
int original_index(reeb::Mesh& m, int v) {
  if (!reeb::has(m, reeb::attr::original_vertex)) return v;
  return reeb::require(m, reeb::attr::original_vertex)[reeb::VertexHandle(v)];
}

reebtool::Runner setup(CLI::App& sub) {
  auto opts = std::make_shared<Options>();
  sub.add_option("mesh", opts->mesh, "Input mesh (off obj ply stl om)")->required();
  sub.add_flag("--json", opts->json, "Print the result as JSON on stdout");
  sub.add_option("--epsilon", opts->epsilon, "Normalized radius of the F1/F2 intersection (eq. 5.5)")
      ->check(CLI::Range(1e-9, 1.0))->capture_default_str();
  sub.add_option("--geodesic", opts->geodesic, "Geodesic method: dijkstra or fmm")
      ->check(CLI::IsMember({"dijkstra", "fmm"}))->capture_default_str();
  sub.add_option("--persistence", opts->persistence,
                 "Persistence threshold tau (fraction of the diameter) on the extrema of f1, f2; 0 = thesis")
      ->check(CLI::Range(0.0, 1.0))->capture_default_str();
  return [opts] {
    reeb::LoadReport report;
    reeb::Mesh mesh = reeb::load_mesh(opts->mesh, &report);
    const std::size_t original_vertices = mesh.n_vertices();
    bool capped = false;
    for (auto h : mesh.halfedges())
      if (mesh.is_boundary(h)) {
        capped = true;
        break;
      }
    if (capped) {
      reeb::cap_boundaries(mesh);
      reebtool::note(opts->mesh + ": open mesh, boundary loops capped for the analysis");
    }
    reeb::morse::MorseParams params;
    params.epsilon = opts->epsilon;
    params.persistence = opts->persistence;
    params.method = opts->geodesic == "dijkstra" ? reeb::geodesics::Method::dijkstra
                                                 : reeb::geodesics::Method::fast_marching;
    params.progress = reebtool::make_progress();
    const reeb::morse::MorseResult r = reeb::morse::compute_morse_function(mesh, params);
    reebtool::end_progress();

    using reebtool::json;
    auto to_original = [&](int v) { return original_index(mesh, kept_vertex(mesh, v, r.f_initial)); };
    json out;
    out["mesh"] = opts->mesh;
    out["vertices"] = original_vertices;
    out["epsilon"] = opts->epsilon;
    out["persistence"] = opts->persistence;
    out["geodesic"] = opts->geodesic;
    out["capped"] = capped;
    json features = json::array();
    std::vector<char> reported(original_vertices, 0);
    for (auto f : r.features) {
      const int k = kept_vertex(mesh, f.idx(), r.f_initial);
      const int o = original_index(mesh, k);
      if (o < 0 || reported[o]) continue;  // two features on one cap: reported once
      reported[o] = 1;
      features.push_back({{"vertex", o}, {"position", reebtool::to_json(mesh.point(reeb::VertexHandle(k)))}});
    }
    out["features"] = features;
    // The largest component's diameter is the headline; every component is listed.
    std::size_t largest = 0;
    json comps = json::array();
    for (std::size_t c = 0; c < r.components.size(); ++c) {
      const auto& cm = r.components[c];
      if (cm.diameter.length > r.components[largest].diameter.length) largest = c;
      json fs = json::array();
      for (int f : cm.features) fs.push_back(to_original(f));
      comps.push_back({{"vertices", cm.diameter.vertices.size()},
                       {"diameter", cm.diameter.length},
                       {"diameter_endpoints",
                        {to_original(cm.diameter.v1), to_original(cm.diameter.v2)}},
                       {"features", fs},
                       {"minimum", to_original(cm.minimum)},
                       {"f1_extrema", cm.f1_extrema},
                       {"f1_kept", cm.f1_kept},
                       {"f2_extrema", cm.f2_extrema},
                       {"f2_kept", cm.f2_kept}});
    }
    const auto& big = r.components[largest].diameter;
    out["diameter"] = big.length;
    out["diameter_endpoints"] = {to_original(big.v1), to_original(big.v2)};
    out["components"] = comps;
    out["critical"] = {{"minima", r.critical.minima}, {"maxima", r.critical.maxima}, {"saddles", r.critical.saddles}};
    if (opts->json) {
      reebtool::write_json(out, "-");
    } else {
      std::cout << opts->mesh << ": " << features.size() << " feature vertices, diameter " << big.length << " ("
                << r.components.size() << " component" << (r.components.size() == 1 ? "" : "s") << ")\n";
      for (const auto& f : features)
        std::cout << "  feature " << f["vertex"] << " at " << f["position"].dump() << "\n";
      std::cout << "critical points of f: " << r.critical.minima << " minima, " << r.critical.saddles
                << " saddles (with multiplicity), " << r.critical.maxima << " maxima\n";
    }
    return 0;
  };
}

}  // namespace

REEBTOOL_COMMAND("features", "Feature vertices, diameter and critical points of the Morse function", setup);
