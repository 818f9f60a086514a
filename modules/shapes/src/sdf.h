#pragma once
// Internal: signed distance primitives, rigid transforms and the smooth union
// used by the shape generator. Every primitive distance is 1-Lipschitz (exact
// distances, or for ellipsoids the bound (|q/r| - 1) * min(r)), and so is the
// smooth union below; the polygoniser's culling relies on that. Prim::distance
// is the Euclidean distance (exact for ellipsoids too), used by the skinning.

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "reeb/mesh/mesh.h"

namespace reeb::shapes::detail {

/// 3x3 matrix stored by columns.
struct Mat3 {
  std::array<Vec3, 3> col{Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)};
  Vec3 operator*(const Vec3& v) const { return col[0] * v[0] + col[1] * v[1] + col[2] * v[2]; }
  /// M^T v
  Vec3 transpose_mul(const Vec3& v) const {
    return Vec3(OpenMesh::dot(col[0], v), OpenMesh::dot(col[1], v), OpenMesh::dot(col[2], v));
  }
  Mat3 operator*(const Mat3& b) const {
    Mat3 r;
    for (int i = 0; i < 3; ++i) r.col[i] = (*this) * b.col[i];
    return r;
  }
};

/// Rotation by the rotation vector `w` (axis * angle, radians), Rodrigues.
inline Mat3 rotation(const Vec3& w) {
  Mat3 r;
  double angle = w.norm();
  if (angle < 1e-15) return r;
  Vec3 k = w / angle;
  double c = std::cos(angle), s = std::sin(angle), t = 1 - c;
  for (int i = 0; i < 3; ++i) {
    Vec3 e(0, 0, 0);
    e[i] = 1;
    // R e = e c + (k x e) s + k (k.e) t
    r.col[i] = e * c + OpenMesh::cross(k, e) * s + k * (k[i] * t);
  }
  return r;
}

/// x -> R x + t
struct Rigid {
  Mat3 rot;
  Vec3 trans{0, 0, 0};
  Vec3 apply(const Vec3& p) const { return rot * p + trans; }
  Vec3 apply_vector(const Vec3& v) const { return rot * v; }
  Rigid operator*(const Rigid& b) const { return Rigid{rot * b.rot, rot * b.trans + trans}; }
};

/// Rotation `r` about the point `c`.
inline Rigid rotation_about(const Mat3& r, const Vec3& c) { return Rigid{r, c - r * c}; }

/// Two unit vectors orthogonal to unit `n` (deterministic).
inline void orthonormal_basis(const Vec3& n, Vec3& e1, Vec3& e2) {
  Vec3 a = std::abs(n[0]) < 0.6 ? Vec3(1, 0, 0) : Vec3(0, 1, 0);
  e1 = OpenMesh::cross(n, a).normalized();
  e2 = OpenMesh::cross(n, e1);
}

enum class PrimType { sphere, round_cone, ellipsoid, torus };

/// One primitive. sphere: center a, radius r1. round_cone: from a (radius r1)
/// to b (radius r2), |r1 - r2| < |b - a|. ellipsoid: center a, semi-axes
/// `radii` along the columns of `frame`. torus: center a, axis frame.col[2],
/// major radius r1, minor radius r2.
struct Prim {
  PrimType type = PrimType::sphere;
  Vec3 a{0, 0, 0}, b{0, 0, 0};
  double r1 = 0, r2 = 0;
  Mat3 frame;
  Vec3 radii{1, 1, 1};
  int part = 0;
  // round cone constants
  Vec3 ba_{0, 0, 0};
  double l2_ = 0, rr_ = 0, a2_ = 0, il2_ = 0, rmin_ = 0;

  void prepare() {
    if (type == PrimType::round_cone) {
      ba_ = b - a;
      l2_ = OpenMesh::dot(ba_, ba_);
      rr_ = r1 - r2;
      a2_ = l2_ - rr_ * rr_;
      il2_ = 1.0 / l2_;
    } else if (type == PrimType::ellipsoid) {
      rmin_ = std::min({radii[0], radii[1], radii[2]});
    }
  }

  /// Signed distance (bound) at p; negative inside.
  double eval(const Vec3& p) const {
    switch (type) {
      case PrimType::sphere:
        return (p - a).norm() - r1;
      case PrimType::round_cone: {  // exact round cone distance (I. Quilez)
        Vec3 pa = p - a;
        double y = OpenMesh::dot(pa, ba_);
        double z = y - l2_;
        Vec3 w = pa * l2_ - ba_ * y;
        double x2 = OpenMesh::dot(w, w);
        double y2 = y * y * l2_;
        double z2 = z * z * l2_;
        double k = (rr_ > 0 ? 1.0 : (rr_ < 0 ? -1.0 : 0.0)) * rr_ * rr_ * x2;
        double sz = z > 0 ? 1.0 : (z < 0 ? -1.0 : 0.0);
        double sy = y > 0 ? 1.0 : (y < 0 ? -1.0 : 0.0);
        if (sz * a2_ * z2 > k) return std::sqrt(x2 + z2) * il2_ - r2;
        if (sy * a2_ * y2 < k) return std::sqrt(x2 + y2) * il2_ - r1;
        return (std::sqrt(x2 * a2_ * il2_) + y * rr_) * il2_ - r1;
      }
      case PrimType::ellipsoid: {
        Vec3 q = frame.transpose_mul(p - a);
        Vec3 s(q[0] / radii[0], q[1] / radii[1], q[2] / radii[2]);
        return (s.norm() - 1.0) * rmin_;
      }
      case PrimType::torus: {
        Vec3 q = frame.transpose_mul(p - a);
        double rxy = std::sqrt(q[0] * q[0] + q[1] * q[1]) - r1;
        return std::sqrt(rxy * rxy + q[2] * q[2]) - r2;
      }
    }
    return 0;
  }

