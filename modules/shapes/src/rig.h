#pragma once
// Internal: the skeleton-driven primitive rigs of the shape kinds, their
// poses, and the clearance check that keeps random poses from changing the
// topology.

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "reeb/shapes/shapes.h"
#include "sdf.h"

namespace reeb::shapes::detail {

/// Deterministic random numbers (splitmix64), identical on every platform.
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  /// Uniform in [0, 1).
  double uniform() { return static_cast<double>(next() >> 11) * (1.0 / 9007199254740992.0); }
  /// Uniform in [lo, hi).
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }

 private:
  std::uint64_t state_;
};

struct JointDef {
  std::string name;
  int parent = -1;
  Vec3 rest{0, 0, 0};
  double bend = 0;           ///< random bend = bend * max_bend (0: never posed at random)
  double bend_min = 0;       ///< hinge: lower end of the random range, as a fraction of the upper one
  Vec3 hinge{0, 0, 0};       ///< unit flexion axis; zero for a ball joint
  Vec3 bone{0, 1, 0};        ///< rest direction of the bone leaving the joint (ball joints bend across it)
};

struct PartDef {
  std::string name;
  int joint = 0;             ///< driving joint (the part moves rigidly with it)
  std::vector<int> touches;  ///< joints the part covers; parts sharing one are adjacent
  bool limb = false;         ///< a chain of round cones from joint `from` to joint `to`
  int from = -1, to = -1;
  std::vector<int> prims;
};

struct TipDef {
  std::string name;
  int part = 0;
  Vec3 rest{0, 0, 0};
};

struct Rig {
  std::string kind;
  int genus = 0;
  std::vector<JointDef> joints;  ///< parents before children
  std::vector<PartDef> parts;
  std::vector<Prim> prims;       ///< rest pose
  std::vector<TipDef> tips;
  double blend = 0.05;           ///< smooth-union radius
  double gap = 0.1;              ///< clearance kept between parts that do not touch (beyond blend / 2)
  double h_max = 0.1;            ///< coarsest grid spacing that resolves gaps and thin parts
  double extent = 1;             ///< longest side of the rest bounding box

  int joint_index(const std::string& name) const;
};

/// The rig of `params.kind` (arms / genus honoured) in its rest pose.
Rig build_rig(const ShapeParams& params);

/// Per-joint rotation vectors (radians, rest world axes): random part and explicit part.
struct Pose {
  std::vector<Vec3> random;
  std::vector<Vec3> explicit_;
};

/// The pose asked for by params (random pose searched until it keeps every
/// clearance; explicit rotations validated). Throws InvalidInputError on an
/// unknown joint name or an explicit pose that makes parts collide.
Pose choose_pose(const Rig& rig, const ShapeParams& params, bool force_random, std::uint64_t random_seed);

/// Global rigid transform of every joint for the pose scaled by t in [0, 1].
std::vector<Rigid> joint_transforms(const Rig& rig, const Pose& pose, double t);

/// The rig's primitives moved by the joint transforms.
std::vector<Prim> posed_prims(const Rig& rig, const std::vector<Rigid>& xf);

/// Joint positions under the transforms.
std::vector<Vec3> posed_joints(const Rig& rig, const std::vector<Rigid>& xf);

/// True when the posed primitives keep every clearance of the rig; `why`
/// receives the offending pair otherwise.
bool clearances_ok(const Rig& rig, const std::vector<Prim>& prims, const std::vector<Vec3>& joints,
                   std::string* why = nullptr);

}  // namespace reeb::shapes::detail
