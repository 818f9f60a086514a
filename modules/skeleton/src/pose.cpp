#include "reeb/skeleton/pose.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "reeb/mesh/errors.h"

namespace reeb::skeleton {
namespace {

/// A rigid motion x -> R x + t.
struct Rigid {
  double r[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  Vec3 t{0, 0, 0};
  Vec3 apply(const Vec3& x) const {
    return Vec3(r[0][0] * x[0] + r[0][1] * x[1] + r[0][2] * x[2] + t[0],
                r[1][0] * x[0] + r[1][1] * x[1] + r[1][2] * x[2] + t[1],
                r[2][0] * x[0] + r[2][1] * x[1] + r[2][2] * x[2] + t[2]);
  }
  /// this ∘ other
  Rigid compose(const Rigid& o) const {
    Rigid out;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        out.r[i][j] = 0;
        for (int k = 0; k < 3; ++k) out.r[i][j] += r[i][k] * o.r[k][j];
      }
    out.t = apply(o.t);
    out.identity = identity && o.identity;
    return out;
  }
  bool identity = true;
};

Rigid rotation_about(const Vec3& center, Vec3 axis, double degrees) {
  axis.normalize();
  const double a = degrees * M_PI / 180.0, c = std::cos(a), s = std::sin(a), C = 1 - c;
  const double x = axis[0], y = axis[1], z = axis[2];
  Rigid m;
  m.r[0][0] = c + x * x * C, m.r[0][1] = x * y * C - z * s, m.r[0][2] = x * z * C + y * s;
  m.r[1][0] = y * x * C + z * s, m.r[1][1] = c + y * y * C, m.r[1][2] = y * z * C - x * s;
  m.r[2][0] = z * x * C - y * s, m.r[2][1] = z * y * C + x * s, m.r[2][2] = c + z * z * C;
  Vec3 rc(m.r[0][0] * center[0] + m.r[0][1] * center[1] + m.r[0][2] * center[2],
          m.r[1][0] * center[0] + m.r[1][1] * center[1] + m.r[1][2] * center[2],
          m.r[2][0] * center[0] + m.r[2][1] * center[1] + m.r[2][2] * center[2]);
  m.t = center - rc;
  m.identity = false;
  return m;
}

void check_skeleton(const ControlSkeleton& sk) {
  const int nj = static_cast<int>(sk.joints.size());
  for (const auto& j : sk.joints)
    if (j.parent < -1 || j.parent >= nj)
      throw InvalidInputError("skeleton: joint " + std::to_string(j.id) + " has parent " +
                              std::to_string(j.parent) + " out of range");
  for (const auto& b : sk.bones)
    if (b.from < 0 || b.from >= nj || b.to < 0 || b.to >= nj)
      throw InvalidInputError("skeleton: bone " + std::to_string(b.id) + " joins joints out of range");
}

/// Joints ordered so that every parent comes before its children; throws on a parent cycle.
std::vector<int> topological_order(const ControlSkeleton& sk) {
  const int nj = static_cast<int>(sk.joints.size());
  std::vector<std::vector<int>> kids(nj);
  std::vector<int> order;
  for (int j = 0; j < nj; ++j)
    if (sk.joints[j].parent >= 0) kids[sk.joints[j].parent].push_back(j);
    else order.push_back(j);
  for (std::size_t i = 0; i < order.size(); ++i)
    for (int k : kids[order[i]]) order.push_back(k);
  if (static_cast<int>(order.size()) != nj) throw InvalidInputError("skeleton: the joint parents form a cycle");
  return order;
}

}  // namespace

std::vector<int> descendants(const ControlSkeleton& sk, int joint) {
  check_skeleton(sk);
  const int nj = static_cast<int>(sk.joints.size());
  if (joint < 0 || joint >= nj) throw InvalidInputError("skeleton: no joint " + std::to_string(joint));
  std::vector<std::vector<int>> kids(nj);
  for (int j = 0; j < nj; ++j)
    if (sk.joints[j].parent >= 0) kids[sk.joints[j].parent].push_back(j);
  std::vector<int> out = kids[joint];
  for (std::size_t i = 0; i < out.size(); ++i)
    for (int k : kids[out[i]]) out.push_back(k);
  return out;
}

std::vector<Vec3> pose_positions(const Mesh& mesh, const ControlSkeleton& sk,
                                 const std::vector<JointRotation>& rotations, const PoseParams& params) {
  check_skeleton(sk);
  const int nj = static_cast<int>(sk.joints.size());
  const int nb = static_cast<int>(sk.bones.size());
  if (sk.vertex_bone.size() != mesh.n_vertices())
    throw InvalidInputError("pose: the skeleton maps " + std::to_string(sk.vertex_bone.size()) +
                            " vertices but the mesh has " + std::to_string(mesh.n_vertices()));
  if (!(params.blend_radius >= 0) || params.blend_radius > 0.5)
    throw InvalidInputError("pose: blend radius must be in [0, 0.5]");
  // Local rotation of each joint (several rotations of one joint compose in order).
  std::vector<Rigid> local(nj);
  for (const auto& r : rotations) {
    if (r.joint < 0 || r.joint >= nj) throw InvalidInputError("pose: no joint " + std::to_string(r.joint));
    if (!(r.axis.norm() > 0) || !std::isfinite(r.axis.norm()) || !std::isfinite(r.degrees))
      throw InvalidInputError("pose: rotation of joint " + std::to_string(r.joint) + " has a zero or non-finite axis/angle");
    local[r.joint] = rotation_about(sk.joints[r.joint].position, r.axis, r.degrees).compose(local[r.joint]);
  }
  // world[j]: transform of everything hanging below joint j = world[parent] ∘ local[j].
  std::vector<Rigid> world(nj);
  for (int j : topological_order(sk)) {
    int p = sk.joints[j].parent;
    world[j] = p >= 0 ? world[p].compose(local[j]) : local[j];
  }
  // A bone moves with the transform of its parent-side joint.
  auto bone_transform = [&](int b) -> const Rigid& { return world[sk.bones[b].from]; };
  // Blending partners: for each joint, the unique incoming bone (to == j) and,
  // when there is exactly one, the outgoing bone (from == j).
  std::vector<int> incoming(nj, -1), outgoing(nj, -1), n_out(nj, 0);
  for (int b = 0; b < nb; ++b) {
    if (!sk.bones[b].tree) continue;
    incoming[sk.bones[b].to] = b;
    outgoing[sk.bones[b].from] = b;
    ++n_out[sk.bones[b].from];
  }
  std::vector<Vec3> out(mesh.n_vertices());
  for (auto v : mesh.vertices()) {
    const Vec3& x = mesh.point(v);
    int b = sk.vertex_bone[v.idx()];
    if (b < 0) {
      out[v.idx()] = x;
      continue;
    }
    if (b >= nb) throw InvalidInputError("pose: vertex " + std::to_string(v.idx()) + " maps to bone " +
                                         std::to_string(b) + " out of range");
    const Rigid& T = bone_transform(b);
    Vec3 y = T.identity ? x : T.apply(x);
    if (params.blend_radius > 0) {
      const Bone& bone = sk.bones[b];
      const Vec3 p0 = sk.joints[bone.from].position, p1 = sk.joints[bone.to].position;
      const Vec3 d = p1 - p0;
      const double len2 = d.sqrnorm();
      if (len2 > 0) {
        const double t = std::clamp(OpenMesh::dot(x - p0, d) / len2, 0.0, 1.0);
        const double r = params.blend_radius;
        int other = -1;
        double w_self = 1;
        if (t < r && incoming[bone.from] >= 0) {
          other = incoming[bone.from];
          w_self = 0.5 + 0.5 * t / r;
        } else if (t > 1 - r && n_out[bone.to] == 1) {
          other = outgoing[bone.to];
          w_self = 0.5 + 0.5 * (1 - t) / r;
        }
        if (other >= 0) {
          const Rigid& U = bone_transform(other);
          if (!(T.identity && U.identity)) {
            Vec3 z = U.identity ? x : U.apply(x);
            y = w_self * y + (1 - w_self) * z;
          }
        }
      }
    }
    out[v.idx()] = y;
  }
  return out;
}

Mesh pose_mesh(const Mesh& mesh, const ControlSkeleton& sk, const std::vector<JointRotation>& rotations,
               const PoseParams& params) {
  std::vector<Vec3> p = pose_positions(mesh, sk, rotations, params);
  Mesh out = mesh;
  for (auto v : out.vertices()) out.set_point(v, p[v.idx()]);
  return out;
}

}  // namespace reeb::skeleton