  /// Euclidean distance from p to the primitive's surface, positive outside (skinning weights
  /// of generate_animation, whose fall-off is a length). eval() is exact for every type but the
  /// ellipsoid, where its bound (|q/r| - 1) * min(r) shrinks a distance along an axis of
  /// semi-axis r_i by min(r) / r_i (3.3x along the palm's 0.5 axis). Outside an ellipsoid the
  /// closest point is x_i = r_i^2 q_i / (t + r_i^2) with t > 0 the root of
  /// F(t) = sum (r_i q_i / (t + r_i^2))^2 - 1, which is decreasing and convex: Newton from
  /// t = 0 (where F > 0) stays left of the root and converges monotonically. Inside (only
  /// grid-error distances for surface vertices) the bound is kept.
  double distance(const Vec3& p) const {
    if (type != PrimType::ellipsoid) return eval(p);
    Vec3 q = frame.transpose_mul(p - a);
    double k2 = 0;
    for (int i = 0; i < 3; ++i) k2 += (q[i] / radii[i]) * (q[i] / radii[i]);
    if (k2 <= 1.0) return (std::sqrt(k2) - 1.0) * rmin_;
    double t = 0;
    for (int it = 0; it < 100; ++it) {
      double f = -1.0, df = 0.0;
      for (int i = 0; i < 3; ++i) {
        double r2 = radii[i] * radii[i];
        double u = radii[i] * q[i] / (t + r2);
        f += u * u;
        df -= 2.0 * u * u / (t + r2);
      }
      if (f <= 0 || df >= 0) break;
      double step = -f / df;
      t += step;
      if (step <= 1e-13 * (t + rmin_ * rmin_)) break;
    }
    Vec3 x;
    for (int i = 0; i < 3; ++i) x[i] = radii[i] * radii[i] * q[i] / (t + radii[i] * radii[i]);
    return (q - x).norm();
  }

  /// Axis-aligned bounds of the primitive.
  void bounds(Vec3& lo, Vec3& hi) const {
    switch (type) {
      case PrimType::sphere:
        lo = a - Vec3(r1, r1, r1);
        hi = a + Vec3(r1, r1, r1);
        return;
      case PrimType::round_cone:
        for (int i = 0; i < 3; ++i) {
          lo[i] = std::min(a[i] - r1, b[i] - r2);
          hi[i] = std::max(a[i] + r1, b[i] + r2);
        }
        return;
      case PrimType::ellipsoid:
      case PrimType::torus:
        for (int i = 0; i < 3; ++i) {
          double ext = 0;
          for (int c = 0; c < 3; ++c) {
            double r = type == PrimType::ellipsoid ? radii[c] : (c < 2 ? r1 + r2 : r2);
            ext += std::abs(frame.col[c][i]) * r;
          }
          lo[i] = a[i] - ext;
          hi[i] = a[i] + ext;
        }
        return;
    }
  }

  /// The primitive moved by a rigid transform.
  Prim transformed(const Rigid& t) const {
    Prim p = *this;
    p.a = t.apply(a);
    p.b = t.apply(b);
    p.frame = t.rot * frame;
    p.prepare();
    return p;
  }
};

/// Polynomial smooth minimum; its gradient is a convex combination of the
/// arguments' gradients, so it keeps the Lipschitz constant. Exactly min(a, b)
/// when |a - b| >= k.
inline double smooth_min(double a, double b, double k) {
  double h = std::max(k - std::abs(a - b), 0.0) / k;
  return std::min(a, b) - h * h * k * 0.25;
}

/// Order-independent smooth union of the distances d[0..n): sorted ascending,
/// then folded with smooth_min. Terms with d >= min + k have no effect at all,
/// which makes culling of far primitives exact. Sorts `d` in place.
inline double smooth_union_sorted(double* d, int n, double k) {
  std::sort(d, d + n);
  double r = d[0];
  for (int i = 1; i < n; ++i) {
    if (d[i] - r >= k) break;  // this and every later term is a no-op
    r = smooth_min(r, d[i], k);
  }
  return r;
}

}  // namespace reeb::shapes::detail
