#pragma once
/// \file
/// Animated meshes with fixed connectivity (thesis §8.3, SPEC.md §7): a
/// sequence of frames that share one face list, loaded from files or a folder,
/// or assembled from meshes in memory. Open frames are capped identically in
/// every frame (the cap of the first frame, with each cap centroid recomputed
/// from the frame's own loop vertices), so that the analyses see a closed
/// surface whose vertex i is the same point of the object in every frame.

#include <cstddef>
#include <string>
#include <vector>

#include "reeb/mesh/cap.h"
#include "reeb/mesh/io.h"
#include "reeb/mesh/mesh.h"
#include "reeb/mesh/progress.h"

namespace reeb::dynamic {

/// A mesh sequence of constant connectivity.
struct Animation {
  /// The first frame, capped when the frames are open (then it carries
  /// attr::original_vertex / attr::original_face, and cap vertices and faces
  /// come after the original ones).
  Mesh mesh;
  /// frames[t][v]: position of vertex v of `mesh` in frame t (cap vertices
  /// included); frames[0] equals the points of `mesh`.
  std::vector<std::vector<Vec3>> frames;
  /// One name per frame (the file path when loaded from files).
  std::vector<std::string> names;
  std::size_t original_vertices = 0;  ///< vertices of a frame as given (before capping)
  std::size_t original_faces = 0;     ///< faces of a frame as given (before capping)
  /// For each cap vertex (index original_vertices + i), the original vertices
  /// of its boundary loop, whose mean gives its position in every frame.
  std::vector<std::vector<int>> cap_loops;
  CapResult cap;                      ///< what capping the first frame did (zero loops for closed frames)

  std::size_t n_frames() const { return frames.size(); }
  /// True when the frames were open and have been capped.
  bool capped() const { return cap.loops_capped > 0; }
};

/// Options of the animation loaders.
struct AnimationParams {
  bool cap = true;             ///< cap open frames (needed by the Reeb graph); false keeps the frames as given
  LoadParams load;             ///< options of load_mesh for every frame
  /// Read frames 1..n of OBJ/OFF files positions-only when their face lines
  /// are byte-identical to the first frame's (see load_animation); false
  /// loads every frame with load_mesh.
  bool positions_only = true;
  /// Threads reading frames positions-only (0 = hardware concurrency, at most 2).
  unsigned threads = 0;
  ProgressCallback progress;   ///< optional progress (stage "loading frames", fraction of frames read)
};

/// Natural ("human") order of names: digit runs compare by numeric value, the
/// rest character by character ("frame2" < "frame10"); ties fall back to plain
/// string order, so the order is strict and total.
bool natural_less(const std::string& a, const std::string& b);

/// The mesh files (extensions off, obj, ply, stl, om, case-insensitive) of
/// folder `dir`, in natural order of their file names, as paths. Not recursive.
/// Throws InvalidInputError when `dir` is not a readable folder or holds no
/// mesh file. O(n log n) in the folder size.
std::vector<std::string> list_frames(const std::string& dir);

/// Loads the frames `paths` (in the given order) with load_mesh and checks
/// that every frame has the first frame's vertex count and face list (same
/// faces, same order, same vertex indices after the loader's repairs). Caps
/// open frames when params.cap (see Animation). Only one frame's mesh is held
/// at a time besides the first: memory O(V * frames) for the positions.
///
/// Fast path (params.positions_only, OBJ and OFF): the first frame is loaded
/// with load_mesh; when the loader kept its vertices as the file lists them
/// (no vertex removed, merged or split), every later frame whose face lines
/// are byte for byte the first frame's (OBJ: the `f` lines and their place
/// among the `v` lines; OFF: the counts and everything after the vertex
/// lines) has the same connectivity after the loader's repairs, so only its
/// `v` lines are parsed, on params.threads threads. Any other frame (other
/// bytes, another format, a line the fast reader does not accept) goes
/// through load_mesh and the check above, in frame order, so the error names
/// the first offending frame either way.
/// Throws InvalidInputError naming the first offending frame and what differs
/// ("PATH: connectivity differs from frame 0 (PATH0): face 12 is (3 4 9), frame
/// 0 has (3 4 8)"), when fewer than 2 paths are given, or when a frame cannot be
/// loaded (the loader's "PATH: problem" message). O(frames * (V + F)).
Animation load_animation(const std::vector<std::string>& paths, const AnimationParams& params = {});

/// load_animation(list_frames(dir), params).
Animation load_animation_folder(const std::string& dir, const AnimationParams& params = {});

/// Assembles an animation from meshes in memory (e.g. reeb::shapes::generate_animation),
/// with the same checks and capping as load_animation. `names` (optional, one per
/// frame) name the frames in error messages; default "frame <t>". Throws
/// InvalidInputError as load_animation does, and on non-finite coordinates.
Animation animation_from_meshes(const std::vector<Mesh>& frames, const std::vector<std::string>& names = {},
                                const AnimationParams& params = {});

/// Restricts a per-vertex array of `anim.mesh` to the frames' original vertices
/// (drops cap vertices; identity when the animation is not capped).
std::vector<double> original_vertex_values(const Animation& anim, const std::vector<double>& values);

}  // namespace reeb::dynamic
