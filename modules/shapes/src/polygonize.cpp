#include "polygonize.h"

#include <cmath>
#include <cstdint>
#include <limits>

#include "reeb/mesh/errors.h"

namespace reeb::shapes::detail {

namespace {

/// Open-addressing hash map uint64 -> int (keys are never ~0).
class EdgeMap {
 public:
  EdgeMap() { rehash(1 << 16); }
  /// Index stored for `key`, or -1; `slot` receives where to insert.
  int find(std::uint64_t key, std::size_t& slot) const {
    std::size_t i = hash(key) & mask_;
    while (keys_[i] != kEmpty) {
      if (keys_[i] == key) return values_[i];
      i = (i + 1) & mask_;
    }
    slot = i;
    return -1;
  }
  void insert_at(std::size_t slot, std::uint64_t key, int value) {
    keys_[slot] = key;
    values_[slot] = value;
    if (++size_ * 2 > keys_.size()) rehash(keys_.size() * 2);
  }

 private:
  static constexpr std::uint64_t kEmpty = ~std::uint64_t(0);
  static std::size_t hash(std::uint64_t x) {
    x ^= x >> 33;
    x *= 0xff51afd7ed558ccdULL;
    x ^= x >> 33;
    x *= 0xc4ceb9fe1a85ec53ULL;
    x ^= x >> 33;
    return static_cast<std::size_t>(x);
  }
  void rehash(std::size_t capacity) {
    std::vector<std::uint64_t> old_keys = std::move(keys_);
    std::vector<int> old_values = std::move(values_);
    keys_.assign(capacity, kEmpty);
    values_.assign(capacity, -1);
    mask_ = capacity - 1;
    for (std::size_t j = 0; j < old_keys.size(); ++j) {
      if (old_keys[j] == kEmpty) continue;
      std::size_t i = hash(old_keys[j]) & mask_;
      while (keys_[i] != kEmpty) i = (i + 1) & mask_;
      keys_[i] = old_keys[j];
      values_[i] = old_values[j];
    }
  }
  std::vector<std::uint64_t> keys_;
  std::vector<int> values_;
  std::size_t mask_ = 0, size_ = 0;
};

// Kuhn triangulation of the unit cube: corner c has offset (c&1, c>>1&1, c>>2&1);
// tet = {0, a, a|b, 7} for every ordering (a, b, c) of the axes {1, 2, 4}. All
// edges go from a corner mask to a superset mask, and the face diagonals agree
// between neighbouring cubes, so the tets form one simplicial complex.
constexpr int kTets[6][4] = {{0, 1, 3, 7}, {0, 1, 5, 7}, {0, 2, 3, 7},
                             {0, 2, 6, 7}, {0, 4, 5, 7}, {0, 4, 6, 7}};

constexpr int kLeaf = 8;     // cells per leaf block side
constexpr int kCoarse = 32;  // cells per coarse block side
constexpr double kTMin = 0.05;

struct Grid {
  Vec3 origin;
  double h = 0;
  int n[3] = {0, 0, 0};  // cells per axis
};

class Polygonizer {
 public:
  Polygonizer(const std::vector<Prim>& prims, double blend, const Grid& grid, PolygonizeResult& out)
      : prims_(prims), blend_(blend), grid_(grid), out_(out) {
    eps_ = 1e-9 * grid.h;
    values_.resize((kLeaf + 1) * (kLeaf + 1) * (kLeaf + 1));
    scratch_.resize(prims.size());
  }

  /// Processes the block of `size` cells with lower cell corner `c0`,
  /// considering the primitives `list` (all others cannot influence it).
  void block(const std::array<int, 3>& c0, int size, const std::vector<int>& list) {
    int extent[3];
    for (int a = 0; a < 3; ++a) extent[a] = std::min(size, grid_.n[a] - c0[a]);
    if (extent[0] <= 0 || extent[1] <= 0 || extent[2] <= 0) return;
    Vec3 lo = position(c0[0], c0[1], c0[2]);
    Vec3 diag(extent[0] * grid_.h, extent[1] * grid_.h, extent[2] * grid_.h);
    Vec3 center = lo + diag * 0.5;
    double radius = 0.5 * diag.norm();
    // distances at the center; smooth union; cull
    double m = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < list.size(); ++i) {
      scratch_[i] = prims_[list[i]].eval(center);
      m = std::min(m, scratch_[i]);
    }
    std::vector<double> d(scratch_.begin(), scratch_.begin() + static_cast<long>(list.size()));
    double f = smooth_union_sorted(d.data(), static_cast<int>(d.size()), blend_);
    if (std::abs(f) > radius + eps_) return;  // 1-Lipschitz: one sign in the whole block
    std::vector<int> near;
    near.reserve(list.size());
    double limit = m + 2 * radius + blend_ + eps_;
    for (std::size_t i = 0; i < list.size(); ++i)
      if (scratch_[i] < limit) near.push_back(list[i]);
    if (size > kLeaf) {
      for (int z = 0; z < size; z += kLeaf)
        for (int y = 0; y < size; y += kLeaf)
          for (int x = 0; x < size; x += kLeaf) block({c0[0] + x, c0[1] + y, c0[2] + z}, kLeaf, near);
      return;
    }
    leaf(c0, extent, near);
  }

