#pragma once
/// \file
/// Measures of a control skeleton against ground truth and against its mesh
/// (issue 6 evaluation): joint recall / precision within a radius, and the
/// fraction of joints and polyline points inside the shape.

#include <vector>

#include "reeb/mesh/mesh.h"
#include "reeb/skeleton/skeleton.h"

namespace reeb::skeleton {

/// Result of match_joints.
struct JointMatch {
  int truth = 0;                  ///< true joints
  int found = 0;                  ///< true joints with a skeleton joint within the radius
  int joints = 0;                 ///< skeleton joints
  int correct = 0;                ///< skeleton joints within the radius of a true joint (or of an accepted extra point)
  std::vector<int> nearest;       ///< per true joint: nearest skeleton joint within the radius, -1 when none
  double recall() const { return truth ? static_cast<double>(found) / truth : 1.0; }
  double precision() const { return joints ? static_cast<double>(correct) / joints : 1.0; }
};

/// Recall: a true joint is found when a skeleton joint lies within `radius`
/// of it. Precision: a skeleton joint is correct when it lies within `radius`
/// of a true joint or of one of `also_correct` (e.g. the tips of the
/// protrusions, which the skeleton's extremities mark but which are not
/// articulations). O(truth * joints).
JointMatch match_joints(const ControlSkeleton& skeleton, const std::vector<Vec3>& truth, double radius,
                        const std::vector<Vec3>& also_correct = {});

/// Result of inside_check.
struct InsideCheck {
  int joints = 0, joints_inside = 0;
  int points = 0, points_inside = 0;  ///< polyline points (joint ends excluded)
  double joint_fraction() const { return joints ? static_cast<double>(joints_inside) / joints : 1.0; }
  double point_fraction() const { return points ? static_cast<double>(points_inside) / points : 1.0; }
};

/// Generalized winding number test (> 0.5 = inside) of every joint and of the
/// interior polyline points of every bone, at most `max_points` of them
/// (evenly strided). O((joints + max_points) * F).
InsideCheck inside_check(const Mesh& mesh, const ControlSkeleton& skeleton, int max_points = 400);

/// Bounding-box diagonal of the mesh's vertices.
double bbox_diagonal(const Mesh& mesh);

}  // namespace reeb::skeleton
