// Peer comparison program: CGAL's mean curvature flow skeleton and SDF
// segmentation, timed on the same meshes as reebtool. A separate program
// (CGAL is GPL): never linked into the reeb libraries.
//
//   cgal_peer skeleton MESH            -> one JSON line with timings
//   cgal_peer sdf MESH [--seg OUT.seg] [--clusters K] [--lambda L]
//
// Meshes are read with CGAL's own reader, so load time is CGAL's too.

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/IO/polygon_mesh_io.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/extract_mean_curvature_flow_skeleton.h>
#include <CGAL/mesh_segmentation.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <string>

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using SurfaceMesh = CGAL::Surface_mesh<Point>;
using Skeletonization = CGAL::Mean_curvature_flow_skeletonization<SurfaceMesh>;

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

std::string json_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out;
}

int usage() {
  std::cerr << "usage: cgal_peer skeleton MESH | cgal_peer sdf MESH [--seg OUT.seg] [--clusters K] [--lambda L]\n";
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) return usage();
  const std::string mode = argv[1], path = argv[2];
  std::string seg_out;
  std::size_t clusters = 5;
  double lambda = 0.26;
  for (int i = 3; i < argc; ++i) {
    std::string a = argv[i];
    if (a == "--seg" && i + 1 < argc) seg_out = argv[++i];
    else if (a == "--clusters" && i + 1 < argc) clusters = std::strtoul(argv[++i], nullptr, 10);
    else if (a == "--lambda" && i + 1 < argc) lambda = std::strtod(argv[++i], nullptr);
    else return usage();
  }

  auto t0 = std::chrono::steady_clock::now();
  SurfaceMesh mesh;
  if (!CGAL::Polygon_mesh_processing::IO::read_polygon_mesh(path, mesh) || mesh.number_of_faces() == 0) {
    std::cerr << "cgal_peer: " << path << ": cannot read mesh\n";
    return 1;
  }
  const double load_s = seconds_since(t0);

  std::cout << "{\"mesh\": \"" << json_escape(path) << "\", \"peer\": \"cgal-" << CGAL_VERSION_STR
            << "\", \"faces\": " << mesh.number_of_faces() << ", \"load_s\": " << load_s;
  if (mode == "skeleton") {
    Skeletonization::Skeleton skeleton;
    auto t1 = std::chrono::steady_clock::now();
    CGAL::extract_mean_curvature_flow_skeleton(mesh, skeleton);
    const double skel_s = seconds_since(t1);
    std::cout << ", \"skeleton_s\": " << skel_s << ", \"total_s\": " << load_s + skel_s
              << ", \"skeleton_vertices\": " << boost::num_vertices(skeleton)
              << ", \"skeleton_edges\": " << boost::num_edges(skeleton) << "}\n";
  } else if (mode == "sdf") {
    using FacetDouble = SurfaceMesh::Property_map<SurfaceMesh::Face_index, double>;
    using FacetId = SurfaceMesh::Property_map<SurfaceMesh::Face_index, std::size_t>;
    FacetDouble sdf = mesh.add_property_map<SurfaceMesh::Face_index, double>("f:sdf").first;
    FacetId seg = mesh.add_property_map<SurfaceMesh::Face_index, std::size_t>("f:seg").first;
    auto t1 = std::chrono::steady_clock::now();
    CGAL::sdf_values(mesh, sdf);
    const double sdf_s = seconds_since(t1);
    auto t2 = std::chrono::steady_clock::now();
    const std::size_t segments = CGAL::segmentation_from_sdf_values(mesh, sdf, seg, clusters, lambda);
    const double seg_s = seconds_since(t2);
    std::cout << ", \"sdf_s\": " << sdf_s << ", \"segmentation_s\": " << seg_s
              << ", \"total_s\": " << load_s + sdf_s + seg_s << ", \"segments\": " << segments << "}\n";
    if (!seg_out.empty()) {
      std::ofstream out(seg_out);
      for (auto f : mesh.faces()) out << seg[f] << '\n';
      if (!out) {
        std::cerr << "cgal_peer: " << seg_out << ": cannot write\n";
        return 1;
      }
    }
  } else {
    return usage();
  }
  return 0;
}
