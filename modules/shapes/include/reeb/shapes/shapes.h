#pragma once
/// \file
/// Synthetic test shapes with exact ground truth (issue 3).
///
/// Every shape is a signed distance field made of primitives (spheres, round
/// cones / tapered capsules, ellipsoids, tori) joined by a smooth union and
/// driven by a skeleton of named joints. The field is polygonised by marching
/// tetrahedra on a cubic grid (six Kuhn tetrahedra per cube), which yields a
/// closed, oriented 2-manifold without zero-area triangles by construction;
/// the generator additionally verifies one component and the stated genus
/// and throws ComputationError otherwise.
///
/// Coordinates: y is up; characters face +z and their left is +x.
/// Resolution: `resolution` = number of grid cells along the longest side of
/// the shape's bounding box; the triangle count grows as resolution^2 (see
/// docs/shapes.md for the measured constant of each kind).

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "reeb/mesh/mesh.h"
#include "reeb/mesh/progress.h"

namespace reeb::shapes {

/// The shape families.
enum class Kind { sphere, ellipsoid, torus, genus, star, hand, humanoid, quadruped, centaur };

/// "sphere", "ellipsoid", "torus", "genus", "star", "hand", "humanoid",
/// "quadruped", "centaur" -> Kind. Throws InvalidInputError on unknown names (the message
/// lists the valid ones).
Kind parse_kind(const std::string& name);

/// Kind -> its name (inverse of parse_kind).
std::string kind_name(Kind kind);

/// Every kind, in enum order.
std::vector<Kind> all_kinds();

/// What to generate.
struct ShapeParams {
  Kind kind = Kind::sphere;       ///< shape family
  int resolution = 0;             ///< grid cells along the longest bbox side; 0 = default_resolution(kind)
  int arms = 5;                   ///< star: number of arms (2..12)
  int genus = 2;                  ///< genus kind: number of holes (0..32)
  std::optional<std::uint64_t> random_pose;  ///< seed of a random pose (bends up to max_bend_deg)
  double max_bend_deg = 60.0;     ///< largest random bend at limb joints, degrees
  /// Explicit joint rotations: joint name -> rotation vector in degrees
  /// (axis * angle, world axes of the rest pose), applied about the joint
  /// before its children. Combined with (applied after) a random pose.
  std::map<std::string, Vec3> pose;
  double noise = 0.0;             ///< vertex noise: +-noise * bbox diagonal per coordinate (uniform)
  std::uint64_t seed = 1;         ///< seed of the noise (and of the target pose of animations without one)
  ProgressCallback progress;      ///< optional progress report
};

/// A skeleton joint in the output pose.
struct Joint {
  std::string name;
  int parent = -1;  ///< index into GroundTruth::joints, -1 for the root
  Vec3 position;
};

/// What is true about a generated shape, exactly, by construction.
struct GroundTruth {
  std::string kind;                       ///< kind name
  int genus = 0;                          ///< genus of the (single, closed) surface
  std::vector<Vec3> tips;                 ///< one surface point per extremity (limb end), output pose
  std::vector<std::string> tip_names;     ///< name of each tip (e.g. "index_tip", "head_top")
  std::vector<Joint> joints;              ///< skeleton joints, output pose
  std::vector<std::array<int, 2>> bones;  ///< [parent joint, child joint] pairs
  std::vector<int> face_part;             ///< #F: part id of every face, in face order
  std::vector<std::string> part_names;    ///< name of each part id
  std::vector<int> part_joint;            ///< joint that drives each part (rigidly)
};

/// A generated mesh and its truth.
struct Shape {
  Mesh mesh;
  GroundTruth truth;
};

/// Smallest resolution at which `params` (its kind, arms, genus) is generated;
/// below it thin features or gaps could be lost, and generate_shape throws.
int min_resolution(const ShapeParams& params);

/// Resolution used when ShapeParams::resolution is 0 (~20-60k triangles).
int default_resolution(Kind kind);

/// Builds the shape of `params`: rig -> pose -> SDF -> marching tetrahedra ->
/// verified mesh -> noise. Publishes attr::shape_part (face part id) on the
/// mesh. Deterministic: the same params give the same mesh, bit for bit.
/// Throws InvalidInputError on bad parameters (unknown arms/genus range,
/// resolution below min_resolution, unknown joint names in `pose`, negative
/// or non-finite noise) and ComputationError if the mesh fails its topology
/// check. O(n^2 log n)-ish in the resolution n: the field is evaluated only in
/// grid blocks near the surface (Lipschitz culling) and only with the
/// primitives that can influence each block.
Shape generate_shape(const ShapeParams& params);

/// An animation: one rest mesh (rest pose, params' resolution) deformed by
/// linear blend skinning along the path rest -> target pose, `frames` frames
/// (frame 0 = rest, last = target; one frame = the target). The target pose is
/// params.random_pose / params.pose, or a random pose seeded by params.seed
/// when neither is given. Every frame has the rest connectivity and face
/// order; truth joints and tips follow the pose, face_part is the rest one.
/// Noise (if any) is the same per-vertex offset in every frame. O(frames * V).
std::vector<Shape> generate_animation(const ShapeParams& params, int frames);

/// The truth as JSON text (deterministic formatting, %.9g numbers): kind,
/// genus, tips, tip_names, joints [{name, parent, position}], bones,
/// part_names, part_joint, face_part.
std::string truth_json(const GroundTruth& truth);

/// Writes truth_json() to `path`; throws InvalidInputError naming the path
/// when it cannot be written.
void write_truth_json(const GroundTruth& truth, const std::string& path);

}  // namespace reeb::shapes
