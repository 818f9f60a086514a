#include "reeb/shapes/shapes.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numeric>

#include "polygonize.h"
#include "reeb/mesh/attributes.h"
#include "reeb/mesh/errors.h"
#include "rig.h"

namespace reeb::shapes {

using namespace detail;

namespace {

const char* const kKindNames[] = {"sphere", "ellipsoid", "torus", "genus", "star", "hand", "humanoid", "quadruped", "centaur"};
constexpr int kKindCount = static_cast<int>(sizeof(kKindNames) / sizeof(kKindNames[0]));
constexpr int kMaxResolution = 3000;
constexpr int kMinResolution = 6;  // below this even a sphere is a crude polyhedron

void check_params(const ShapeParams& p) {
  if (p.kind == Kind::star && (p.arms < 2 || p.arms > 12))
    throw InvalidInputError("shapes: star needs 2..12 arms, got " + std::to_string(p.arms));
  if (p.kind == Kind::genus && (p.genus < 0 || p.genus > 32))
    throw InvalidInputError("shapes: genus must be in 0..32, got " + std::to_string(p.genus));
  if (!std::isfinite(p.noise) || p.noise < 0 || p.noise > 0.1)
    throw InvalidInputError("shapes: noise must be a fraction of the bbox diagonal in [0, 0.1]");
  if (!std::isfinite(p.max_bend_deg) || p.max_bend_deg < 0 || p.max_bend_deg > 90)
    throw InvalidInputError("shapes: max_bend_deg must be in [0, 90]");
  if (p.resolution < 0 || p.resolution > kMaxResolution)
    throw InvalidInputError("shapes: resolution must be in 0.." + std::to_string(kMaxResolution) + ", got " +
                            std::to_string(p.resolution));
}

int resolution_of(const ShapeParams& p, const Rig& rig) {
  int min_res = std::max(kMinResolution, static_cast<int>(std::ceil(rig.extent / rig.h_max)));
  if (p.resolution == 0) return std::max(min_res, default_resolution(p.kind));
  if (p.resolution < min_res)
    throw InvalidInputError("shapes: resolution " + std::to_string(p.resolution) + " is too low for " + rig.kind +
                            " (minimum " + std::to_string(min_res) + ": thinner parts or gaps would be lost)");
  return p.resolution;
}

/// Builds the OpenMesh mesh; OpenMesh refuses faces at non-manifold edges or
/// vertices, which must not happen here.
void build_mesh(const PolygonizeResult& poly, Mesh& mesh) {
  mesh.clear();
  mesh.reserve(poly.vertices.size(), poly.vertices.size() + poly.faces.size(), poly.faces.size());
  for (const Vec3& p : poly.vertices) mesh.add_vertex(p);
  for (const auto& f : poly.faces) {
    FaceHandle fh = mesh.add_face(VertexHandle(f[0]), VertexHandle(f[1]), VertexHandle(f[2]));
    if (!fh.is_valid()) throw ComputationError("shapes: polygonisation produced a non-manifold face (bug)");
  }
}

/// The three edge-neighbours of every face (-1 across a boundary), copied
/// out of OpenMesh once so that the sweeps below run on a flat array.
std::vector<std::array<int, 3>> face_neighbours(const Mesh& mesh) {
  std::vector<std::array<int, 3>> adj(mesh.n_faces());
  for (auto fh : mesh.faces()) {
    int k = 0;
    for (auto h : mesh.fh_range(fh)) {
      auto g = mesh.opposite_face_handle(h);
      adj[fh.idx()][k++] = g.is_valid() ? g.idx() : -1;
    }
  }
  return adj;
}

/// Throws ComputationError unless the mesh is closed, has one component and the genus `genus`.
void verify_topology(const Mesh& mesh, const std::vector<std::array<int, 3>>& adj, int genus,
                     const std::string& kind) {
  for (auto vh : mesh.vertices())
    if (mesh.is_boundary(vh) || mesh.is_isolated(vh))
      throw ComputationError("shapes: " + kind + " mesh is not closed (bug)");
  std::vector<int> seen(mesh.n_faces(), 0);
  std::vector<int> stack;
  int components = 0;
  for (std::size_t f0 = 0; f0 < mesh.n_faces(); ++f0) {
    if (seen[f0]) continue;
    ++components;
    seen[f0] = 1;
    stack.push_back(static_cast<int>(f0));
    while (!stack.empty()) {
      int f = stack.back();
      stack.pop_back();
      for (int g : adj[f])
        if (g >= 0 && !seen[g]) {
          seen[g] = 1;
          stack.push_back(g);
        }
    }
  }
  long chi = static_cast<long>(mesh.n_vertices()) - static_cast<long>(mesh.n_edges()) +
             static_cast<long>(mesh.n_faces());
  if (components != 1 || chi != 2 - 2 * genus)
    throw ComputationError("shapes: " + kind + " mesh has " + std::to_string(components) +
                           " components and Euler characteristic " + std::to_string(chi) + ", expected 1 and " +
                           std::to_string(2 - 2 * genus) + " (resolution too low for this pose?)");
}

/// Makes every part label one edge-connected patch: islands (all but the
/// largest component of a label) join the largest neighbouring main patch.
void make_parts_contiguous(const std::vector<std::array<int, 3>>& adj, std::vector<int>& label) {
  const int nf = static_cast<int>(adj.size());
  std::vector<int> comp(nf), stack;
  for (int pass = 0; pass < 1000; ++pass) {
    std::fill(comp.begin(), comp.end(), -1);
    std::vector<int> comp_label, comp_size, comp_first;
    for (int f0 = 0; f0 < nf; ++f0) {
      if (comp[f0] >= 0) continue;
      int c = static_cast<int>(comp_size.size());
      comp_label.push_back(label[f0]);
      comp_size.push_back(0);
      comp_first.push_back(f0);
      comp[f0] = c;
      stack.push_back(f0);
      while (!stack.empty()) {
        int f = stack.back();
        stack.pop_back();
        ++comp_size[c];
        for (int g : adj[f])
          if (g >= 0 && comp[g] < 0 && label[g] == label[f]) {
            comp[g] = c;
            stack.push_back(g);
          }
      }
    }
    // main component per label: largest, ties to the first found
    std::vector<int> main_of;
    for (std::size_t c = 0; c < comp_size.size(); ++c) {
      int l = comp_label[c];
      if (l >= static_cast<int>(main_of.size())) main_of.resize(l + 1, -1);
      if (main_of[l] < 0 || comp_size[c] > comp_size[main_of[l]]) main_of[l] = static_cast<int>(c);
    }
    std::vector<char> is_main(comp_size.size(), 0);
    for (int c : main_of)
      if (c >= 0) is_main[c] = 1;
    if (std::all_of(is_main.begin(), is_main.end(), [](char m) { return m != 0; })) return;
    // each island: count neighbouring main-patch labels by shared edges
    std::vector<std::vector<std::pair<int, int>>> votes(comp_size.size());
    for (int f = 0; f < nf; ++f) {
      if (is_main[comp[f]]) continue;
      for (int g : adj[f]) {
        if (g < 0 || !is_main[comp[g]]) continue;
        auto& v = votes[comp[f]];
        auto it = std::find_if(v.begin(), v.end(), [&](const auto& e) { return e.first == label[g]; });
        if (it == v.end()) v.push_back({label[g], 1});
        else ++it->second;
      }
    }
    std::vector<int> new_label(comp_size.size(), -1);
    for (std::size_t c = 0; c < comp_size.size(); ++c) {
      if (is_main[c] || votes[c].empty()) continue;
      auto best = votes[c][0];
      for (const auto& e : votes[c])
        if (e.second > best.second || (e.second == best.second && e.first < best.first)) best = e;
      new_label[c] = best.first;
    }
    for (int f = 0; f < nf; ++f)
      if (new_label[comp[f]] >= 0) label[f] = new_label[comp[f]];
  }
  throw ComputationError("shapes: part labels did not settle (bug)");
}

std::vector<Vec3> noise_offsets(std::size_t n, double amplitude, std::uint64_t seed) {
  std::vector<Vec3> out(n, Vec3(0, 0, 0));
  if (amplitude <= 0) return out;
  Rng rng(seed ^ 0x6a09e667f3bcc908ULL);
  for (auto& o : out)
    for (int a = 0; a < 3; ++a) o[a] = amplitude * rng.uniform(-1.0, 1.0);
  return out;
}

double bbox_diagonal(const std::vector<Vec3>& pts) {
  Vec3 lo(1e300, 1e300, 1e300), hi(-1e300, -1e300, -1e300);
  for (const Vec3& p : pts) {
    lo.minimize(p);
    hi.maximize(p);
  }
  return (hi - lo).norm();
}

void prim_bounds(const std::vector<Prim>& prims, Vec3& lo, Vec3& hi) {
  lo = Vec3(1e300, 1e300, 1e300);
  hi = Vec3(-1e300, -1e300, -1e300);
  for (const Prim& p : prims) {
    Vec3 a(0, 0, 0), b(0, 0, 0);
    p.bounds(a, b);
    lo.minimize(a);
    hi.maximize(b);
  }
}

GroundTruth make_truth(const Rig& rig, const std::vector<Rigid>& xf, const std::vector<int>& face_part) {
  GroundTruth t;
  t.kind = rig.kind;
  t.genus = rig.genus;
  std::vector<Vec3> joints = posed_joints(rig, xf);
  for (std::size_t j = 0; j < rig.joints.size(); ++j) {
    t.joints.push_back({rig.joints[j].name, rig.joints[j].parent, joints[j]});
    if (rig.joints[j].parent >= 0) t.bones.push_back({rig.joints[j].parent, static_cast<int>(j)});
  }
  for (const TipDef& tip : rig.tips) {
    t.tips.push_back(xf[rig.parts[tip.part].joint].apply(tip.rest));
    t.tip_names.push_back(tip.name);
  }
  for (const PartDef& p : rig.parts) {
    t.part_names.push_back(p.name);
    t.part_joint.push_back(p.joint);
  }
  t.face_part = face_part;
  return t;
}

/// Polygonises the posed rig and returns the verified mesh with its labels.
void mesh_rig(const Rig& rig, const std::vector<Prim>& prims, int resolution, Mesh& mesh, std::vector<int>& face_part,
              const ProgressCallback& progress) {
  Vec3 lo(0, 0, 0), hi(0, 0, 0);
  prim_bounds(prims, lo, hi);
  double h = rig.extent / resolution;
  PolygonizeResult poly = polygonize(prims, rig.blend, lo, hi, h, progress);
  report_progress(progress, "build mesh", 0.0);
  build_mesh(poly, mesh);
  poly.vertices = {};
  poly.faces = {};
  std::vector<std::array<int, 3>> adj = face_neighbours(mesh);
  verify_topology(mesh, adj, rig.genus, rig.kind);
  face_part = std::move(poly.face_part);
  make_parts_contiguous(adj, face_part);
  report_progress(progress, "build mesh", 1.0);
}

void publish_parts(Mesh& mesh, const std::vector<int>& face_part) {
  auto prop = publish(mesh, attr::shape_part);
  for (auto fh : mesh.faces()) prop[fh] = face_part[fh.idx()];
}

}  // namespace

Kind parse_kind(const std::string& name) {
  for (int i = 0; i < kKindCount; ++i)
    if (name == kKindNames[i]) return static_cast<Kind>(i);
  std::string all;
  for (const char* n : kKindNames) all += (all.empty() ? "" : ", ") + std::string(n);
  throw InvalidInputError("unknown shape kind '" + name + "' (expected one of: " + all + ")");
}

std::string kind_name(Kind kind) {
  int i = static_cast<int>(kind);
  if (i < 0 || i >= kKindCount) throw InvalidInputError("shapes: invalid Kind value");
  return kKindNames[i];
}

std::vector<Kind> all_kinds() {
  std::vector<Kind> out;
  for (int i = 0; i < kKindCount; ++i) out.push_back(static_cast<Kind>(i));
  return out;
}

int default_resolution(Kind kind) {
  switch (kind) {
    case Kind::sphere:
    case Kind::ellipsoid:
    case Kind::torus: return 64;
    case Kind::genus: return 96;
    case Kind::star: return 112;
    case Kind::hand: return 144;
    case Kind::humanoid: return 128;
    case Kind::quadruped: return 128;
    case Kind::centaur: return 128;
  }
  return 64;
}

int min_resolution(const ShapeParams& params) {
  check_params(params);
  Rig rig = build_rig(params);
  return std::max(kMinResolution, static_cast<int>(std::ceil(rig.extent / rig.h_max)));
}

Shape generate_shape(const ShapeParams& params) {
  check_params(params);
  Rig rig = build_rig(params);
  int resolution = resolution_of(params, rig);
  Pose pose = choose_pose(rig, params, false, params.random_pose.value_or(0));
  std::vector<Rigid> xf = joint_transforms(rig, pose, 1.0);
  std::vector<Prim> prims = posed_prims(rig, xf);
  Shape shape;
  std::vector<int> face_part;
  mesh_rig(rig, prims, resolution, shape.mesh, face_part, params.progress);
  if (params.noise > 0) {
    std::vector<Vec3> pts(shape.mesh.n_vertices());
    for (auto vh : shape.mesh.vertices()) pts[vh.idx()] = shape.mesh.point(vh);
    auto offsets = noise_offsets(pts.size(), params.noise * bbox_diagonal(pts), params.seed);
    for (auto vh : shape.mesh.vertices()) shape.mesh.point(vh) += offsets[vh.idx()];
  }
  publish_parts(shape.mesh, face_part);
  shape.truth = make_truth(rig, xf, face_part);
  return shape;
}

std::vector<Shape> generate_animation(const ShapeParams& params, int frames) {
  check_params(params);
  if (frames < 1 || frames > 100000)
    throw InvalidInputError("shapes: frames must be in 1..100000, got " + std::to_string(frames));
  Rig rig = build_rig(params);
  int resolution = resolution_of(params, rig);
  bool no_pose = !params.random_pose && params.pose.empty();
  Pose pose = choose_pose(rig, params, no_pose, params.random_pose.value_or(params.seed));
  // skinning never changes connectivity, so every frame keeps the rest topology
  std::vector<int> face_part;
  Mesh rest;
  mesh_rig(rig, rig.prims, resolution, rest, face_part, params.progress);
  const std::size_t nv = rest.n_vertices();
  std::vector<Vec3> rest_pts(nv);
  for (auto vh : rest.vertices()) rest_pts[vh.idx()] = rest.point(vh);

  // skinning weights: nearest part and its skeleton neighbours, by Euclidean distance (the
  // fall-off sigma is a length; the ellipsoids' Lipschitz bound would stretch it along their
  // long axes, e.g. the palm's weight reached ~3x sigma in the palm's plane)
  const int np = static_cast<int>(rig.parts.size());
  std::vector<std::vector<int>> neighbours(np);
  for (int a = 0; a < np; ++a)
    for (int b = 0; b < np; ++b) {
      if (a == b) continue;
      bool share = false;
      for (int j : rig.parts[a].touches)
        if (std::find(rig.parts[b].touches.begin(), rig.parts[b].touches.end(), j) != rig.parts[b].touches.end())
          share = true;
      if (share) neighbours[a].push_back(b);
    }
  const double sigma = 2.5 * rig.gap;
  std::vector<std::vector<std::pair<int, double>>> weights(nv);
  std::vector<double> dist(np);
  for (std::size_t v = 0; v < nv; ++v) {
    std::fill(dist.begin(), dist.end(), std::numeric_limits<double>::infinity());
    for (const Prim& p : rig.prims) dist[p.part] = std::min(dist[p.part], p.distance(rest_pts[v]));
    int best = static_cast<int>(std::min_element(dist.begin(), dist.end()) - dist.begin());
    double total = 1.0;
    weights[v].push_back({best, 1.0});
    for (int b : neighbours[best]) {
      double u = 1.0 - (dist[b] - dist[best]) / sigma;
      if (u <= 0) continue;
      double w = u * u;
      weights[v].push_back({b, w});
      total += w;
    }
    for (auto& e : weights[v]) e.second /= total;
  }
  std::vector<Vec3> offsets = noise_offsets(nv, params.noise * bbox_diagonal(rest_pts), params.seed);

  std::vector<Shape> out;
  out.reserve(frames);
  for (int i = 0; i < frames; ++i) {
    double t = frames == 1 ? 1.0 : static_cast<double>(i) / (frames - 1);
    std::vector<Rigid> xf = joint_transforms(rig, pose, t);
    Shape frame;
    frame.mesh = rest;  // same connectivity and face order
    for (std::size_t v = 0; v < nv; ++v) {
      Vec3 p(0, 0, 0);
      for (const auto& [part, w] : weights[v]) p += xf[rig.parts[part].joint].apply(rest_pts[v]) * w;
      frame.mesh.point(VertexHandle(static_cast<int>(v))) = p + offsets[v];
    }
    publish_parts(frame.mesh, face_part);
    frame.truth = make_truth(rig, xf, face_part);
    out.push_back(std::move(frame));
    report_progress(params.progress, "animate", static_cast<double>(i + 1) / frames);
  }
  return out;
}

}  // namespace reeb::shapes
