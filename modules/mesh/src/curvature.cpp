#include "reeb/mesh/curvature.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <numeric>
#include <string>
#include <utility>

#include "reeb/mesh/attributes.h"
#include "reeb/mesh/errors.h"
#include "memory_util.h"

namespace reeb {
namespace {

/// v = n copies of x, reusing v's storage when it is large enough, else in
/// fresh huge-page memory (no 4 KiB page fault per 512 doubles).
template <class T, class A>
void fill(std::vector<T, A>& v, std::size_t n, const T& x) {
  if (v.capacity() >= n) v.assign(n, x);
  else detail::assign_huge(v, n, x);
}

struct FlatMesh {
  const Vec3* points = nullptr;  // the mesh's own contiguous point array
  std::size_t nv = 0;
  detail::BigVector<std::array<int, 3>> faces;
  detail::BigVector<std::pair<int, int>> edges;  // filled on demand (add_edges)
  detail::BigVector<char> boundary;
};

FlatMesh flatten(const Mesh& mesh) {
  FlatMesh m;
  m.nv = mesh.n_vertices();
  m.points = m.nv ? mesh.points() : nullptr;
  for (std::size_t v = 0; v < m.nv; ++v) {
    const Vec3& p = m.points[v];
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
      throw InvalidInputError("curvature: vertex " + std::to_string(v) + " has a non-finite coordinate");
  }
  detail::reserve_huge(m.faces, mesh.n_faces());
  for (auto f : mesh.faces()) {
    const HalfedgeHandle h0 = mesh.halfedge_handle(f), h1 = mesh.next_halfedge_handle(h0),
                         h2 = mesh.next_halfedge_handle(h1);
    if (mesh.next_halfedge_handle(h2) != h0)
      throw InvalidInputError("curvature: face " + std::to_string(f.idx()) + " is not a triangle");
    m.faces.push_back({mesh.to_vertex_handle(h0).idx(), mesh.to_vertex_handle(h1).idx(),
                       mesh.to_vertex_handle(h2).idx()});
  }
  fill(m.boundary, m.nv, char(0));
  for (auto v : mesh.vertices())
    if (mesh.is_boundary(v)) m.boundary[v.idx()] = 1;
  return m;
}

void add_edges(const Mesh& mesh, FlatMesh& m) {
  if (!m.edges.empty()) return;
  detail::reserve_huge(m.edges, mesh.n_edges());
  for (auto e : mesh.edges()) {
    auto h = mesh.halfedge_handle(e, 0);
    m.edges.emplace_back(mesh.from_vertex_handle(h).idx(), mesh.to_vertex_handle(h).idx());
  }
}

/// Corner angles of one triangle, robust to zero-length edges and zero area:
/// they always sum to pi (up to rounding).
struct Corner {
  double dot[3];    // dot product of the two edges leaving each corner
  double angle[3];
  double area2;     // twice the area
  double sq[3];     // squared length of the edge opposite each corner
};

Corner corner_data(const Vec3& a, const Vec3& b, const Vec3& c) {
  Corner r;
  const Vec3 ab = b - a, ac = c - a, bc = c - b;
  r.area2 = OpenMesh::cross(ab, ac).norm();
  r.dot[0] = OpenMesh::dot(ab, ac);
  r.dot[1] = -OpenMesh::dot(ab, bc);  // (a-b).(c-b)
  r.dot[2] = OpenMesh::dot(ac, bc);   // (a-c).(b-c)
  r.sq[0] = bc.sqrnorm();
  r.sq[1] = ac.sqrnorm();
  r.sq[2] = ab.sqrnorm();
  const int zero = (r.sq[0] == 0) + (r.sq[1] == 0) + (r.sq[2] == 0);
  if (zero >= 2) {  // all three points coincide
    r.angle[0] = r.angle[1] = r.angle[2] = M_PI / 3;
  } else if (zero == 1) {  // two points coincide: limit angles 0 (opposite), pi/2, pi/2
    for (int k = 0; k < 3; ++k) r.angle[k] = (r.sq[k] == 0) ? 0.0 : M_PI / 2;
  } else {
    for (int k = 0; k < 3; ++k) r.angle[k] = std::atan2(r.area2, r.dot[k]);
  }
  return r;
}

double clamped_cot(double dot, double area2, double max_cot) {
  double c;
  if (area2 > 0)
    c = dot / area2;
  else
    c = dot > 0 ? max_cot : (dot < 0 ? -max_cot : 0.0);
  return std::clamp(c, -max_cot, max_cot);
}

/// Connected components of the face graph through shared vertices (union-find).
detail::BigVector<int> vertex_components(const FlatMesh& m, int& count) {
  const int nv = static_cast<int>(m.nv);
  detail::BigVector<int> parent;
  detail::reserve_huge(parent, static_cast<std::size_t>(nv));
  parent.resize(static_cast<std::size_t>(nv));
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int x) {
    while (parent[x] != x) {
      parent[x] = parent[parent[x]];
      x = parent[x];
    }
    return x;
  };
  for (const auto& t : m.faces) {
    int r0 = find(t[0]);
    for (int k = 1; k < 3; ++k) {
      int r = find(t[k]);
      if (r != r0) parent[r] = r0;
    }
  }
  detail::BigVector<int> label, root_label;
  fill(label, static_cast<std::size_t>(nv), -1);
  fill(root_label, static_cast<std::size_t>(nv), -1);
  count = 0;
  for (int v = 0; v < nv; ++v) {
    int r = find(v);
    if (root_label[r] < 0) root_label[r] = count++;
    label[v] = root_label[r];
  }
  return label;
}

void check_params(const CurvatureParams& p) {
  if (p.smoothing_passes < 0)
    throw InvalidInputError("curvature: smoothing_passes must be >= 0 (got " + std::to_string(p.smoothing_passes) + ")");
  if (!(p.smoothing_weight > 0 && p.smoothing_weight <= 1))
    throw InvalidInputError("curvature: smoothing_weight must be in (0, 1] (got " + std::to_string(p.smoothing_weight) + ")");
  if (!(p.max_cotangent > 0) || !std::isfinite(p.max_cotangent))
    throw InvalidInputError("curvature: max_cotangent must be positive and finite");
}

std::vector<double> defects_of(const FlatMesh& m) {
  const std::size_t nv = m.nv;
  std::vector<double> angle_sum(nv, 0.0);
  std::vector<char> used(nv, 0);
  for (const auto& t : m.faces) {
    Corner c = corner_data(m.points[t[0]], m.points[t[1]], m.points[t[2]]);
    for (int k = 0; k < 3; ++k) {
      angle_sum[t[k]] += c.angle[k];
      used[t[k]] = 1;
    }
  }
  std::vector<double> d(nv, 0.0);
  for (std::size_t v = 0; v < nv; ++v)
    if (used[v]) d[v] = (m.boundary[v] ? M_PI : 2 * M_PI) - angle_sum[v];
  return d;
}

}  // namespace