  Vec3 position(long i, long j, long k) const {
    return Vec3(grid_.origin[0] + grid_.h * static_cast<double>(i), grid_.origin[1] + grid_.h * static_cast<double>(j),
                grid_.origin[2] + grid_.h * static_cast<double>(k));
  }

 private:
  double value(const Vec3& p, const std::vector<int>& list, int* part) {
    int n = static_cast<int>(list.size());
    int best = -1;
    double bd = std::numeric_limits<double>::infinity();
    for (int i = 0; i < n; ++i) {
      scratch_[i] = prims_[list[i]].eval(p);
      if (scratch_[i] < bd) {
        bd = scratch_[i];
        best = list[i];
      }
    }
    if (part) *part = prims_[best].part;
    return smooth_union_sorted(scratch_.data(), n, blend_);
  }

  void leaf(const std::array<int, 3>& c0, const int extent[3], const std::vector<int>& list) {
    const int s = kLeaf + 1;
    bool any_neg = false, any_pos = false;
    for (int z = 0; z <= extent[2]; ++z)
      for (int y = 0; y <= extent[1]; ++y)
        for (int x = 0; x <= extent[0]; ++x) {
          double v = value(position(c0[0] + x, c0[1] + y, c0[2] + z), list, nullptr);
          if (v == 0.0) v = eps_;  // no grid value on the surface
          values_[(z * s + y) * s + x] = v;
          (v < 0 ? any_neg : any_pos) = true;
        }
    if (!any_neg || !any_pos) return;
    for (int z = 0; z < extent[2]; ++z)
      for (int y = 0; y < extent[1]; ++y)
        for (int x = 0; x < extent[0]; ++x) cell(c0, x, y, z, list);
  }

  void cell(const std::array<int, 3>& c0, int x, int y, int z, const std::vector<int>& list) {
    const int s = kLeaf + 1;
    double v[8];
    bool neg = false, pos = false;
    for (int c = 0; c < 8; ++c) {
      v[c] = values_[((z + (c >> 2 & 1)) * s + (y + (c >> 1 & 1))) * s + (x + (c & 1))];
      (v[c] < 0 ? neg : pos) = true;
    }
    if (!neg || !pos) return;
    long gi = c0[0] + x, gj = c0[1] + y, gk = c0[2] + z;
    Vec3 corner[8];
    for (int c = 0; c < 8; ++c) corner[c] = position(gi + (c & 1), gj + (c >> 1 & 1), gk + (c >> 2 & 1));
    for (const auto& tet : kTets) {
      int ins[4], outs[4], ni = 0, no = 0;
      for (int t = 0; t < 4; ++t) (v[tet[t]] < 0 ? ins[ni++] : outs[no++]) = tet[t];
      if (ni == 0 || no == 0) continue;
      Vec3 gradient_dir = corner[outs[0]] - corner[ins[0]];  // every outside corner is on this side
      if (ni == 1 || no == 1) {
        int apex = ni == 1 ? ins[0] : outs[0];
        const int* others = ni == 1 ? outs : ins;
        int e0 = vertex(gi, gj, gk, apex, others[0], v, corner);
        int e1 = vertex(gi, gj, gk, apex, others[1], v, corner);
        int e2 = vertex(gi, gj, gk, apex, others[2], v, corner);
        emit(e0, e1, e2, gradient_dir, corner, list);
      } else {
        int a = ins[0], b = ins[1], c = outs[0], d = outs[1];
        int ac = vertex(gi, gj, gk, a, c, v, corner);
        int bc = vertex(gi, gj, gk, b, c, v, corner);
        int bd = vertex(gi, gj, gk, b, d, v, corner);
        int ad = vertex(gi, gj, gk, a, d, v, corner);
        emit(ac, bc, bd, gradient_dir, corner, list);
        emit(ac, bd, ad, gradient_dir, corner, list);
      }
    }
  }

