#pragma once
/// \file
/// Control-skeleton driven pose editing (thesis §6.4): rotations of bones
/// about their parent joints, applied to the vertices mapped to them.

#include <vector>

#include "reeb/mesh/mesh.h"
#include "reeb/skeleton/skeleton.h"

namespace reeb::skeleton {

/// A rotation of everything below `joint` (the bones leaving it and all their
/// descendants) about the joint's rest position.
struct JointRotation {
  int joint = -1;
  Vec3 axis{0, 0, 1};    ///< rotation axis (any non-zero length)
  double degrees = 0;    ///< angle, right-handed about the axis
};

/// Parameters of pose editing.
struct PoseParams {
  double blend_radius = 0.0;  ///< 0: rigid (each vertex follows its bone exactly); > 0: linear blending
                              ///< with the adjacent bone within this distance of a joint (fraction of
                              ///< the bone length along the bone, at most 0.5)
};

/// New vertex positions of `mesh` posed by `rotations`.
///
/// Forward kinematics in the rest frame: the transform of a bone is the
/// composition of the rotations of every joint on the path from the root to
/// the bone's `from` joint (deepest first), each about that joint's rest
/// position. Rigid mode moves every vertex with its bone (attr-free: uses
/// skeleton.vertex_bone, one entry per mesh vertex); blending mixes, near a
/// joint with one incoming and one outgoing bone, the two bones' transforms
/// with weights linear in the vertex's projection on the bone axis.
/// Connectivity is untouched. O(V + joints).
/// Throws InvalidInputError on a joint id out of range, a zero axis, a
/// vertex_bone of the wrong size or a bone id out of range.
std::vector<Vec3> pose_positions(const Mesh& mesh, const ControlSkeleton& skeleton,
                                 const std::vector<JointRotation>& rotations, const PoseParams& params = {});

/// Copy of `mesh` with the posed positions (same vertices, same faces).
Mesh pose_mesh(const Mesh& mesh, const ControlSkeleton& skeleton, const std::vector<JointRotation>& rotations,
               const PoseParams& params = {});

/// Joints below `joint` in the hierarchy (its descendants, not itself).
std::vector<int> descendants(const ControlSkeleton& skeleton, int joint);

}  // namespace reeb::skeleton