namespace {

/// The work of curvature(); the vectors of `r` are reused when large enough.
/// `m` is flatten(mesh); `mesh` is read again only for its edges (connectivity),
/// when boundary or degenerate vertices are filled or H and K are smoothed.
void curvature_into(const Mesh& mesh, FlatMesh& m, const CurvatureParams& params, Curvature& r) {
  const std::size_t nv = m.nv;
  const double max_cot = params.max_cotangent;

  r.filled_vertices = 0;
  fill(r.mixed_area, nv, 0.0);
  detail::BigVector<Vec3> laplace, normal;
  fill(laplace, nv, Vec3(0, 0, 0));
  fill(normal, nv, Vec3(0, 0, 0));
  detail::BigVector<double> angle_sum;
  fill(angle_sum, nv, 0.0);
  detail::BigVector<char> used;
  fill(used, nv, char(0));

  // Origin for the enclosed-volume test (keeps the triple products well conditioned).
  Vec3 origin(0, 0, 0);
  for (std::size_t v = 0; v < nv; ++v) origin += m.points[v];
  if (nv) origin /= static_cast<double>(nv);
  int ncomp = 0;
  const detail::BigVector<int> comp = params.orient_outward ? vertex_components(m, ncomp) : detail::BigVector<int>();
  std::vector<double> volume(static_cast<std::size_t>(ncomp), 0.0);

  double total_area = 0;
  for (const auto& t : m.faces) {
    const Vec3 &a = m.points[t[0]], &b = m.points[t[1]], &c = m.points[t[2]];
    const Corner cd = corner_data(a, b, c);
    const Vec3 n = OpenMesh::cross(b - a, c - a);
    const double area = 0.5 * cd.area2;
    total_area += area;
    if (params.orient_outward) volume[comp[t[0]]] += OpenMesh::dot(a - origin, OpenMesh::cross(b - origin, c - origin));
    double cot[3];
    for (int k = 0; k < 3; ++k) cot[k] = clamped_cot(cd.dot[k], cd.area2, max_cot);
    for (int k = 0; k < 3; ++k) {
      const int i = t[k], j = t[(k + 1) % 3];  // edge (i, j) is opposite corner k + 2
      const Vec3 d = m.points[i] - m.points[j];
      laplace[i] += cot[(k + 2) % 3] * d;
      laplace[j] -= cot[(k + 2) % 3] * d;
      angle_sum[i] += cd.angle[k];
      normal[i] += n;
      used[i] = 1;
    }
    // Meyer et al. mixed area.
    if (area > 0) {
      const bool obtuse = cd.dot[0] < 0 || cd.dot[1] < 0 || cd.dot[2] < 0;
      for (int k = 0; k < 3; ++k) {
        double ak;
        if (!obtuse) {
          // Voronoi area at corner k: (|e_k1|^2 cot(angle k2) + |e_k2|^2 cot(angle k1)) / 8,
          // where e_k1 is the edge opposite corner k1 (it touches k).
          const int k1 = (k + 1) % 3, k2 = (k + 2) % 3;
          ak = (cd.sq[k1] * (cd.dot[k1] / cd.area2) + cd.sq[k2] * (cd.dot[k2] / cd.area2)) / 8;
        } else {
          ak = cd.dot[k] < 0 ? area / 2 : area / 4;
        }
        r.mixed_area[t[k]] += ak;
      }
    }
  }

  if (params.orient_outward)
    for (std::size_t v = 0; v < nv; ++v)
      if (volume[comp[v]] < 0) normal[v] = -normal[v];

  fill(r.mean, nv, 0.0);
  fill(r.gaussian, nv, 0.0);
  fill(r.angle_defect, nv, 0.0);
  const double mean_area = m.faces.empty() ? 0.0 : total_area / static_cast<double>(nv);
  const double area_floor = 1e-10 * mean_area;
  detail::BigVector<char> valid;
  fill(valid, nv, char(0));
  std::size_t invalid = 0;
  for (std::size_t v = 0; v < nv; ++v) {
    if (!used[v]) continue;
    ++invalid;
    r.angle_defect[v] = (m.boundary[v] ? M_PI : 2 * M_PI) - angle_sum[v];
    const double A = r.mixed_area[v];
    if (m.boundary[v] || !(A > area_floor)) continue;
    valid[v] = 1;
    --invalid;
    const double nn = normal[v].norm();
    const double proj = nn > 0 ? OpenMesh::dot(laplace[v], normal[v]) / nn : 0.0;
    const double h = params.project_on_normal ? proj : (proj < 0 ? -1.0 : 1.0) * laplace[v].norm();
    r.mean[v] = h / (4 * A);
    r.gaussian[v] = r.angle_defect[v] / A;
  }
  detail::BigVector<Vec3>().swap(laplace);
  detail::BigVector<Vec3>().swap(normal);
  detail::BigVector<double>().swap(angle_sum);

  // Invalid vertices (boundary, zero mixed area) take the mean of valid neighbours;
  // a few passes let the values cross small degenerate patches.
  detail::BigVector<double> sum_h, sum_k;
  if (invalid > 0 || params.smoothing_passes > 0) {
    add_edges(mesh, m);
    fill(sum_h, nv, 0.0);
    fill(sum_k, nv, 0.0);
  }
  detail::BigVector<int> cnt;
  if (invalid > 0) fill(cnt, nv, 0);
  for (int pass = 0; pass < 4 && invalid > 0; ++pass) {
    std::fill(sum_h.begin(), sum_h.end(), 0.0);
    std::fill(sum_k.begin(), sum_k.end(), 0.0);
    std::fill(cnt.begin(), cnt.end(), 0);
    bool pending = false;
    for (const auto& [i, j] : m.edges) {
      if (valid[i] && !valid[j]) {
        sum_h[j] += r.mean[i];
        sum_k[j] += r.gaussian[i];
        ++cnt[j];
      } else if (valid[j] && !valid[i]) {
        sum_h[i] += r.mean[j];
        sum_k[i] += r.gaussian[j];
        ++cnt[i];
      }
    }
    for (std::size_t v = 0; v < nv; ++v) {
      if (valid[v] || !used[v]) continue;
      if (cnt[v]) {
        r.mean[v] = sum_h[v] / cnt[v];
        r.gaussian[v] = sum_k[v] / cnt[v];
        valid[v] = 2;
        ++r.filled_vertices;
      } else {
        pending = true;
      }
    }
    if (!pending) break;
  }

  // Optional Laplacian smoothing of H and K (area-weighted neighbour means).
  if (params.smoothing_passes > 0) {
    detail::BigVector<double> wsum;
    std::vector<double> nh, nk;
    fill(wsum, nv, 0.0);
    fill(nh, nv, 0.0);
    fill(nk, nv, 0.0);
    const double w = params.smoothing_weight;
    for (int pass = 0; pass < params.smoothing_passes; ++pass) {
      std::fill(sum_h.begin(), sum_h.end(), 0.0);
      std::fill(sum_k.begin(), sum_k.end(), 0.0);
      std::fill(wsum.begin(), wsum.end(), 0.0);
      for (const auto& [i, j] : m.edges) {
        const double ai = std::max(r.mixed_area[i], area_floor), aj = std::max(r.mixed_area[j], area_floor);
        sum_h[i] += aj * r.mean[j];
        sum_k[i] += aj * r.gaussian[j];
        wsum[i] += aj;
        sum_h[j] += ai * r.mean[i];
        sum_k[j] += ai * r.gaussian[i];
        wsum[j] += ai;
      }
      for (std::size_t v = 0; v < nv; ++v) {
        if (wsum[v] > 0) {
          nh[v] = (1 - w) * r.mean[v] + w * sum_h[v] / wsum[v];
          nk[v] = (1 - w) * r.gaussian[v] + w * sum_k[v] / wsum[v];
        } else {
          nh[v] = r.mean[v];
          nk[v] = r.gaussian[v];
        }
      }
      r.mean.swap(nh);
      r.gaussian.swap(nk);
    }
  }

  fill(r.k1, nv, 0.0);
  fill(r.k2, nv, 0.0);
  fill(r.index, nv, 0.0);
  for (std::size_t v = 0; v < nv; ++v) {
    const double h = r.mean[v], k = r.gaussian[v];
    const double d = std::sqrt(std::max(h * h - k, 0.0));
    r.k1[v] = h + d;
    r.k2[v] = h - d;
    // atan2 gives the limits: +-pi/2 at umbilics (d = 0, H != 0), 0 when H = d = 0.
    r.index[v] = (2 / M_PI) * std::atan2(h, d);
  }
}

}  // namespace