  int vertex(long gi, long gj, long gk, int c0, int c1, const double* v, const Vec3* corner) {
    if (c0 > c1) std::swap(c0, c1);  // Kuhn edges: c0 is a subset of c1
    long i = gi + (c0 & 1), j = gj + (c0 >> 1 & 1), k = gk + (c0 >> 2 & 1);
    std::uint64_t lin = static_cast<std::uint64_t>(i) +
                        static_cast<std::uint64_t>(grid_.n[0] + 1) *
                            (static_cast<std::uint64_t>(j) + static_cast<std::uint64_t>(grid_.n[1] + 1) *
                                                                 static_cast<std::uint64_t>(k));
    std::uint64_t key = lin * 8 + static_cast<std::uint64_t>(c0 ^ c1);
    std::size_t slot = 0;
    int found = edges_.find(key, slot);
    if (found >= 0) return found;
    double t = v[c0] / (v[c0] - v[c1]);
    t = std::min(1.0 - kTMin, std::max(kTMin, t));
    int index = static_cast<int>(out_.vertices.size());
    out_.vertices.push_back(corner[c0] + (corner[c1] - corner[c0]) * t);
    edges_.insert_at(slot, key, index);
    return index;
  }

  void emit(int a, int b, int c, const Vec3& outward, const Vec3*, const std::vector<int>& list) {
    const Vec3& pa = out_.vertices[a];
    const Vec3& pb = out_.vertices[b];
    const Vec3& pc = out_.vertices[c];
    Vec3 n = OpenMesh::cross(pb - pa, pc - pa);
    if (OpenMesh::dot(n, outward) < 0) std::swap(b, c);
    out_.faces.push_back({a, b, c});
    int part = 0;
    value((pa + pb + pc) / 3.0, list, &part);
    out_.face_part.push_back(part);
  }

  const std::vector<Prim>& prims_;
  double blend_;
  Grid grid_;
  PolygonizeResult& out_;
  double eps_ = 0;
  std::vector<double> values_;
  std::vector<double> scratch_;
  EdgeMap edges_;
};

}  // namespace

double field_value(const std::vector<Prim>& prims, double blend, const Vec3& p, int* nearest_part) {
  std::vector<double> d(prims.size());
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < prims.size(); ++i) {
    d[i] = prims[i].eval(p);
    if (d[i] < best) {
      best = d[i];
      if (nearest_part) *nearest_part = prims[i].part;
    }
  }
  return smooth_union_sorted(d.data(), static_cast<int>(d.size()), blend);
}

PolygonizeResult polygonize(const std::vector<Prim>& prims, double blend, Vec3 lo, Vec3 hi, double h,
                            const ProgressCallback& progress) {
  if (prims.empty()) throw ComputationError("shapes: no primitives to polygonise");
  if (!(h > 0) || !std::isfinite(h)) throw ComputationError("shapes: invalid grid spacing");
  Grid grid;
  double pad = 2 * h + 0.25 * blend;
  for (int a = 0; a < 3; ++a) {
    double len = hi[a] - lo[a] + 2 * pad;
    double cells = std::ceil(len / h);
    if (cells > 60000) throw InvalidInputError("shapes: resolution too large (grid of more than 60000 cells per axis)");
    grid.n[a] = static_cast<int>(cells);
    grid.origin[a] = 0.5 * (lo[a] + hi[a]) - 0.5 * h * cells;  // centred
  }
  grid.h = h;
  PolygonizeResult out;
  Polygonizer poly(prims, blend, grid, out);
  std::vector<int> all(prims.size());
  for (std::size_t i = 0; i < prims.size(); ++i) all[i] = static_cast<int>(i);
  int nb[3];
  for (int a = 0; a < 3; ++a) nb[a] = (grid.n[a] + kCoarse - 1) / kCoarse;
  long total = static_cast<long>(nb[0]) * nb[1] * nb[2], done = 0;
  for (int z = 0; z < nb[2]; ++z) {
    for (int y = 0; y < nb[1]; ++y)
      for (int x = 0; x < nb[0]; ++x, ++done) poly.block({x * kCoarse, y * kCoarse, z * kCoarse}, kCoarse, all);
    report_progress(progress, "polygonise", static_cast<double>(done) / static_cast<double>(total));
  }
  return out;
}

}  // namespace reeb::shapes::detail