Curvature curvature(const Mesh& mesh, const CurvatureParams& params) {
  check_params(params);
  FlatMesh m = flatten(mesh);
  Curvature r;
  curvature_into(mesh, m, params, r);
  return r;
}

namespace {

/// Publishes `values` (one per vertex, deleted ones included) as the persistent
/// property `a` by moving the array in. A new property is attached directly
/// (OpenMesh add_property would first allocate and zero-fill its own array of
/// #V doubles, faulting fresh 4 KiB pages; at 2M vertices six such arrays were
/// 24,000 page faults, most of the curvature stage's system time).
void publish_moved(Mesh& mesh, const VertexAttribute<double>& a, std::vector<double>& values) {
  OpenMesh::VPropHandleT<double> ph;
  if (!mesh.get_property_handle(ph, a.name)) {
    auto* p = new OpenMesh::PropertyT<double>(a.name, OpenMesh::get_type_name<double>());
    p->data_vector().swap(values);
    ph = OpenMesh::VPropHandleT<double>(static_cast<int>(mesh._add_vprop(p)));
  } else {
    mesh.property(ph).data_vector().swap(values);
  }
  mesh.property(ph).set_persistent(true);
}

void publish_all(Mesh& mesh, Curvature& c) {
  publish_moved(mesh, attr::mean_curvature, c.mean);
  publish_moved(mesh, attr::gaussian_curvature, c.gaussian);
  publish_moved(mesh, attr::mixed_area, c.mixed_area);
  publish_moved(mesh, attr::k1, c.k1);
  publish_moved(mesh, attr::k2, c.k2);
  publish_moved(mesh, attr::curvature_index, c.index);
}

}  // namespace

void compute_curvature(Mesh& mesh, const CurvatureParams& params) {
  // Everything is computed before anything is published: bad input leaves the mesh as it was.
  CurvatureJob job(mesh, params);
  job.run();
  job.publish(mesh);
}

struct CurvatureJob::State {
  const Mesh* mesh;
  CurvatureParams params;
  FlatMesh flat;
  Curvature result;
  bool done = false;
};

CurvatureJob::CurvatureJob(const Mesh& mesh, const CurvatureParams& params) {
  check_params(params);
  state_ = std::make_unique<State>(State{&mesh, params, flatten(mesh), {}, false});
}

CurvatureJob::~CurvatureJob() = default;

void CurvatureJob::run() {
  if (state_->done) return;
  curvature_into(*state_->mesh, state_->flat, state_->params, state_->result);
  state_->done = true;
}

void CurvatureJob::publish(Mesh& mesh) {
  if (&mesh != state_->mesh) throw InvalidInputError("CurvatureJob::publish: not the mesh the job was made for");
  run();
  publish_all(mesh, state_->result);
}

std::vector<double> angle_defects(const Mesh& mesh) { return defects_of(flatten(mesh)); }

double total_angle_defect(const Mesh& mesh) {
  const std::vector<double> d = angle_defects(mesh);
  double sum = 0, comp = 0;
  for (double x : d) {
    const double y = x - comp;
    const double t = sum + y;
    comp = (t - sum) - y;
    sum = t;
  }
  return sum;
}

}  // namespace reeb
